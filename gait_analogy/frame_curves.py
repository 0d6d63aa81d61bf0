"""Curves over frames: Gaussian smoothing and cubic splines through every frame.

The same results as ``scipy.ndimage.gaussian_filter1d`` (its kernel, cut at four sigma, and its
order of sums, so to the last bit) and ``scipy.interpolate.make_interp_spline(k=3)`` (the
not-a-knot cubic spline, to rounding), in numpy and ``scipy.linalg``: importing those two scipy
packages costs a synthesis about 0.13 s of processor time, more than all its smoothing and
splines.
"""

import numpy as np
from scipy.linalg import solve_banded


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
    return solve_banded((1, 1), bands, rhs)
