"""Curves over frames: Gaussian smoothing and cubic splines through every frame.

The same results as ``scipy.ndimage.gaussian_filter1d`` (its kernel, cut at four sigma, and its
order of sums, so to the last bit) and ``scipy.interpolate.make_interp_spline(k=3)`` (the
not-a-knot cubic spline, to rounding), in numpy: importing those two scipy packages costs a
synthesis about 0.13 s of processor time, more than all its smoothing and splines, and
scipy.linalg, whose banded solvers :func:`solve_tridiagonal` stands in for, 0.08 s more.
"""

import numpy as np


def gaussian_kernel(sigma: float, truncate: float = 4.0) -> np.ndarray:
    """The normalised Gaussian of ``sigma`` frames, cut at ``truncate`` sigmas: (2r + 1,)."""
    radius = int(truncate * float(sigma) + 0.5)
    x = np.arange(-radius, radius + 1)
    kernel = np.exp(-0.5 / (sigma * sigma) * x ** 2)
    return kernel / kernel.sum()


def gaussian_smooth(values, sigma: float) -> np.ndarray:
    """``values`` (frames, ...) smoothed over frames by a Gaussian of ``sigma`` frames, the
    first and last frame repeated beyond the ends (scipy's ``mode="nearest"``)."""
    values = np.asarray(values, dtype=np.float64)
    kernel = gaussian_kernel(sigma)
    radius = kernel.size // 2
    frames = values.shape[0]
    padded = np.concatenate([np.repeat(values[:1], radius, axis=0), values,
                             np.repeat(values[-1:], radius, axis=0)])
    out = values * kernel[radius]
    pair = np.empty_like(out)
    for offset in range(radius, 0, -1):  # the outermost pair first, as scipy sums them
        np.add(padded[radius - offset:radius - offset + frames],
               padded[radius + offset:radius + offset + frames], out=pair)
        pair *= kernel[radius - offset]
        out += pair
    return out


def cubic_spline(values):
    """The cubic spline through curves (frames, d) at frames 0, 1, 2 ... (not-a-knot ends:
    the first and last two pieces are one cubic; a parabola through three frames, a line
    through two), as a function from fractional frame times (k,) to samples (k, d); times
    beyond the ends follow the end pieces."""
    values = np.asarray(values, dtype=np.float64)
    slopes = _slopes(values)
    last = values.shape[0] - 1

    def sample(times):
        times = np.asarray(times, dtype=np.float64)
        out = np.empty((times.size, values.shape[1]))
        for begin in range(0, times.size, _CHUNK):  # a few temporaries of a chunk each
            at = times[begin:begin + _CHUNK]
            piece = np.clip(np.floor(at).astype(np.int64), 0, last - 1)
            u = (at - piece)[:, None]
            y0, m0, m1 = values[piece], slopes[piece], slopes[piece + 1]
            step = values[piece + 1] - y0
            # Hermite form of the piece from frame ``piece`` to the next
            out[begin:begin + _CHUNK] = y0 + u * (m0 + u * (3 * step - 2 * m0 - m1
                                                            + u * (m0 + m1 - 2 * step)))
        return out

    return sample


_CHUNK = 2048  # times sampled at once


def _slopes(values):
    """The spline's first derivatives at the frames (frames, d)."""
    frames = values.shape[0]
    if frames < 2:
        raise ValueError(f"a spline needs at least 2 frames; got {frames}")
    steps = np.diff(values, axis=0)
    if frames == 2:
        return np.vstack([steps, steps])
    if frames == 3:
        bend = (steps[1] - steps[0]) / 2
        return np.vstack([steps[0] - bend, steps[0] + bend, steps[1] + bend])
    bands = np.zeros((3, frames))
    bands[0, 2:] = 1.0  # above the diagonal
    bands[1] = 4.0
    bands[2, :-2] = 1.0  # below it
    bands[0, 1], bands[1, 0] = 2.0, 1.0  # not-a-knot at the start
    bands[1, -1], bands[2, -2] = 1.0, 2.0  # and at the end
    rhs = np.empty_like(values)
    rhs[1:-1] = 3 * (steps[:-1] + steps[1:])
    rhs[0] = (5 * steps[0] + steps[1]) / 2
    rhs[-1] = (steps[-2] + 5 * steps[-1]) / 2
    return solve_tridiagonal(bands[2, :-1], bands[1], bands[0, 1:], rhs)


def solve_tridiagonal(below, diagonal, above, rhs):
    """x with ``below[i - 1] x[i - 1] + diagonal[i] x[i] + above[i] x[i + 1] = rhs[i]``: a
    tridiagonal system of n rows, ``below`` and ``above`` (n - 1,), ``diagonal`` (n,), ``rhs``
    (n,) or (n, k) for k right-hand sides; or a block-tridiagonal one, the coefficients
    blocks of two (n - 1, ..., 2, 2) and (n, ..., 2, 2), ``rhs`` (n, ..., 2, k) (the
    dimensions between the first and the blocks' are systems solved side by side).

    By cyclic reduction (every second row eliminated at a time, so each of the log2(n)
    levels is a few array operations), without pivoting: for systems whose diagonal
    dominates or that are symmetric positive definite, to rounding what a banded LU
    solve (LAPACK's, as scipy.linalg gives it) finds.
    """
    diagonal = np.asarray(diagonal, dtype=np.float64)
    rhs = np.asarray(rhs, dtype=np.float64)
    blocks = diagonal.ndim >= 3
    if not blocks:  # scalars as columns of (n, 1), each right-hand side a column
        diagonal = diagonal[:, None]
    lower, upper = np.zeros_like(diagonal), np.zeros_like(diagonal)
    lower[1:] = np.reshape(below, lower[1:].shape)  # lower[i] times x[i - 1]
    upper[:-1] = np.reshape(above, upper[:-1].shape)  # upper[i] times x[i + 1]
    ops = (np.matmul, _inverse_blocks) if blocks else (np.multiply, np.reciprocal)
    solved = _reduced(lower, diagonal, upper, rhs if blocks else rhs.reshape(len(rhs), -1),
                      *ops)
    return solved if blocks else solved.reshape(rhs.shape)


_UNCOUPLED = 1e-20  # couplings times the inverse diagonal below this are left out


def _inverse_blocks(blocks):
    """The inverses of 2 x 2 blocks (..., 2, 2), written out (``np.linalg.inv`` calls LAPACK
    once per block: ten times slower)."""
    (a, b), (c, d) = np.moveaxis(blocks, (-2, -1), (0, 1))
    inverse = np.empty_like(blocks)
    determinant = a * d - b * c
    inverse[..., 0, 0], inverse[..., 0, 1] = d / determinant, -b / determinant
    inverse[..., 1, 0], inverse[..., 1, 1] = -c / determinant, a / determinant
    return inverse


def _reduced(lower, diagonal, upper, rhs, times, inverted):
    """:func:`solve_tridiagonal` of coefficients (n, ..., 2, 2) or (n, 1) with ``lower[0]`` and
    ``upper[-1]`` zero, ``times`` their product with each other and with ``rhs`` and
    ``inverted`` their inverse."""
    n = diagonal.shape[0]
    coupling = max(np.max(np.abs(lower), initial=0.0), np.max(np.abs(upper), initial=0.0))
    if n == 1 or coupling * np.max(np.abs(inverted(diagonal)), initial=0.0) < _UNCOUPLED:
        # each level squares the couplings of a dominant diagonal: once they are below
        # rounding the rows are apart (and going on would make them subnormal, and slow)
        return times(inverted(diagonal), rhs)
    evens, odds = (n + 1) // 2, n // 2
    inverse = inverted(diagonal[1::2])
    odd_lower, odd_upper, odd_rhs = lower[1::2], upper[1::2], rhs[1::2]
    # row 2e takes rows 2e - 1 (times left[e - 1]) and 2e + 1 (times right[e]) away
    left = times(lower[2::2], inverse[:evens - 1])
    right = times(upper[0::2][:odds], inverse)
    reduced_lower = np.zeros_like(diagonal[0::2])
    reduced_upper = np.zeros_like(reduced_lower)
    reduced_diagonal = diagonal[0::2].copy()
    reduced_rhs = rhs[0::2].copy()
    reduced_lower[1:] = -times(left, odd_lower[:evens - 1])
    reduced_diagonal[1:] -= times(left, odd_upper[:evens - 1])
    reduced_rhs[1:] -= times(left, odd_rhs[:evens - 1])
    reduced_diagonal[:odds] -= times(right, odd_lower)
    reduced_upper[:odds] = -times(right, odd_upper)
    reduced_rhs[:odds] -= times(right, odd_rhs)
    even = _reduced(reduced_lower, reduced_diagonal, reduced_upper, reduced_rhs, times,
                    inverted)
    x = np.empty_like(rhs)
    x[0::2] = even
    known = odd_rhs - times(odd_lower, even[:odds])
    inner = min(odds, evens - 1)  # odd rows with an even row after them
    known[:inner] -= times(odd_upper[:inner], even[1:inner + 1])
    x[1::2] = times(inverse, known)
    return x
