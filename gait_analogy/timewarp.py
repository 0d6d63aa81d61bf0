"""Time alignment: slope-limited, monotone alignment curves, warping and inversion.

An alignment maps a *source* motion onto the frames of a *target* motion (thesis sec. 3.3,
after Kovar and Gleicher 2003, registration curves). It is found once per motion pair from the
whole pose by dynamic programming over the frame-distance grid, with the steps (1, 1), (1, k)
and (k, 1) for k = 2 .. ``max_slope``. Every step advances both motions, so the curve is
continuous, causal (monotone) and its slope stays within [1 / max_slope, max_slope]. Each step
is charged ``(di + dj) * distance``, so every path from the first frame pair to the last has
the same total weight and no step shape is favoured.

Warping follows the thesis's three cases for each target frame:

- one source frame to one target frame: copy;
- several source frames to one target frame (a (k, 1) step): their mean;
- target frames skipped by a (1, k) step: a cubic spline through the source frames,
  evaluated between the two source frames the step joins.
"""

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline

from .errors import GaitAnalogyError

_BLOCK_ROWS = 256


@dataclass(frozen=True)
class Alignment:
    """The correspondence of a source motion's frames to a target motion's frames.

    Attributes
    ----------
    path : (steps, 2) int array
        Matched (source frame, target frame) pairs, from (0, 0) to the last pair.
    source_time : (target_frames,) float array
        For each target frame, the source frame it corresponds to (fractional where the
        target frame lies between two source frames, the mean where it gathers several).
    span : (target_frames, 2) int array
        The first and last source frame gathered by each target frame (equal for a copy);
        (-1, -1) for a target frame that is interpolated.
    """

    path: np.ndarray
    source_time: np.ndarray
    span: np.ndarray

    @property
    def target_frames(self) -> int:
        return self.source_time.shape[0]


def align(source: np.ndarray, target: np.ndarray, /, *, max_slope: int = 2) -> Alignment:
    """Align ``source`` (n, d) to ``target`` (m, d) pose features; first and last frames meet.

    Parameters
    ----------
    source, target : arrays of shape (frames, features)
        Pose features, already scaled so that a unit means the same in every column.
    max_slope : int
        The largest number of frames of one motion that may pass while the other advances by
        one (2 allows half speed to double speed).

    Examples
    --------
    >>> import numpy as np
    >>> t = np.linspace(0, 2 * np.pi, 90)[:, None]
    >>> a = align(np.sin(t[::2]), np.sin(t))
    >>> a.target_frames, float(a.source_time[-1])
    (90, 44.0)
    """
    source = np.asarray(source, dtype=np.float64)
    target = np.asarray(target, dtype=np.float64)
    n, m = source.shape[0], target.shape[0]
    if max_slope < 2:
        raise GaitAnalogyError(f"max_slope must be at least 2; got {max_slope}")
    if n < 2 or m < 2:
        raise GaitAnalogyError(f"cannot align motions of {n} and {m} frames")
    if not (m - 1) <= max_slope * (n - 1) or not (n - 1) <= max_slope * (m - 1):
        raise GaitAnalogyError(
            f"motions of {n} and {m} frames differ in length by more than the slope limit "
            f"{max_slope}; choose frame ranges that hold the same strides"
        )
    choice = _accumulate(source, target, max_slope)
    path = _backtrack(choice, max_slope)
    source_time, span = _dense_correspondence(path, m)
    return Alignment(path=path, source_time=source_time, span=span)


def _steps(max_slope: int) -> list:
    """Step k: (di, dj). Index 0 is the diagonal."""
    return [(1, 1)] + [(1, k) for k in range(2, max_slope + 1)] + [
        (k, 1) for k in range(2, max_slope + 1)
    ]


def _accumulate(source, target, max_slope):
    """Accumulated cost by rows; returns the chosen step per cell, (n, m) int8 (-1 unreachable)."""
    n, m = source.shape[0], target.shape[0]
    steps = _steps(max_slope)
    depth = max_slope + 1
    cost = np.full((depth, m), np.inf)  # ring buffer of the last rows
    choice = np.full((n, m), -1, dtype=np.int8)
    target_sq = np.einsum("ij,ij->i", target, target)
    for block_start in range(0, n, _BLOCK_ROWS):
        block = source[block_start : block_start + _BLOCK_ROWS]
        distance = (
            np.einsum("ij,ij->i", block, block)[:, None] + target_sq[None, :] - 2 * block @ target.T
        )
        np.maximum(distance, 0.0, out=distance)
        for offset, row_distance in enumerate(distance):
            i = block_start + offset
            row = np.full(m, np.inf)
            if i == 0:
                row[0] = 0.0
                choice[0, 0] = 0
            else:
                best = np.full(m, np.inf)
                for k, (di, dj) in enumerate(steps):
                    if di > i:
                        continue
                    previous = cost[(i - di) % depth]
                    candidate = np.full(m, np.inf)
                    candidate[dj:] = previous[:-dj] + (di + dj) * row_distance[dj:]
                    better = candidate < best
                    best[better] = candidate[better]
                    choice[i, better] = k
                row = best
            cost[i % depth] = row
    if choice[n - 1, m - 1] < 0:
        raise GaitAnalogyError(
            "no alignment within the slope limit joins the first and last frames"
        )
    return choice


def _backtrack(choice, max_slope):
    steps = _steps(max_slope)
    i, j = choice.shape[0] - 1, choice.shape[1] - 1
    path = [(i, j)]
    while i > 0 or j > 0:
        di, dj = steps[choice[i, j]]
        i, j = i - di, j - dj
        path.append((i, j))
    return np.array(path[::-1], dtype=np.int64)


def _dense_correspondence(path, target_frames):
    """Per target frame: the source time and the span of gathered source frames."""
    source_time = np.empty(target_frames)
    span = np.full((target_frames, 2), -1, dtype=np.int64)
    source_time[0] = 0.0
    span[0] = (0, 0)
    for (i0, j0), (i1, j1) in zip(path[:-1], path[1:], strict=True):
        if j1 - j0 == 1:
            span[j1] = (i0 + 1, i1)
            source_time[j1] = 0.5 * (i0 + 1 + i1)
        else:
            skipped = np.arange(j0 + 1, j1)
            source_time[skipped] = i0 + (skipped - j0) / (j1 - j0)
            span[j1] = (i1, i1)
            source_time[j1] = i1
    return source_time, span


def warp(values: np.ndarray, alignment: Alignment) -> np.ndarray:
    """Warp source curves (n, d) onto the target's frames: returns (target_frames, d)."""
    values = np.asarray(values, dtype=np.float64)
    out = np.empty((alignment.target_frames, values.shape[1]))
    lo, hi = alignment.span[:, 0], alignment.span[:, 1]
    gathered = lo >= 0
    copied = gathered & (lo == hi)
    out[copied] = values[lo[copied]]
    several = gathered & (hi > lo)
    if several.any():
        cumulative = np.vstack([np.zeros((1, values.shape[1])), np.cumsum(values, axis=0)])
        count = (hi[several] - lo[several] + 1)[:, None]
        out[several] = (cumulative[hi[several] + 1] - cumulative[lo[several]]) / count
    if not gathered.all():
        spline = CubicSpline(np.arange(values.shape[0]), values, axis=0)
        out[~gathered] = spline(alignment.source_time[~gathered])
    return out


def resample(values: np.ndarray, times: np.ndarray) -> np.ndarray:
    """Cubic-spline samples of curves (n, d) at fractional frame ``times`` (k,): (k, d)."""
    values = np.asarray(values, dtype=np.float64)
    times = np.clip(np.asarray(times, dtype=np.float64), 0, values.shape[0] - 1)
    return CubicSpline(np.arange(values.shape[0]), values, axis=0)(times)


def limit_slope(curve: np.ndarray, max_slope: float) -> np.ndarray:
    """Make a time curve (frames,) strictly increasing with per-frame slope in the limits.

    The first value is kept; each step is clipped to [1 / max_slope, max_slope].
    """
    steps = np.clip(np.diff(curve), 1.0 / max_slope, max_slope)
    return curve[0] + np.concatenate([[0.0], np.cumsum(steps)])


def invert(curve: np.ndarray) -> np.ndarray:
    """Invert a strictly increasing time curve (frames,) that starts at 0.

    ``curve[j]`` is the time, in frames of another motion, of frame j. Returns, for each
    whole frame k = 0 .. floor(curve[-1]) of that other motion, the fractional frame j with
    ``curve(j) = k`` (thesis eq. 10).
    """
    if np.any(np.diff(curve) <= 0):
        raise GaitAnalogyError("a time-alignment curve must be strictly increasing to invert")
    frames = np.arange(int(np.floor(curve[-1] - curve[0] + 1e-9)) + 1) + curve[0]
    return np.interp(frames, curve, np.arange(curve.shape[0], dtype=np.float64))


def refine(source: np.ndarray, target: np.ndarray, alignment: Alignment) -> np.ndarray:
    """Sub-frame source times (target_frames,) of an alignment of features (n, d), (m, d).

    For each target frame, the source frame the alignment chose is moved along the source's
    local direction of motion (its central difference) to the point nearest the target's
    features, by at most one frame; the result is kept non-decreasing, first and last frames
    as they are. An alignment found on whole frames is otherwise off by up to half a frame,
    which shows in fast limb motions.
    """
    source = np.asarray(source, dtype=np.float64)
    target = np.asarray(target, dtype=np.float64)
    n = source.shape[0]
    chosen = np.clip(np.rint(alignment.source_time).astype(np.int64), 1, n - 2)
    velocity = 0.5 * (source[chosen + 1] - source[chosen - 1])
    speed = np.einsum("ij,ij->i", velocity, velocity)
    gap = np.einsum("ij,ij->i", target - source[chosen], velocity)
    offset = np.divide(gap, speed, out=np.zeros_like(gap), where=speed > 0)
    times = chosen + np.clip(offset, -1.0, 1.0)
    times[0], times[-1] = alignment.source_time[0], alignment.source_time[-1]
    return np.clip(np.maximum.accumulate(times), 0, n - 1)
