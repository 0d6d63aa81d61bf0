"""C3D import figures: 63 markers at 200 Hz for 10 s, 100 s and 1,000 s of capture.

For each length, a file is written with ``gait_analogy.c3d.write_c3d`` in a temporary folder,
then each measurement runs in a fresh process (so peak memory is its own):

- ezc3d alone: ``ezc3d.c3d(path)`` in-process, as a plain script would;
- read: ``read_c3d`` (child reader process, transfer, conversion to metres);
- scene: ``read_c3d`` then the scene build (one empty per marker, bulk keyframes) with bpy;
- operator: ``bpy.ops.gait.import_c3d`` end to end.

Peak memory is the largest resident set of the measuring process and of its reader child.
Usage: ``python benchmarks/import_c3d.py [--seconds 10 100 1000] [--repeat 3]``.
"""

import argparse
import json
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
MARKERS, RATE = 63, 200.0


def peak_mb():
    own = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    child = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    return max(own, child) / 1024.0


def write_file(path, seconds):
    from gait_analogy.c3d import write_c3d

    frames = int(seconds * RATE)
    rng = np.random.default_rng(0)
    t = np.arange(frames)[:, None] / RATE
    base = rng.uniform(-0.5, 0.5, (MARKERS, 3))
    positions = np.empty((frames, MARKERS, 3))
    positions[..., 0] = base[:, 0] + 1.2 * np.sin(0.3 * t)
    positions[..., 1] = base[:, 1] + 0.1 * np.sin(11.0 * t)
    positions[..., 2] = 0.5 + base[:, 2] + 0.03 * np.cos(11.0 * t)
    for marker in range(0, MARKERS, 7):  # some gaps, as in real captures
        start = rng.integers(0, max(frames - 50, 1), 3)
        for s in start:
            positions[s: s + 40, marker] = np.nan
    write_c3d(path, [f"M{i:02d}" for i in range(MARKERS)], positions, RATE)


def measure(kind, path):
    """Run one measurement in this process; returns a dict of figures."""
    if kind == "ezc3d":
        import ezc3d

        start = time.perf_counter()
        capture = ezc3d.c3d(str(path), extract_forceplat_data=False)
        seconds = time.perf_counter() - start
        return {"seconds": seconds, "frames": int(capture["data"]["points"].shape[2]),
                "peak_mb": peak_mb()}
    if kind == "read":
        from gait_analogy.c3d import read_c3d

        start = time.perf_counter()
        capture = read_c3d(path)
        return {"seconds": time.perf_counter() - start, "frames": capture.frame_count,
                "reader": capture.reader, "peak_mb": peak_mb()}
    import bpy

    import batch

    batch.load_extension()
    batch.empty_scene()
    scene = bpy.context.scene
    scene.render.fps = int(RATE)
    if kind == "operator":
        start = time.perf_counter()
        bpy.ops.gait.import_c3d(filepath=str(path), frame_rate="SET")
        return {"seconds": time.perf_counter() - start, "peak_mb": peak_mb()}
    from gait_analogy_extension.gait_analogy.c3d import read_c3d
    from gait_analogy_extension.scene import markers

    start = time.perf_counter()
    capture = read_c3d(path)
    read_seconds = time.perf_counter() - start
    start = time.perf_counter()
    frames = markers.scene_frames(capture, RATE)
    markers.build_markers(scene, capture, "bench", frames=frames)
    return {"read_seconds": read_seconds, "build_seconds": time.perf_counter() - start,
            "keys": int(capture.valid.sum()) * 3, "peak_mb": peak_mb()}


def run(kind, path, repeat):
    """The measurement in ``repeat`` fresh processes; per figure the smallest (on a shared
    machine the least disturbed run)."""
    runs = []
    for _ in range(repeat):
        done = subprocess.run([sys.executable, __file__, "--measure", kind, str(path)],
                              capture_output=True, text=True, check=True)
        runs.append(json.loads(done.stdout.strip().splitlines()[-1]))
    return {key: min(r[key] for r in runs) if isinstance(runs[0][key], float) else runs[0][key]
            for key in runs[0]}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, nargs="+", default=[10, 100, 1000])
    parser.add_argument("--repeat", type=int, default=1,
                        help="runs of each measurement; the smallest figures are printed")
    parser.add_argument("--measure", nargs=2, metavar=("KIND", "PATH"), help=argparse.SUPPRESS)
    parser.add_argument("--write", nargs=2, metavar=("SECONDS", "PATH"), help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.write:
        write_file(Path(args.write[1]), float(args.write[0]))
        return
    if args.measure:
        print(json.dumps(measure(args.measure[0], Path(args.measure[1]))))
        return
    print(f"{MARKERS} markers at {RATE:g} Hz; seconds and peak resident memory (MB)")
    header = ("capture", "frames", "file MB", "ezc3d s", "ezc3d MB", "read s", "reader",
              "read MB", "build s", "keys", "scene MB", "operator s", "operator MB")
    print(" | ".join(header))
    with tempfile.TemporaryDirectory(prefix="gait-bench-") as folder:
        for seconds in args.seconds:
            path = Path(folder) / f"capture_{seconds:g}s.c3d"
            # written in a child: a process's peak memory passes on to the processes it starts
            subprocess.run([sys.executable, __file__, "--write", f"{seconds}", str(path)],
                           check=True)
            ezc3d_alone, read, scene, operator = (
                run(kind, path, args.repeat) for kind in ("ezc3d", "read", "scene", "operator"))
            row = (f"{seconds:g} s", f"{read['frames']}", f"{path.stat().st_size / 1e6:.0f}",
                   f"{ezc3d_alone['seconds']:.2f} ({ezc3d_alone['frames']} frames)",
                   f"{ezc3d_alone['peak_mb']:.0f}", f"{read['seconds']:.2f}", read["reader"],
                   f"{read['peak_mb']:.0f}", f"{scene['build_seconds']:.2f}",
                   f"{scene['keys']}", f"{scene['peak_mb']:.0f}",
                   f"{operator['seconds']:.2f}", f"{operator['peak_mb']:.0f}")
            print(" | ".join(row), flush=True)
            path.unlink()


if __name__ == "__main__":
    main()
