"""Where B' loses on the soft-tissue marker captures, and what the marker rebuild costs.

The cases of ``benchmarks/validity.py`` (``soft_tissue_cases``) run through ``batch.py`` as a
user runs them, from the marker captures, with A and A' or B the dogs' true motions as BVH
files instead, and all three as BVH files; each scored as ``validity.score`` does (B for "no
better than B" the rebuilt one). Then, per joint, B''s error, the rebuilt B's own and the error
of the change B' - B against the truth's change; and on the BVH motions B' with one part the
truth's change carried perfectly onto B: the root's rotation, its position, each limb, each
joint of the lame hind limb (the left).

    .venv/bin/python benchmarks/soft_tissue_breakdown.py [--keep FOLDER]
"""

import argparse
import sys
import tempfile
from dataclasses import replace
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Slerp

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from benchmarks import validity as va  # noqa: E402
from tools import bvh_arrays as ba  # noqa: E402
from tools import conditions as co  # noqa: E402

LIMBS = {"left hind": ("thigh_L", "shin_L", "hock_L", "rear_paw_L"),
         "right hind": ("thigh_R", "shin_R", "hock_R", "rear_paw_R"),
         "left fore": ("scapula_L", "upper_arm_L", "forearm_L", "metacarpus_L", "front_paw_L"),
         "right fore": ("scapula_R", "upper_arm_R", "forearm_R", "metacarpus_R",
                        "front_paw_R")}
PARTS = {"root rotation": ("pelvis",), "root position": (),
         **LIMBS, **{f"left hind {j}": (j,) for j in LIMBS["left hind"]},
         "trunk and head": ("lumbar", "thorax", "neck", "head")}


def z_up(bvh):
    """A Y-up Bvh (as batch.py exports) in Z-up axes, its local rotations those of the core."""
    return ba.in_axes(bvh, va.Z_TO_Y_UP.T)


def at_truth_times(result, truth):
    """``result`` resampled at ``truth``'s frame times, at the best shift within a frame (as
    ``validity.timed_error_cm`` scores): local rotations (list of Rotation) and root (frames, 3).
    """
    joints = truth.joints
    true = ba.world(truth)[0]
    best = None
    for shift in va._SHIFTS:
        times = np.clip(np.arange(truth.frames) * (result.fps / truth.fps) + shift, 0,
                        result.frames - 1)
        rotations = [Slerp(np.arange(result.frames), r)(times)
                     for r in ba.local_rotations(result)]
        root = np.stack([np.interp(times, np.arange(result.frames), c)
                         for c in ba.root_positions(result).T], 1)
        positions = ba.world(result, rotations, root)[0][:, [result.index(j) for j in joints]]
        error = _rms_cm(positions, true)
        if best is None or error < best[0]:
            best = error, rotations, root
    return best[1], best[2]


def _rms_cm(positions, true):
    return 100 * float(np.sqrt(np.mean(np.sum((positions - true) ** 2, 2))))


def oracle(rebuilt, true_b, truth, times):
    """The truth's change carried perfectly onto the rebuilt B: per joint, local rotations
    ({joint: Rotation} at the truth's frames) rebuilt(t) true_b(t)^-1 truth, and the root
    rebuilt(t) - true_b(t) + truth, at B's moments ``times`` (the condition's time map)."""
    def at(bvh):
        frames = np.arange(bvh.frames)
        rotations = [Slerp(frames, r)(times) for r in ba.local_rotations(bvh)]
        root = np.stack([np.interp(times, frames, c) for c in ba.root_positions(bvh).T], 1)
        return rotations, root
    (mine, mine_root), (theirs, theirs_root) = at(rebuilt), at(true_b)
    changed = ba.local_rotations(truth)
    rotations = {name: mine[rebuilt.index(name)] * theirs[true_b.index(name)].inv()
                 * changed[truth.index(name)] for name in truth.joints}
    return rotations, mine_root - theirs_root + ba.root_positions(truth)


def substituted(result, truth, found, perfect, joints, with_root):
    """RMS error (cm) of ``result`` (its motion ``found`` at the truth's frames: rotations,
    root) with the local rotations of ``joints`` and, if ``with_root``, the root's position
    those of ``perfect`` (:func:`oracle`)."""
    rotations = [perfect[0][name] if name in joints else r
                 for name, r in zip(result.joints, found[0], strict=True)]
    place = perfect[1] if with_root else found[1]
    positions = ba.world(result, rotations, place)[0][:, [result.index(j) for j in truth.joints]]
    return _rms_cm(positions, ba.world(truth)[0])


def scored(case, folder, label):
    """Print the product's figure on ``case``; B' (Y-up Bvh) and B's frames, or None."""
    result, stretch, refused = va.run_product(case, folder)
    if refused:
        print(f"{label}: refused: {refused}")
        return None
    recovered, error, duration = va.score(case, result, 1.0, True, stretch)
    print(f"{label}: recovered {recovered:.2f}, {error:.2f} cm, {duration:+.1f} %")
    return result


def substitutions(case, true_b, result):
    """Print B' with each part the truth's change carried perfectly onto B (:func:`oracle`):
    meaningful where B is the true B (the BVH motions); on a rebuilt B, whose segments' twist
    is 10 to 30 degrees off the bones' from frame to frame, the truth's change turned into
    those frames is no perfect change."""
    target = va.joint_positions(case.arrays[2], case.truth.joints, case.metres, case.y_up)
    floor = va.error_cm(target, va.joint_positions(case.truth, case.truth.joints,
                                                   case.metres, case.y_up))
    found, truth = z_up(result), z_up(case.truth)
    motion = at_truth_times(found, truth)
    perfect = oracle(z_up(case.arrays[2]), true_b, truth, case.truth_times)
    for part, joints in PARTS.items():
        cm = substituted(found, truth, motion, perfect, set(joints), part == "root position")
        print(f"    {part:28} the truth's: {1 - cm / floor:5.2f}, {cm:.2f} cm")


def per_joint(case, true_b, result, rebuilt):
    """Print per joint (RMS cm over the truth's frames): B' from the truth, the rebuilt B
    from the true B, and the change B' - B from the truth's change (B at the condition's
    time map), with the truth's change for its size."""
    truth = case.truth
    found = z_up(result)
    rotations, root = at_truth_times(found, truth)
    mine = ba.world(found, rotations, root)[0]
    rebuilt_at, true_at = (_positions_at(b, case.truth_times) for b in (rebuilt, true_b))
    true = ba.world(truth)[0]
    print(f"    {'joint':14} {'B-prime':>8} {'B':>6} {'change':>7} {'truth change':>13}")
    for name in truth.joints:
        p, r, t, c = (x[:, b.index(name)] for x, b in ((mine, found), (rebuilt_at, rebuilt),
                                                        (true_at, true_b), (true, truth)))
        print(f"    {name:14} {_rms(p - c):8.2f} {_rms(r - t):6.2f} "
              f"{_rms((p - r) - (c - t)):7.2f} {_rms(c - t):13.2f}")


def _positions_at(bvh, times):
    frames = np.arange(bvh.frames)
    rotations = [Slerp(frames, r)(times) for r in ba.local_rotations(bvh)]
    root = np.stack([np.interp(times, frames, c) for c in ba.root_positions(bvh).T], 1)
    return ba.world(bvh, rotations, root)[0]


def _rms(difference):
    return 100 * float(np.sqrt(np.mean(np.sum(difference**2, 1))))


def bvh_files(case, folder):
    """A, A', B of ``case`` as the dogs' true motions in BVH files (no markers), and the
    case of them."""
    dogs = {breed: va._walk(breed, 5, 0.0, 100.0) for breed in ("labrador", "german_shepherd")}
    cond_name = case.name.split(", ")[1]
    lab, gsd = dogs["labrador"][2], dogs["german_shepherd"][2]
    a2 = co.apply(lab, co.CONDITIONS[cond_name], co.CANINE_PAWS, up=2)
    arrays = tuple(ba.in_axes(m, va.Z_TO_Y_UP) for m in (lab, a2, gsd))
    files = tuple(ba.write(m, folder / f"motions_{cond_name}_{role}.bvh")
                  for m, role in zip(arrays, ("A", "A2", "B"), strict=True))
    truth = ba.in_axes(case.truth, va.Z_TO_Y_UP)
    return va.Case(f"{case.name} (BVH)", files, arrays, truth, truth_times=case.truth_times)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--keep", type=Path, help="keep the inputs and results here")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as scratch:
        folder = args.keep or Path(scratch)
        folder.mkdir(parents=True, exist_ok=True)
        true_b = va._walk("german_shepherd", 5, 0.0, 100.0)[2]
        for case in va.soft_tissue_cases(folder):
            motions = bvh_files(case, folder)
            b = va.joint_positions(case.arrays[2], case.truth.joints, 1.0, False)
            print(f"{case.name}: the rebuilt B {_rms_cm(b, ba.world(true_b)[0]):.2f} cm from "
                  f"the true B")
            result = scored(case, folder, "  A, A', B from markers")
            scored(replace(case, files=(*case.files[:2], motions.files[2])), folder,
                   "  A, A' from markers, B the true motion")
            scored(replace(case, files=(*motions.files[:2], case.files[2])), folder,
                   "  A, A' the true motions, B from markers")
            if result is not None:
                per_joint(case, true_b, result, case.arrays[2])
            truth_result = scored(motions, folder, "  A, A', B the true motions (BVH)")
            if truth_result is not None:
                substitutions(motions, true_b, truth_result)


if __name__ == "__main__":
    main()
