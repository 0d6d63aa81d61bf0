"""batch.py synthesize --no-cleanup on the shared real dog with a known condition that is not
the method's own model (``tools/conditions.py``), scored as ``benchmarks/validity.py`` scores
it: the share of the condition B' recovers, by joint positions against the true affected B."""

from benchmarks import validity as va
from tests.conftest import shared_path
from tools import bvh_arrays as ba
from tools import conditions as co

A_FRAMES, B_FRAMES = (804, 951), (647, 764)  # three strides of each walk (validity.py's)
SPARE = 60  # frames either side of the cut that the condition is applied over


def cut_at_strides(session, frames, condition):
    """(healthy, affected) Bvh cut at the same strides, the frames (start, stop) of
    ``session``, as a user cuts both captures at the same footfalls: the condition applied
    over them and ``SPARE`` frames either side, the affected motion cut where it shows them
    (applied to the cut alone, the affected motion leaves out the frames that would show
    moments before or after it)."""
    start, stop = frames[0] - SPARE, frames[1] + SPARE
    around = ba.cropped(session, start, stop)
    affected, times = co.apply_timed(around, condition, co.BVH_DOG_PAWS)
    cut = co.corresponding(times, frames[0] - start, frames[1] - start)
    return ba.cropped(around, frames[0] - start, frames[1] - start), ba.cropped(affected, *cut)


def test_changed_front_paw_paths_are_carried_to_another_dog(tmp_path):
    """Front paws lifted higher and wider at mid-swing, time hurried inside each stride, the
    real walk and another session's walk (15 % bigger) cut at strides: B' recovers at least
    0.78 of the change (0.73 when the fit took part of it for a scale of the whole swing and
    the travel wobbled with A''s alignment; 0.80 now) and lasts as long as the true B' (within
    1 %)."""
    condition = co.CONDITIONS["front_paw_paths"]
    a, a2 = cut_at_strides(ba.read(shared_path("dog-captures", "D1_053_KAN01_001.bvh")),
                           A_FRAMES, condition)
    b, truth = cut_at_strides(
        ba.scaled(ba.read(shared_path("dog-captures", "D1_008_KAN01_001.bvh")), 1.15),
        B_FRAMES, condition)
    files = tuple(ba.write(m, tmp_path / f"{role}.bvh") for m, role in
                  ((a, "A"), (a2, "A2"), (b, "B")))
    case = va.Case("front paw paths", files, (a, a2, b), truth, metres=0.01,
                   product_args=("--paws", va.REAL_PAWS, *va.as_cut(a, a2, b)))
    result, stretch, refused = va.run_product(case, tmp_path)
    assert refused is None, refused
    recovered, error_cm, duration = va.score(case, result, 1.0, True, stretch)
    assert recovered >= 0.78, (recovered, error_cm)
    assert abs(duration) < 1.0, duration
