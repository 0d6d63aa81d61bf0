"""B' from uncut sessions of the shared real dog, as users run batch.py: A and A' are the slow
walk session (4,336 frames, turns and stops) healthy and with a one-limb lameness
(``tools/conditions.py``, not the method's model), B another session (2,751 frames). B' is
scored against the truly lame B over the frames that show B's stretch (the validity
benchmark's measure)."""

from benchmarks import validity as v
from tests.conftest import shared_path
from tools import bvh_arrays as ba
from tools import conditions as co


def test_lame_b_prime_from_uncut_sessions_is_near_the_truth(tmp_path):
    healthy = ba.read(shared_path("dog-captures", "D1_053_KAN01_001.bvh"))
    target = ba.read(shared_path("dog-captures", "D1_047z_KAN01_005.bvh"))
    condition = co.CONDITIONS["hind_lameness_LH"]
    affected = co.apply(healthy, condition, co.BVH_DOG_PAWS)
    truth, times = co.apply_timed(target, condition, co.BVH_DOG_PAWS)
    files = tuple(ba.write(m, tmp_path / f"{r}.bvh") for m, r in
                  ((healthy, "A"), (affected, "A2"), (target, "B")))
    case = v.Case("uncut lameness", files, (healthy, affected, target), truth, metres=0.01,
                  truth_times=times, product_args=("--paws", v.REAL_PAWS))
    result, stretch, refused = v.run_product(case, tmp_path)
    assert refused is None, refused
    recovered, error_cm, duration = v.score(case, result, 1.0, True, stretch)
    # A' cut at A's strides to the whole frame, its ends forced onto A's, recovered 0.03
    # (2.21 cm); with frames to spare, where the poses meet: 0.26 (1.68 cm)
    assert error_cm < 1.9 and recovered > 0.15, (recovered, error_cm)
    assert abs(duration) < 3
