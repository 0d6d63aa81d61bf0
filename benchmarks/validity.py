"""How much of a known condition B' recovers: the product against the plain thesis baseline.

For each case, A' and the true B' are A and B with the same known condition; B' is made from
A, A', B by the product (``batch.py synthesize --no-cleanup``, as a user runs it) and by the
baseline (``benchmarks/baseline.py``), and scored against the true B' by joint positions:

- ``err``: RMS distance of every joint (cm), frame by frame at the truth's times, so that a
  wrong duration counts; at the best constant shift of at most a frame (where a clip starts,
  to within a frame, is a convention and no part of a condition);
- ``recovered`` = 1 - err(B') / err(B): 1 is the true B', 0 no better than leaving B as it is
  (B brought to the truth's frame count: at the condition's duration);
- ``dur``: B''s duration against the true B''s (%).

B' spans the frames of B the product chose (on an uncut session its steady stretch; batch.py
prints them): it is scored against the true B' over the same stretch, the truth's frames that
show those frames of B through the condition's own time map, and B over them is what "no
better than leaving B as it is" means. The baseline's B' spans all of B and is scored against
all of the true B'.

Cases: the shared real dog (``../shared/dog-captures``, centimetres, another lab's rig),
cut at strides (given to batch.py as whole frame ranges, so that it takes them as cut) and
uncut, its paws named (``--paws``), with the conditions of ``tools/conditions.py``
(phase-locked, a time warp inside each stride, one-limb lameness, paw paths: not the method's
own model); the bundled made-up dogs (three strides, given as cut) with their own condition
and with those; the made-up dogs as C3D marker captures. A case the product refuses is
printed as refused with its reason.

    .venv/bin/python benchmarks/validity.py [--only NAME_PART] [--keep FOLDER]
"""

import argparse
import re
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from benchmarks.baseline import plain_analogy  # noqa: E402
from gait_analogy import skeleton  # noqa: E402
from gait_analogy.analogy.timewarp import resample  # noqa: E402
from gait_analogy.capture import skeleton_from_markers  # noqa: E402
from tools import bvh_arrays as ba  # noqa: E402
from tools import conditions as co  # noqa: E402
from tools.made_up_dogs import synthetic  # noqa: E402
from tools.made_up_dogs import synthetic_markers as sm  # noqa: E402

SHARED = ROOT.parent / "shared" / "dog-captures"
SAMPLES = ROOT / "samples"
REAL_PAWS = "LH=LeftFoot,LF=LeftHand,RH=RightFoot,RF=RightHand"
SOFT_TISSUE = dict(wobble_mm=10.0, noise_mm=2.0, gaps=8)  # another lab's marker captures
Z_TO_Y_UP = np.array([[1.0, 0, 0], [0, 0, 1], [0, -1, 0]])  # as Blender's BVH exporter turns


@dataclass
class Case:
    """Inputs as files for the product, as arrays for the baseline, and the true B'.

    Positions are compared Z-up in metres: ``metres`` per file unit, ``y_up`` for BVH files
    (Y-up) against Z-up arrays.
    """

    name: str
    files: tuple  # A, A', B paths for batch.py
    arrays: tuple  # A, A', B as Bvh for the baseline
    truth: ba.Bvh
    metres: float = 1.0
    truth_times: np.ndarray | None = None  # the condition's time map (conditions.apply_timed)
    y_up: bool = True
    product_args: tuple = ()


def z_up_metres(positions, metres, y_up):
    """(frames, joints, 3) positions of a Y-up file in Z-up metres (or as they are)."""
    positions = positions * metres
    return np.stack([positions[..., 0], -positions[..., 2], positions[..., 1]], -1) if y_up \
        else positions


def joint_positions(bvh, joints, metres, y_up):
    """Positions (frames, joints, 3), Z-up metres, of the named joints of ``bvh``."""
    positions = ba.world(bvh)[0][:, [bvh.index(j) for j in joints]]
    return z_up_metres(positions, metres, y_up)


def error_cm(result, truth):
    """RMS joint distance (cm) of ``result`` (frames, joints, 3) brought to ``truth``'s frames."""
    flat = result.reshape(result.shape[0], -1)
    return _rms_cm(resample(flat, np.linspace(0, result.shape[0] - 1, truth.shape[0])), truth)


_SHIFTS = np.linspace(-1.0, 1.0, 21)  # frames: where a clip starts, to within a frame


def timed_error_cm(result, result_fps, truth, truth_fps):
    """RMS joint distance (cm) of ``result`` (frames, joints, 3) against ``truth``, frame by
    frame at the same time (a wrong duration counts), at the best constant shift of at most
    a frame (which frame of the motion a clip starts on is a convention, not a condition)."""
    flat = result.reshape(result.shape[0], -1)
    frames = np.arange(truth.shape[0]) * (result_fps / truth_fps)
    return min(_rms_cm(resample(flat, np.clip(frames + shift, 0, result.shape[0] - 1)), truth)
               for shift in _SHIFTS)


def _rms_cm(flat, truth):
    return 100 * float(np.sqrt(np.mean(np.sum((flat.reshape(truth.shape) - truth) ** 2, 2))))


def score(case, result, metres, y_up, stretch=None):
    """(recovered, err cm, duration error %) of a result Bvh against the case's truth.

    ``stretch``: B's frames (start, stop) that the result spans, all of B by default; the
    truth is taken over the frames that show them (the case's ``truth_times``).
    """
    truth, target = case.truth, case.arrays[2]
    if stretch is not None and stretch != (0, target.frames):
        if case.truth_times is None:
            raise ValueError(f"{case.name}: B' spans B's frames {stretch}, and the truth's "
                             "frames for them are not known")
        truth = ba.cropped(truth, *co.corresponding(case.truth_times, *stretch))
        target = ba.cropped(target, *stretch)
    joints = truth.joints
    true = joint_positions(truth, joints, case.metres, case.y_up)
    error = timed_error_cm(joint_positions(result, joints, metres, y_up), result.fps,
                           true, truth.fps)
    recovered = 1 - error / error_cm(joint_positions(target, joints, case.metres, case.y_up),
                                     true)
    duration = 100 * (result.frames * result.frame_time / (truth.frames * truth.frame_time) - 1)
    return recovered, error, duration


def run_product(case, folder):
    """(B' by batch.py as a Bvh (metres, Y-up), B's frames (start, stop) it spans, None), or
    (None, None, the reason it was refused)."""
    out = folder / f"{case.name}_product.bvh"
    command = [sys.executable, str(ROOT / "batch.py"), "synthesize", "--no-cleanup",
               "--healthy", str(case.files[0]), "--affected", str(case.files[1]),
               "--target", str(case.files[2]), "--export-bvh", str(out), *case.product_args]
    done = subprocess.run(command, capture_output=True, text=True, timeout=1800)
    if done.returncode != 0:
        lines = [line for line in done.stderr.splitlines() if "error" in line] or \
            done.stderr.splitlines()[-1:]
        return None, None, lines[-1].removeprefix("gait-analogy: error: ") if lines \
            else "failed"
    (first, last), = re.findall(r"B's frames (\d+)-(\d+)", done.stdout)
    return ba.read(out), (int(first) - 1, int(last)), None


def _write(bvh, folder, name):
    return ba.write(bvh, folder / f"{name}.bvh")


def as_cut(*captures):
    """batch.py options that take each capture's frames as they are (cut at strides)."""
    options = []
    for role, bvh in zip(("healthy", "affected", "target"), captures, strict=True):
        options += [f"--{role}-frames", "1", str(bvh.frames)]
    return tuple(options)


def real_cases(folder):
    """The shared real dog: cut at strides and uncut, three conditions, another size."""
    session = {name: ba.read(SHARED / f"{name}.bvh") for name in
               ("D1_053_KAN01_001", "D1_008_KAN01_001", "D1_009_KAN01_002",
                "D1_047z_KAN01_005")}
    walks = {
        # name: (A, A frames, B, B frames, B's size factor)
        "real walk cut": ("D1_053_KAN01_001", (804, 951), "D1_008_KAN01_001", (647, 764),
                          1.15),
        "real trot cut": ("D1_009_KAN01_002", (232, 324), "D1_009_KAN01_002", (385, 472),
                          0.9),
        "real walk uncut": ("D1_053_KAN01_001", None, "D1_047z_KAN01_005", None, 1.0),
    }
    cases = []
    for label, (a_name, a_frames, b_name, b_frames, factor) in walks.items():
        a = session[a_name] if a_frames is None else ba.cropped(session[a_name], *a_frames)
        b = session[b_name] if b_frames is None else ba.cropped(session[b_name], *b_frames)
        b = ba.scaled(b, factor)
        conditions = co.CONDITIONS if "walk cut" in label else \
            {k: co.CONDITIONS[k] for k in ("hip_dysplasia_like", "hind_lameness_LH")}
        for cond_name, cond in conditions.items():
            name = f"{label}, {cond_name}".replace(" ", "_").replace(",", "")
            a2 = co.apply(a, cond, co.BVH_DOG_PAWS)
            truth, times = co.apply_timed(b, cond, co.BVH_DOG_PAWS)
            files = tuple(_write(m, folder, f"{name}_{r}") for m, r in
                          ((a, "A"), (a2, "A2"), (b, "B")))
            frames = () if a_frames is None else as_cut(a, a2, b)
            cases.append(Case(f"{label}, {cond_name}", files, (a, a2, b), truth,
                              metres=0.01, truth_times=times,
                              product_args=("--paws", REAL_PAWS, *frames)))
    return cases


def made_up_cases(folder):
    """The bundled made-up dogs: their own condition, and the phase-locked conditions."""
    lab, gsd = (ba.read(SAMPLES / f"{n}.bvh") for n in ("labrador_healthy",
                                                         "german_shepherd_healthy"))
    own = ba.read(SAMPLES / "labrador_hip_dysplasia.bvh")
    truth = _synthetic_truth("hip_dysplasia", y_up=True)
    files = (SAMPLES / "labrador_healthy.bvh", SAMPLES / "labrador_hip_dysplasia.bvh",
             SAMPLES / "german_shepherd_healthy.bvh")
    cases = [Case("made-up, own hip dysplasia", files, (lab, own, gsd), truth,
                  product_args=as_cut(lab, own, gsd))]
    for cond_name, cond in co.CONDITIONS.items():
        a2 = co.apply(lab, cond, co.CANINE_PAWS)
        truth, times = co.apply_timed(gsd, cond, co.CANINE_PAWS)
        name = f"madeup_{cond_name}"
        files = (files[0], _write(a2, folder, f"{name}_A2"), files[2])
        cases.append(Case(f"made-up, {cond_name}", files, (lab, a2, gsd), truth,
                          truth_times=times, product_args=as_cut(lab, a2, gsd)))
    return cases


def _synthetic_truth(condition, *, y_up):
    """The noise-free affected German Shepherd, Y-up like the BVH samples, or Z-up."""
    dog = synthetic.breed("german_shepherd")
    motion = synthetic.apply_condition(synthetic.walk(dog, strides=3),
                                       synthetic.condition(condition), dog)
    core = ba.from_motion(skeleton.canine(dog.proportions), motion)
    return ba.in_axes(core, Z_TO_Y_UP) if y_up else core


def marker_cases():
    """The made-up dogs as C3D marker captures, rebuilt into skeletons."""
    files = tuple(SAMPLES / f"{n}.c3d" for n in ("labrador_healthy", "labrador_hip_dysplasia",
                                                 "german_shepherd_healthy"))
    arrays = tuple(ba.from_motion(*skeleton_from_markers.motion_from_c3d(f)[:2]) for f in files)
    truth = _synthetic_truth("hip_dysplasia", y_up=False)
    return [Case("markers, own hip dysplasia", files, arrays, truth, y_up=False)]


def _walk(breed, strides, phase, fps):
    """(Breed, Motion, Bvh Z-up in metres) of a made-up dog walking from stride ``phase``."""
    dog = synthetic.breed(breed)
    motion = synthetic.walk(dog, strides=strides, fps=fps, phase=phase)
    return dog, motion, ba.from_motion(skeleton.canine(dog.proportions), motion)


def mid_stride_cases(folder):
    """The made-up dogs uncut from mid-stride: five strides, A from 30 % and B from 70 % of a
    stride, with the conditions of ``tools/conditions.py``."""
    lab, gsd = (ba.in_axes(_walk(breed, 5, phase, 60.0)[2], Z_TO_Y_UP)
                for breed, phase in (("labrador", 0.3), ("german_shepherd", 0.7)))
    cases = []
    for cond_name in ("hip_dysplasia_like", "hind_lameness_LH"):
        cond = co.CONDITIONS[cond_name]
        a2 = co.apply(lab, cond, co.CANINE_PAWS)
        truth, times = co.apply_timed(gsd, cond, co.CANINE_PAWS)
        files = tuple(_write(m, folder, f"mid_stride_{cond_name}_{role}") for m, role in
                      ((lab, "A"), (a2, "A2"), (gsd, "B")))
        cases.append(Case(f"made-up mid-stride, {cond_name}", files, (lab, a2, gsd), truth,
                          truth_times=times))
    return cases


def soft_tissue_cases(folder):
    """The made-up dogs as another lab's marker captures: five strides from the left hind
    touchdown, 1 cm of soft-tissue movement on bony landmarks and 2 cm on muscle bellies
    (``tools.made_up_dogs.soft_tissue``: each dog its own), 2 mm noise and eight gaps, A, A' and B
    at seeds 0, 1 and 2, with the conditions of ``tools/conditions.py``."""
    dogs = {breed: _walk(breed, 5, 0.0, 100.0) for breed in ("labrador", "german_shepherd")}
    cases = []
    for cond_name in ("hip_dysplasia_like", "hind_lameness_LH"):
        cond = co.CONDITIONS[cond_name]
        truth, times = co.apply_timed(dogs["german_shepherd"][2], cond, co.CANINE_PAWS, up=2)
        captures = (("A", dogs["labrador"], dogs["labrador"][2]),
                    ("A2", dogs["labrador"],
                     co.apply(dogs["labrador"][2], cond, co.CANINE_PAWS, up=2)),
                    ("B", dogs["german_shepherd"], dogs["german_shepherd"][2]))
        files = tuple(sm.write_capture(folder / f"soft_{cond_name}_{role}.c3d", dog,
                                       ba.to_motion(bvh, motion), seed=seed, **SOFT_TISSUE)
                      for seed, (role, (dog, motion, _), bvh) in enumerate(captures))
        arrays = tuple(ba.from_motion(*skeleton_from_markers.motion_from_c3d(f)[:2]) for f in files)
        cases.append(Case(f"soft-tissue markers, {cond_name}", files, arrays, truth,
                          truth_times=times, y_up=False))
    return cases


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", default="", help="run the cases whose name holds this")
    parser.add_argument("--keep", type=Path, help="keep the inputs and results here")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as scratch:
        folder = args.keep or Path(scratch)
        folder.mkdir(parents=True, exist_ok=True)
        cases = (real_cases(folder) + made_up_cases(folder) + marker_cases()
                 + mid_stride_cases(folder) + soft_tissue_cases(folder))
        print(f"{'case':44} {'product':>22} {'baseline':>22}")
        print(f"{'':44} {'recov':>7} {'err cm':>7} {'dur %':>6} {'recov':>7} {'err cm':>7} "
              f"{'dur %':>6}")
        for case in cases:
            if args.only not in case.name:
                continue
            result, stretch, refused = run_product(case, folder)
            line = f"{case.name:44} "
            if result is None:
                line += f"{'refused':>22}"
            else:
                line += "{:7.2f} {:7.2f} {:+6.1f}".format(*score(case, result, 1.0, True,
                                                                  stretch))
            baseline = plain_analogy(*case.arrays)
            line += " {:7.2f} {:7.2f} {:+6.1f}".format(*score(case, baseline, case.metres,
                                                              case.y_up))
            print(line, flush=True)
            if refused:
                print(f"    product refused: {refused}", flush=True)
            elif stretch != (0, case.arrays[2].frames):
                print(f"    B' spans B's frames {stretch[0] + 1}-{stretch[1]} of "
                      f"{case.arrays[2].frames}", flush=True)


if __name__ == "__main__":
    main()
