"""The known conditions of ``tools/conditions.py`` on an uncut real session: the same change
over thousands of frames as on a clip, paws on the floor through their stance, and the time
map that tells which affected frames show which healthy ones."""

import numpy as np
import pytest

from tests.conftest import shared_path
from tools import bvh_arrays as ba
from tools import conditions as co


@pytest.fixture(scope="module")
def session():
    """The shared real dog's uncut slow walk (4,336 frames, turns and stops), its Capture."""
    bvh = ba.read(shared_path("dog-captures", "D1_053_KAN01_001.bvh"))
    return bvh, co.Capture(bvh, co.BVH_DOG_PAWS)


def stance_heights(capture):
    """Each paw tip's height (file units) where it is lowest: the 10th percentile, (4,)."""
    return np.array([np.percentile(capture.tips[label] @ capture.up, 10)
                     for label in co.PAW_LABELS])


@pytest.mark.parametrize("name", sorted(co.CONDITIONS))
def test_the_paws_stay_on_the_floor_through_their_stance(session, name):
    """A raised pelvis, a pitched trunk, a cut hip range or a hiked side leave every paw's
    stance where the healthy paw's is (centimetres; 2.3 cm hovering before)."""
    bvh, healthy = session
    affected, _ = co.apply_timed(bvh, co.CONDITIONS[name], co.BVH_DOG_PAWS)
    lifted = stance_heights(co.Capture(affected, co.BVH_DOG_PAWS)) - stance_heights(healthy)
    assert np.abs(lifted).max() < 0.5, lifted


def test_a_long_session_gets_the_change_a_clip_gets(session):
    """The hip's range is cut over 4,336 frames as over a clip of them: over the clip's
    strides the left hip's range of motion is the clip's within 2 degrees, and the
    hind paws' usual height stays within 3 cm of the healthy one (it rose by 22 cm when limb
    angles collected whole turns over the session)."""
    bvh, healthy = session
    cond = co.CONDITIONS["hip_dysplasia_like"]
    whole, times = co.apply_timed(bvh, cond, co.BVH_DOG_PAWS)
    whole = co.Capture(whole, co.BVH_DOG_PAWS)
    clip = co.Capture(co.apply(ba.cropped(bvh, 804, 952), cond, co.BVH_DOG_PAWS),
                      co.BVH_DOG_PAWS)
    for label in ("LH", "RH"):
        rise = np.median(whole.tips[label] @ whole.up) - np.median(healthy.tips[label] @ healthy.up)
        assert abs(rise) < 3.0, (label, rise)
    top, middle = healthy.chains["LH"][:2]
    start, stop = co.corresponding(times, 804, 952)
    in_session = np.degrees(np.ptp(whole.sagittal(top, middle)[start:stop]))
    assert in_session == pytest.approx(np.degrees(np.ptp(clip.sagittal(top, middle))), abs=2.0)


@pytest.mark.parametrize("frames", [(1507, 1625), (804, 952)])
def test_a_stride_keeps_its_own_posture_whatever_the_session_holds(session, frames):
    """The hip's range is cut about each stride's own neutral, not about its mean over the
    session (standing, turning, trotting): over two strides the hips' mean angle with the
    condition applied to the whole session is the one with it applied to a clip of those
    strides within 1 degree (2.7 to 5.5 degrees off when the range was cut about the
    session's mean)."""
    bvh, healthy = session
    cond = co.CONDITIONS["hip_dysplasia_like"]
    whole, times = co.apply_timed(bvh, cond, co.BVH_DOG_PAWS)
    clip, clip_times = co.apply_timed(ba.cropped(bvh, *frames), cond, co.BVH_DOG_PAWS)
    whole, clip = co.Capture(whole, co.BVH_DOG_PAWS), co.Capture(clip, co.BVH_DOG_PAWS)
    in_session = slice(*co.corresponding(times, *frames))
    in_clip = slice(*co.corresponding(clip_times, 0, frames[1] - frames[0]))
    for label in ("LH", "RH"):
        top, middle = healthy.chains[label][:2]
        off = np.degrees(whole.sagittal(top, middle)[in_session].mean()
                         - clip.sagittal(top, middle)[in_clip].mean())
        assert abs(off) < 1.0, (label, off)


def test_the_neutral_over_a_stride_takes_out_the_stride_and_keeps_the_trend():
    """A swing of 20 degrees about a neutral that drifts by 6 degrees over ten strides: the
    mean over the stride around each frame is the drifting neutral (within 0.05 degrees
    inside, the first and last whole stride's at the ends), and over a capture shorter than
    a stride its mean."""
    phase = np.arange(600) / 60.0
    neutral = 30.0 + 0.01 * np.arange(600)
    angle = neutral + 20.0 * np.sin(2 * np.pi * phase)
    found = co.over_stride(angle, phase)
    assert np.abs(found[30:-30] - neutral[30:-30]).max() < 0.05
    assert found[:30] == pytest.approx(neutral[30], abs=0.05)
    assert found[-30:] == pytest.approx(neutral[-31], abs=0.05)
    assert co.over_stride(angle[:40], phase[:40]) == pytest.approx(angle[:40].mean())


def test_the_time_map_gives_the_affected_frames_of_a_stretch(session):
    """Each stride 10 % longer: the frames showing a stretch of the healthy session are
    about 10 % further on and 10 % more, whole session or stretch."""
    bvh, _ = session
    affected, times = co.apply_timed(bvh, co.CONDITIONS["hip_dysplasia_like"], co.BVH_DOG_PAWS)
    assert len(times) == affected.frames
    assert co.corresponding(times, 0, bvh.frames) == (0, affected.frames)
    start, stop = co.corresponding(times, 651, 1000)
    assert start == pytest.approx(1.1 * 651, abs=0.1 * 60)
    assert stop - start == pytest.approx(1.1 * 349, abs=0.1 * 60)
    assert np.all(np.diff(times) >= 0)
