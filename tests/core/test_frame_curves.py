"""Gaussian smoothing and cubic splines over frames, against scipy's, which they replace."""

import numpy as np
import pytest
from scipy.interpolate import make_interp_spline
from scipy.ndimage import gaussian_filter1d

from gait_analogy import frame_curves as fc


@pytest.mark.parametrize("sigma", [0.5, 1.2, 2.0, 3.7])
def test_smoothing_is_scipys_to_the_last_bit(sigma):
    tips = np.random.default_rng(1).normal(size=(300, 4, 3)).cumsum(axis=0)
    expected = gaussian_filter1d(tips, sigma, axis=0, mode="nearest")
    assert np.array_equal(fc.gaussian_smooth(tips, sigma), expected)
    short = tips[:3]  # fewer frames than the kernel: the end frames held beyond
    assert np.array_equal(fc.gaussian_smooth(short, sigma),
                          gaussian_filter1d(short, sigma, axis=0, mode="nearest"))


def test_a_spline_through_a_cubic_is_that_cubic_everywhere():
    """The not-a-knot spline through 50 frames of a cubic gives the cubic between frames and
    half a frame beyond the ends; it passes through every frame."""
    frames = np.arange(50.0)
    curve = lambda t: np.stack([0.02 * t ** 3 - t ** 2 + 3 * t, -0.5 * t ** 2], axis=1)  # noqa: E731
    spline = fc.cubic_spline(curve(frames))
    times = np.linspace(-0.5, 49.5, 997)
    assert np.abs(spline(times) - curve(times)).max() < 1e-8
    assert np.abs(spline(frames) - curve(frames)).max() < 1e-9


@pytest.mark.parametrize("frames", [4, 5, 9, 200])
def test_a_spline_is_scipys_to_rounding(frames):
    values = np.random.default_rng(frames).normal(size=(frames, 6)).cumsum(axis=0)
    times = np.random.default_rng(0).uniform(0, frames - 1, 5000)  # more than one chunk
    expected = make_interp_spline(np.arange(frames), values, k=3, axis=0)(times)
    assert np.abs(fc.cubic_spline(values)(times) - expected).max() < 1e-12 * np.abs(values).max()


def test_splines_through_three_and_two_frames_are_a_parabola_and_a_line():
    times = np.array([-0.5, 0.25, 1.5, 2.5])
    parabola = fc.cubic_spline(np.array([[1.0], [0.0], [3.0]]))(times)[:, 0]
    assert parabola == pytest.approx(2 * times ** 2 - 3 * times + 1)
    line = fc.cubic_spline(np.array([[1.0], [3.0]]))(times)[:, 0]
    assert line == pytest.approx(1 + 2 * times)


@pytest.mark.parametrize("frames", [2, 3, 8, 9, 1000, 4097])
def test_tridiagonal_systems_are_solved_as_scipy_solves_them(frames):
    """Diagonally dominant systems of any length with many right-hand sides, one, and a
    symmetric positive definite one as smoothing makes it, against scipy.linalg's."""
    from scipy.linalg import solve_banded, solveh_banded

    rng = np.random.default_rng(frames)
    below, above = rng.normal(size=frames - 1), rng.normal(size=frames - 1)
    diagonal = 2.5 + np.abs(rng.normal(size=frames))
    rhs = rng.normal(size=(frames, 6))
    bands = np.zeros((3, frames))
    bands[0, 1:], bands[1], bands[2, :-1] = above, diagonal, below
    expected = solve_banded((1, 1), bands, rhs)
    np.testing.assert_allclose(fc.solve_tridiagonal(below, diagonal, above, rhs), expected,
                               rtol=0, atol=1e-12)
    np.testing.assert_allclose(fc.solve_tridiagonal(below, diagonal, above, rhs[:, 0]),
                               expected[:, 0], rtol=0, atol=1e-12)
    weight = 400.0
    spd = np.zeros((2, frames))
    spd[1] = 1.0 + weight * np.r_[1.0, np.full(max(frames - 2, 0), 2.0), 1.0][:frames]
    spd[0, 1:] = -weight
    np.testing.assert_allclose(fc.solve_tridiagonal(spd[0, 1:], spd[1], spd[0, 1:], rhs),
                               solveh_banded(spd, rhs), rtol=0, atol=1e-9)


def test_block_tridiagonal_systems_of_pairs_side_by_side():
    """Blocks of two for several systems at once: each is the dense solve of its matrix."""
    rng = np.random.default_rng(3)
    frames, systems = 37, 3
    diagonal = rng.normal(size=(frames, systems, 2, 2)) + 6 * np.eye(2)
    below = rng.normal(size=(frames - 1, systems, 2, 2))
    above = rng.normal(size=(frames - 1, systems, 2, 2))
    rhs = rng.normal(size=(frames, systems, 2, 1))
    found = fc.solve_tridiagonal(below, diagonal, above, rhs)
    for s in range(systems):
        dense = np.zeros((2 * frames, 2 * frames))
        for i in range(frames):
            dense[2 * i:2 * i + 2, 2 * i:2 * i + 2] = diagonal[i, s]
            if i:
                dense[2 * i:2 * i + 2, 2 * i - 2:2 * i] = below[i - 1, s]
                dense[2 * i - 2:2 * i, 2 * i:2 * i + 2] = above[i - 1, s]
        expected = np.linalg.solve(dense, rhs[:, s].reshape(-1))
        np.testing.assert_allclose(found[:, s].reshape(-1), expected, rtol=0, atol=1e-12)
    none = fc.solve_tridiagonal(below[:, :0], diagonal[:, :0], above[:, :0], rhs[:, :0])
    assert none.shape == (frames, 0, 2, 1)  # no systems (a fit where no DOF keeps a(t))
