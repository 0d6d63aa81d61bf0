"""Time alignment: slope limits, monotonicity, the thesis's three warping cases, inversion."""

import numpy as np
import pytest

from gait_analogy.analogy import timewarp
from gait_analogy.errors import GaitAnalogyError
from gait_analogy.motion import analysed_together, pose_features
from tools.made_up_dogs import synthetic


def sine(frames, cycles=3.0):
    t = np.linspace(0, 2 * np.pi * cycles, frames)
    return np.stack([np.sin(t), np.cos(2 * t)], axis=1) * 30


def test_identical_motions_align_frame_to_frame():
    x = sine(150)
    alignment = timewarp.align(x, x)
    assert np.array_equal(alignment.source_time, np.arange(150))
    assert np.array_equal(timewarp.warp(x, alignment), x)


@pytest.mark.parametrize("ratio", [0.6, 0.8, 1.25, 1.7])
def test_a_uniformly_slower_motion_is_recovered_within_a_frame(ratio):
    target = sine(200)
    source = sine(int(round(200 * ratio)))
    alignment = timewarp.align(source, target)
    expected = np.arange(200) * (source.shape[0] - 1) / 199
    assert np.abs(alignment.source_time - expected).max() < 1.0
    assert np.all(np.diff(alignment.source_time) > 0), "alignment must be strictly monotone"


def test_steps_respect_the_slope_limit():
    source, target = sine(120), sine(200)
    for max_slope in (2, 3):
        path = timewarp.align(source, target, max_slope=max_slope).path
        steps = np.diff(path, axis=0)
        assert np.all(steps >= 1), "every step advances both motions (continuity, causality)"
        assert np.all(steps <= max_slope)
        assert tuple(path[0]) == (0, 0) and tuple(path[-1]) == (119, 199)


@pytest.mark.parametrize("search", ["full", "banded"])
@pytest.mark.parametrize("ratio", [0.8, 1.0, 1.25])
def test_free_ends_leave_out_the_source_frames_beyond_the_target(search, ratio):
    # the target is a stretch of a longer, slower or faster source with 9 frames more before
    # it and 14 after; given 25 frames to spare at each end, the path starts and ends within
    # a frame of where the target's first and last frames are in the source
    whole = sine(int(round(400 * ratio)), cycles=6.0)
    before, after = 9, 14
    first = int(round(100 * ratio))
    source = whole[first - before: int(round(300 * ratio)) + after + 1]
    target = sine(400, cycles=6.0)[100:301]
    path = timewarp.align(source, target, free_ends=(25, 25), search=search).path
    assert abs(path[0, 0] - before) <= 1 and path[0, 1] == 0
    assert abs(path[-1, 0] - (source.shape[0] - 1 - after)) <= 1 and path[-1, 1] == 200


@pytest.mark.parametrize("search", ["full", "banded"])
@pytest.mark.parametrize("ratio", [0.8, 1.25])
def test_a_free_ends_alignment_cropped_is_that_of_the_cropped_source(search, ratio):
    # the synthesis crops A to the frames its free-ends alignment onto B joins and reuses
    # that alignment: it must be the one the cropped A gets aligned again with fixed ends
    noise = np.random.default_rng(7)
    source = sine(int(round(260 * ratio)), cycles=4.0) + noise.normal(0, 3, (int(round(
        260 * ratio)), 2))
    target = sine(220, cycles=3.4) + noise.normal(0, 3, (220, 2))
    free = timewarp.align(source, target, free_ends=(30, 30), search=search)
    first, last = free.path[0, 0], free.path[-1, 0]
    assert first > 0 or last < source.shape[0] - 1, "the case must leave frames out"
    cropped = timewarp.from_first_source_frame(free)
    again = timewarp.align(source[first:last + 1], target, search=search)
    assert np.array_equal(cropped.path, again.path)
    assert np.array_equal(cropped.source_time, again.source_time)
    assert np.array_equal(cropped.span, again.span)


def test_the_three_warping_cases():
    source = np.arange(10.0)[:, None] ** 2
    # (0,0) copy, (2,1) gathers source 1 and 2, (3,3) skips target 2, then copies.
    path = np.array([(0, 0), (2, 1), (3, 3), (4, 4)])
    source_time, span = timewarp._dense_correspondence(path, 5)
    alignment = timewarp.Alignment(path=path, source_time=source_time, span=span)
    warped = timewarp.warp(source[:5], alignment)[:, 0]
    assert warped[0] == 0.0  # one to one: copy
    assert warped[1] == pytest.approx((1 + 4) / 2)  # several to one: their mean
    assert source_time[2] == pytest.approx(2.5)  # one to several: between source 2 and 3
    assert warped[2] == pytest.approx(2.5**2, abs=1e-9)  # spline through the neighbours
    assert warped[3] == 9.0 and warped[4] == 16.0


def test_lengths_beyond_the_slope_limit_are_refused_with_advice():
    with pytest.raises(GaitAnalogyError, match="slope limit"):
        timewarp.align(sine(50), sine(200))


def test_inversion_of_a_time_curve():
    curve = timewarp.limit_slope(np.arange(100) * 1.3, 2)
    inverse = timewarp.invert(curve)
    assert inverse.shape[0] == int(np.floor(99 * 1.3)) + 1
    assert np.allclose(np.interp(inverse, np.arange(100), curve), np.arange(inverse.shape[0]))


def test_limit_slope_keeps_a_curve_within_its_limits():
    wobbly = np.cumsum(np.r_[0, np.random.default_rng(0).normal(1, 2, 300)])
    limited = timewarp.limit_slope(wobbly, 2)
    steps = np.diff(limited)
    assert steps.min() >= 0.5 - 1e-12 and steps.max() <= 2 + 1e-12


def features(*motions):
    """Pose features of motions analysed together, as the analogy aligns them."""
    return [pose_features(motion) for motion, _ in analysed_together(*motions)]


def long_walk(name, condition=None, *, strides, seed=0):
    """A sample dog (as in samples/, 0.3 degree and 1 mm of noise) walking ``strides``."""
    breed = synthetic.breed(name)
    motion = synthetic.walk(breed, strides=strides)
    if condition:
        motion = synthetic.apply_condition(motion, synthetic.condition(condition), breed)
    return synthetic.add_noise(motion, degrees=0.3, metres=0.001, seed=seed)


def assert_banded_equals_full(source, target):
    full = timewarp.align(source, target, search="full")
    banded = timewarp.align(source, target, search="banded")
    assert np.array_equal(banded.path, full.path), (
        f"banded and full alignments differ at {np.sum(banded.source_time != full.source_time)}"
        f" of {target.shape[0]} frames, by up to "
        f"{np.abs(banded.source_time - full.source_time).max():.0f} frames")
    return full


@pytest.mark.parametrize("healthy, affected, target", [
    (("labrador", None), ("labrador", "hip_dysplasia"), ("german_shepherd", None)),
    (("golden_retriever", None), ("golden_retriever", "muscular_dystrophy"), ("labrador", None)),
])
def test_the_banded_search_finds_the_full_path_on_long_sample_walks(healthy, affected, target):
    b, a, a_prime = features(long_walk(*target, strides=20, seed=1),
                             long_walk(*healthy, strides=20, seed=2),
                             long_walk(*affected, strides=20, seed=3))
    assert b.shape[0] > 1000
    assert_banded_equals_full(a, b)
    assert_banded_equals_full(a_prime, b)


@pytest.mark.parametrize("source, target", [
    (("D1_047z_KAN01_005", 0, None), ("D1_053_KAN01_001", 0, None)),
    (("D1_053_KAN01_001", 0, 3000), ("D1_053_KAN01_001", 1336, None)),
    (("D1_008_KAN01_001", 0, None), ("D1_047z_KAN01_005", 500, 1600)),
])
def test_the_banded_search_finds_the_full_path_on_real_captures(dog_capture, source, target):
    (s_name, s_start, s_stop), (t_name, t_start, t_stop) = source, target
    source_motion = dog_capture(s_name)
    target_motion = dog_capture(t_name)
    target_features, source_features = features(
        target_motion.crop(t_start, t_stop or target_motion.frames),
        source_motion.crop(s_start, s_stop or source_motion.frames))
    assert_banded_equals_full(source_features, target_features)


@pytest.mark.parametrize("strides", [3, 20])
def test_alignments_searched_together_are_the_ones_searched_alone(strides):
    """The whole pose and four groups of its columns (limbs, say) of a lame walk onto the
    healthy one: aligned together, each on its own band or all on the whole pose's, every
    path is the one its pair gives alone (full search at 3 strides, banded at 20)."""
    healthy, affected = features(long_walk("golden_retriever", strides=strides, seed=4),
                                 long_walk("golden_retriever", "muscular_dystrophy",
                                           strides=strides, seed=5))
    groups = [slice(None), slice(9, 21), slice(21, 33), slice(33, 48), slice(48, 60)]
    pairs = [(affected[:, columns], healthy[:, columns]) for columns in groups]
    alone = [timewarp.align(source, target).path for source, target in pairs]
    assert (affected.shape[0] * healthy.shape[0] > 1_000_000) == (strides == 20)
    for guide in (None, 0):
        together = timewarp.align_all(pairs, guide=guide)
        for group, path, alignment in zip(groups, alone, together, strict=True):
            assert np.array_equal(alignment.path, path), (guide, group)


def test_the_banded_search_recovers_a_real_time_warp(dog_capture):
    """A real capture played back at a varying speed (0.65 to 1.55 times) is realigned to
    itself within half a frame (median) and 1.5 frames (95th percentile)."""
    target = features(dog_capture("D1_053_KAN01_001").crop(0, 2400))[0]
    frames = np.arange(1600)
    warp = frames * 1.1 + 50 * np.sin(2 * np.pi * frames / 700)
    assert 0.6 < np.diff(warp).min() and np.diff(warp).max() < 1.6
    source = timewarp.resample(target, warp)
    alignment = assert_banded_equals_full(source, target[: int(warp[-1]) + 1])
    true_source_time = np.interp(np.arange(alignment.target_frames), warp, frames)
    error = np.abs(alignment.source_time - true_source_time)
    assert np.median(error) < 0.5 and np.percentile(error, 95) < 1.5 and error.max() < 3


def test_the_banded_search_keeps_to_the_slope_limit_at_the_length_limit():
    """Lengths where only steps of the slope limit fit: the band still holds that path."""
    target = features(long_walk("labrador", strides=40))[0][:1999]
    source = target[::2]
    alignment = assert_banded_equals_full(source, target)
    assert np.all(np.diff(alignment.path, axis=0) == (1, 2))
