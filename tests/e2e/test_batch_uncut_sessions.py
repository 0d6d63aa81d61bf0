"""B' from uncut sessions of the shared real dog, as users run batch.py: A and A' are the slow
walk session (4,336 frames, turns and stops) healthy and with a known condition
(``tools/conditions.py``, not the method's model), B another session (2,751 frames). B' is
scored against the truly affected B over the frames that show B's stretch (the validity
benchmark's measure)."""

import numpy as np

from benchmarks import validity as v
from gait_analogy.analogy.timewarp import resample
from tests.conftest import shared_path
from tools import bvh_arrays as ba
from tools import conditions as co


def synthesized_from_sessions(tmp_path, condition_name):
    """(validity case, B' Bvh, B's frames (start, stop) it spans) for the condition."""
    healthy = ba.read(shared_path("dog-captures", "D1_053_KAN01_001.bvh"))
    target = ba.read(shared_path("dog-captures", "D1_047z_KAN01_005.bvh"))
    condition = co.CONDITIONS[condition_name]
    affected = co.apply(healthy, condition, co.BVH_DOG_PAWS)
    truth, times = co.apply_timed(target, condition, co.BVH_DOG_PAWS)
    files = tuple(ba.write(m, tmp_path / f"{r}.bvh") for m, r in
                  ((healthy, "A"), (affected, "A2"), (target, "B")))
    case = v.Case(condition_name, files, (healthy, affected, target), truth, metres=0.01,
                  truth_times=times, product_args=("--paws", v.REAL_PAWS))
    result, stretch, refused = v.run_product(case, tmp_path)
    assert refused is None, refused
    return case, result, stretch


def pelvis_roll(bvh):
    """The pelvis's roll (degrees, (frames,)): how far the line from the right hip to the
    left one rises from the horizontal (Y-up)."""
    positions = ba.world(bvh)[0]
    across = positions[:, bvh.index("LeftUpLeg")] - positions[:, bvh.index("RightUpLeg")]
    return np.degrees(np.arcsin(across[:, 1] / np.linalg.norm(across, axis=1)))


def test_lame_b_prime_from_uncut_sessions_is_near_the_truth(tmp_path):
    case, result, stretch = synthesized_from_sessions(tmp_path, "hind_lameness_LH")
    recovered, error_cm, duration = v.score(case, result, 1.0, True, stretch)
    # A' cut at A's strides to the whole frame, its ends forced onto A's, recovered 0.03
    # (2.21 cm); with frames to spare, where the poses meet: 0.26 (1.68 cm); with the
    # root's change moved to B's phase of the stride: 0.44 (1.28 cm); with each limb's
    # change moved to where B's limb swings as A's did: 0.47 (1.19 cm); with the stride
    # phases of A's cut and B's stretch from their own footfalls (B''s timing 0.93 frames
    # RMS off the condition's time map, up to 2.3, became 0.46, up to 0.9): 0.57 (0.97 cm);
    # each stride's condition made about that stride's own posture (tools/conditions.py)
    # and the limbs' change made by B's own swing (limb_change.change_by_own_motion): 0.65
    # (0.80 cm)
    assert error_cm < 0.83 and recovered > 0.63, (recovered, error_cm)
    assert abs(duration) < 3


def test_the_trunks_roll_with_the_stride_comes_at_bs_phase(tmp_path):
    """A (0.50 m/s, turning) is aligned onto the slow, straight B by their poses a fifth of a
    stride off their footfalls' phase; the hip dysplasia-like condition rolls the trunk 3
    degrees with the stride. B''s pelvis roll was 2.6 degrees RMS off the truth's (B's own
    3.1): the roll came at another moment of B's stride (now 1.2)."""
    case, result, stretch = synthesized_from_sessions(tmp_path, "hip_dysplasia_like")
    truth = ba.cropped(case.truth, *co.corresponding(case.truth_times, *stretch))
    true_roll = pelvis_roll(truth)
    frames = np.clip(np.arange(truth.frames) * result.fps / truth.fps, 0, result.frames - 1)
    roll = resample(pelvis_roll(result)[:, None], frames)[:, 0]
    off = float(np.sqrt(np.mean((roll - true_roll) ** 2)))
    assert off < 1.6, off
    recovered, error_cm, _ = v.score(case, result, 1.0, True, stretch)
    # 0.40 (1.60 cm); with each limb's change moved to where B's limb swings as A's did
    # (the hind limbs a fifth of a stride): 0.46 (1.44 cm); with the stride phases of A's
    # cut and B's stretch from their own footfalls: 0.49 (1.37 cm); each stride's condition
    # made about that stride's own posture (tools/conditions.py) and the limbs' change
    # made by B's own swing (limb_change.change_by_own_motion): 0.62 (1.04 cm)
    assert recovered > 0.60, (recovered, error_cm)
