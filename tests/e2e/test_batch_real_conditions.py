"""batch.py synthesize --no-cleanup on the shared real dog with a known condition that is not
the method's own model (``tools/conditions.py``), scored as ``benchmarks/validity.py`` scores
it: the share of the condition B' recovers, by joint positions against the true affected B."""

import pytest

from benchmarks import validity as va
from tests.conftest import shared_path
from tools import bvh_arrays as ba
from tools import conditions as co

A_FRAMES, B_FRAMES = (804, 951), (647, 764)  # three strides of each walk (validity.py's)


@pytest.fixture(scope="module")
def walks():
    """The real walk cut at strides (A) and another session's walk, 15 % bigger (B)."""
    a = ba.cropped(ba.read(shared_path("dog-captures", "D1_053_KAN01_001.bvh")), *A_FRAMES)
    b = ba.cropped(ba.read(shared_path("dog-captures", "D1_008_KAN01_001.bvh")), *B_FRAMES)
    return a, ba.scaled(b, 1.15)


def test_changed_front_paw_paths_are_carried_to_another_dog(walks, tmp_path):
    """Front paws lifted higher and wider at mid-swing, time hurried inside each stride: B'
    recovers at least 0.7 of the change (0.69 when the fit took part of it for a scale of
    the whole swing; 0.76 now) and lasts as long as the true B' (within 1 %)."""
    a, b = walks
    condition = co.CONDITIONS["front_paw_paths"]
    a2 = co.apply(a, condition, co.BVH_DOG_PAWS)
    truth, times = co.apply_timed(b, condition, co.BVH_DOG_PAWS)
    files = tuple(ba.write(m, tmp_path / f"{role}.bvh") for m, role in
                  ((a, "A"), (a2, "A2"), (b, "B")))
    case = va.Case("front paw paths", files, (a, a2, b), truth, metres=0.01,
                   truth_times=times,
                   product_args=("--paws", va.REAL_PAWS, *va.as_cut(a, a2, b)))
    result, stretch, refused = va.run_product(case, tmp_path)
    assert refused is None, refused
    recovered, error_cm, duration = va.score(case, result, 1.0, True, stretch)
    assert recovered >= 0.7, (recovered, error_cm)
    assert abs(duration) < 1.0, duration
