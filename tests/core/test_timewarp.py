"""Time alignment: slope limits, monotonicity, the thesis's three warping cases, inversion."""

import numpy as np
import pytest

from gait_analogy import timewarp
from gait_analogy.errors import GaitAnalogyError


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
