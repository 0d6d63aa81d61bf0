"""Processor time of the skeleton rebuilt from markers, and the whole-skeleton fit's share.

    python benchmarks/kinematic_fit_speed.py [--frames 1000 3000 10000] [--save F.npz]
                                             [--compare F.npz]

The made-up Labrador walks (100 Hz) as the 63 appendix-B markers with 1 cm of soft-tissue
movement on bony landmarks (2 cm on muscle bellies), 2 mm noise and eight gaps; each
capture is rebuilt by ``skeleton_from_markers.rebuild`` and the benchmark prints the rebuild's
processor seconds per 1,000 frames and those of ``kinematic_fit.fit_pose`` inside it (one
BLAS thread, as the product runs beside Blender). ``--save`` keeps the fitted joint
positions; ``--compare`` prints the largest distance (mm) from those of an earlier run,
e.g. of the code before.
"""

import argparse
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from gait_analogy.capture import kinematic_fit, skeleton_from_markers  # noqa: E402
from tools.made_up_dogs import synthetic  # noqa: E402
from tools.made_up_dogs import synthetic_markers as sm  # noqa: E402

RATE = 100.0
STRIDE_FRAMES = 60.0  # about a stride of the made-up Labrador at 100 Hz, for the walk's length


def capture(frames):
    """(labels, positions (frames, 63, 3) m, measurements) of the Labrador's soft-tissue
    capture of at least ``frames`` frames."""
    dog = synthetic.breed("labrador")
    truth = synthetic.walk(dog, strides=frames / STRIDE_FRAMES + 1, fps=RATE)
    measurements = sm.measurements_of(dog)
    labels, positions = sm.place_markers(
        dog.proportions, truth, measurements, seed=1, noise_mm=2.0, wobble_mm=10.0, gaps=8,
        subject=sm.subject_of(dog), standing=sm.standing_posture(dog, RATE))
    return labels, positions[:frames], measurements


def timed_rebuild(labels, positions, measurements):
    """(rebuild's processor s, fit's processor s, fitted joint positions (frames, joints,
    3) m)."""
    fit = kinematic_fit.fit_pose
    spent, kept = [0.0], []

    def measured(*args, **kwargs):
        start = time.process_time()
        result = fit(*args, **kwargs)
        spent[0] += time.process_time() - start
        kept.append((args[0], result))
        return result

    kinematic_fit.fit_pose = measured
    try:
        start = time.process_time()
        skeleton_from_markers.rebuild(labels, positions, RATE, measurements=measurements)
        total = time.process_time() - start
    finally:
        kinematic_fit.fit_pose = fit
    skeleton, (rotations, root) = kept[-1]
    positions = [root]
    for j, parent in enumerate(skeleton.parents[1:], start=1):
        positions.append(positions[parent] + rotations[skeleton.joints[parent]]
                         @ skeleton.offsets[j])
    return total, spent[0], np.stack(positions, axis=1)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, nargs="+", default=[1000, 3000, 10000])
    parser.add_argument("--save", type=Path, help="keep the fitted poses in this .npz")
    parser.add_argument("--compare", type=Path, help="the .npz of an earlier --save")
    args = parser.parse_args(argv)
    kept = {}
    before = np.load(args.compare) if args.compare else None
    print(f"{'frames':>7s} {'rebuild s/1000':>15s} {'fit s/1000':>11s} {'fit share':>9s}"
          + ("  max diff mm" if before is not None else ""))
    for frames in args.frames:
        labels, positions, measurements = capture(frames)
        total, fit, poses = timed_rebuild(labels, positions, measurements)
        kept[str(frames)] = poses
        row = (f"{frames:7d} {1000 * total / frames:15.3f} {1000 * fit / frames:11.3f} "
               f"{100 * fit / total:8.0f}%")
        if before is not None:
            row += f"  {1000 * np.abs(poses - before[str(frames)]).max():11.5f}"
        print(row)
    if args.save:
        np.savez(args.save, **kept)


if __name__ == "__main__":
    main()
