"""Time alignment: slope-limited, monotone alignment curves, warping and inversion.

An alignment maps a *source* motion onto the frames of a *target* motion (thesis sec. 3.3,
after Kovar and Gleicher 2003, registration curves). It is found once per motion pair from the
whole pose by dynamic programming over the frame-distance grid, with the steps (1, 1), (1, k)
and (k, 1) for k = 2 .. ``max_slope``. Every step advances both motions, so the curve is
continuous, causal (monotone) and its slope stays within [1 / max_slope, max_slope]. Each step
is charged ``(di + dj) * distance``, so every path from the first frame pair to the last has
the same total weight and no step shape is favoured.

Up to a million frame pairs (1,000 x 1,000 frames) the whole grid is searched. Beyond, the
motions are first pooled over 4 frames and aligned (recursively, the same way), and the full
resolution search keeps to a band of 128 frames either side of that coarse path, so time and
memory grow with the frames, not their square; the band is doubled wherever the best path in
it comes near its edge. On long sample walks and on real captures the banded path is the one
the full search finds (``tests/core/test_timewarp.py``). Each source frame is one vectorised
step over its band; the step taken into each cell is recovered afterwards in bulk.

Warping follows the thesis's three cases for each target frame:

- one source frame to one target frame: copy;
- several source frames to one target frame (a (k, 1) step): their mean;
- target frames skipped by a (1, k) step: a cubic spline through the source frames,
  evaluated between the two source frames the step joins.
"""

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import make_interp_spline

from .errors import GaitAnalogyError

_BLOCK_ROWS = 256  # source frames whose distances are computed at once
_FULL_SEARCH_PAIRS = 1_000_000
_POOLED_FRAMES = 4  # frames per frame of the coarse alignment
_BAND_RADIUS = 128  # frames searched either side of the coarse alignment's cells
_ROUNDS = 4  # searches at most, with free ends, to find the charge of a frame left out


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


def align(source: np.ndarray, target: np.ndarray, /, *, max_slope: int = 2,
          search: str = "auto", free_ends: tuple = (0, 0)) -> Alignment:
    """Align ``source`` (n, d) to ``target`` (m, d) pose features; first and last frames meet,
    or the source's within ``free_ends``.

    Parameters
    ----------
    source, target : arrays of shape (frames, features)
        Pose features, already scaled so that a unit means the same in every column.
    max_slope : int
        The largest number of frames of one motion that may pass while the other advances by
        one (2 allows half speed to double speed).
    search : {"auto", "full", "banded"}
        "full" searches every frame pair (time and memory grow with n * m); "banded" searches
        a band of frames around a coarse alignment of the motions pooled over a few frames
        (time and memory grow with n + m; the band is widened until the best path in it
        keeps clear of its edges). "auto" searches fully up to a million frame pairs
        (1,000 x 1,000 frames), banded beyond.
    free_ends : (int, int)
        How many of the source's first and last frames the alignment may leave out: the
        target's first frame meets one of the source's first ``free_ends[0] + 1`` frames and
        its last one of the source's last ``free_ends[1] + 1``, where the poses match best (a
        source cut with a few frames to spare at each end, so that its ends need not be right
        to the frame). Of such paths, which leave out more or fewer frames, the one of least
        mean cost per step weight is taken: every frame left out is charged that mean
        (found by a few rounds of Dinkelbach's iteration), so that shorter paths are not
        favoured for their fewer steps.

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
    if search not in ("auto", "full", "banded"):
        raise GaitAnalogyError(f"search must be 'auto', 'full' or 'banded'; got {search!r}")
    if n < 2 or m < 2:
        raise GaitAnalogyError(f"cannot align motions of {n} and {m} frames")
    if not (m - 1) <= max_slope * (n - 1) or not (n - 1) <= max_slope * (m - 1):
        raise GaitAnalogyError(
            f"motions of {n} and {m} frames differ in length by more than the slope limit "
            f"{max_slope}; choose frame ranges that hold the same strides"
        )
    free = tuple(int(np.clip(f, 0, n - 2)) for f in free_ends)
    full = search == "full" or (search == "auto" and n * m <= _FULL_SEARCH_PAIRS)
    left_out = 0.0  # the charge of a source frame left out at either end
    for _ in range(_ROUNDS if any(free) else 1):
        if full or min(n, m) < 2 * _POOLED_FRAMES:
            path = _search(source, target, np.zeros(n, dtype=np.int64), m, max_slope, free,
                           left_out)
        else:
            path = _banded_search(source, target, max_slope, free, left_out)
        if path is None or np.isclose(_mean_cost(source, target, path), left_out):
            break
        left_out = _mean_cost(source, target, path)
    if path is None:
        raise GaitAnalogyError(
            "no alignment within the slope limit joins the first and last frames"
        )
    source_time, span = _dense_correspondence(path, m)
    return Alignment(path=path, source_time=source_time, span=span)


def _mean_cost(source, target, path):
    """The cost of ``path`` (steps, 2) per unit of its steps' weight (see :func:`_search`)."""
    steps = np.diff(path, axis=0)
    weight = steps.sum(axis=1)
    gaps = source[path[1:, 0]] - target[path[1:, 1]]
    return float(np.sum(weight * np.einsum("ij,ij->i", gaps, gaps)) / weight.sum())


def _steps(max_slope: int) -> list:
    """Step k: (di, dj). Index 0 is the diagonal."""
    return [(1, 1)] + [(1, k) for k in range(2, max_slope + 1)] + [
        (k, 1) for k in range(2, max_slope + 1)
    ]


def _banded_search(source, target, max_slope, free, left_out):
    """The best path within a band around the alignment of the pooled motions, (steps, 2).

    The coarse alignment takes one more frame per step than ``max_slope`` only where pooling
    rounds the lengths beyond the limit. The band is doubled until the path found keeps
    ``max_slope`` frames clear of its inner edges; at the full width this is the full search.
    """
    pooled_source, pooled_target = _pool(source), _pool(target)
    n_c, m_c = pooled_source.shape[0], pooled_target.shape[0]
    within = max(n_c - 1, m_c - 1) <= max_slope * (min(n_c, m_c) - 1)
    coarse = align(pooled_source, pooled_target,
                   max_slope=max_slope if within else max_slope + 1,
                   free_ends=tuple(f // _POOLED_FRAMES for f in free)).path
    n, m = source.shape[0], target.shape[0]
    radius = _BAND_RADIUS
    while True:
        lo, width = _band_around(coarse, n, m, radius)
        path = _search(source, target, lo, width, max_slope, free, left_out)
        if width == m or (path is not None and _clear_of_edges(path, lo, width, m, max_slope)):
            return path
        radius *= 2


def _pool(features):
    """Means of consecutive groups of ``_POOLED_FRAMES`` frames (the last may be shorter)."""
    starts = np.arange(0, features.shape[0], _POOLED_FRAMES)
    counts = np.diff(np.r_[starts, features.shape[0]])[:, None]
    return np.add.reduceat(features, starts, axis=0) / counts


def _band_around(coarse_path, n, m, radius):
    """Band of the full grid around a path of the pooled grid: (lo (n,) int64, width).

    Each source frame i searches target frames lo[i] .. lo[i] + width - 1: the frames of the
    pooled cells the path crosses, widened by ``radius`` target frames on each side.
    """
    f = _POOLED_FRAMES
    rows, columns = coarse_path[:, 0], coarse_path[:, 1]
    pooled_rows = -(-n // f)  # the path may leave out pooled rows at its ends (free ends)
    lo = np.full(pooled_rows, m, dtype=np.int64)
    hi = np.full(pooled_rows, -1, dtype=np.int64)
    np.minimum.at(lo, rows, columns * f)
    np.maximum.at(hi, rows, columns * f + f - 1)
    # pooled rows a (k, 1) step passes over: between their neighbours
    lo = np.minimum.accumulate(lo[::-1])[::-1]
    hi = np.maximum.accumulate(hi)
    lo = np.clip(np.repeat(lo, f)[:n] - radius, 0, m - 1)
    hi = np.clip(np.repeat(hi, f)[:n] + radius, 0, m - 1)
    width = int((hi - lo).max()) + 1
    return np.minimum(lo, m - width), width


def _clear_of_edges(path, lo, width, m, margin):
    """True if no cell of ``path`` lies within ``margin`` frames of an inner band edge."""
    i, j = path[:, 0], path[:, 1]
    near_low = (j - lo[i] < margin) & (lo[i] > 0)
    near_high = (lo[i] + width - 1 - j < margin) & (lo[i] + width < m)
    return not (near_low | near_high).any()


def _search(source, target, lo, width, max_slope, free=(0, 0), left_out=0.0):
    """Slope-limited DP over the band ``lo`` (n,), ``width``; the best path, or None.
    ``free``: the source's first and last frames the path may leave out (see :func:`align`),
    each charged ``left_out``.

    ``lo`` is non-decreasing; source frame i searches target frames lo[i] + (0 .. width - 1).
    The steps (1, k) and (k, 1) have the same weight, so each row takes the diagonal, then per
    k the cheaper of those two predecessors plus the weighted distance. The first step of least
    cost wins a tie, as in a cell-by-cell search.
    """
    n, m = source.shape[0], target.shape[0]
    steps = _steps(max_slope)
    top = max_slope  # rows of inf before frame 0, where (k, 1) steps would start
    lo_rows = np.r_[np.zeros(top, dtype=np.int64), lo]
    shift = max(int((lo_rows[di:] - lo_rows[:-di]).max()) for di in range(1, max_slope + 1))
    pad = max_slope  # inf cells left of every band row, and ``shift`` more on its right
    cost = np.full((top + n, pad + width + shift), np.inf)
    cost[top, pad] = 0.0
    distance = _band_distances(source, target, lo, width)
    # per stored row r and step (di, dj): where the predecessor cells start in row r - di
    starts = {step: (pad + lo_rows[top:] - lo_rows[top - step[0]: top + n - step[0]]
                     - step[1]).tolist() for step in steps}
    diagonal = starts[(1, 1)]
    sides = [(k, starts[(1, k)], starts[(k, 1)]) for k in range(2, max_slope + 1)]
    weights = np.arange(2, max_slope + 2, dtype=np.float64)[:, None, None]
    scratch = np.empty(width)
    for block_start in range(0, n, _BLOCK_ROWS):
        weighted = weights * distance[block_start: block_start + _BLOCK_ROWS]
        for offset in range(1 if block_start == 0 else 0, weighted.shape[1]):
            i = block_start + offset
            r = i + top
            row = cost[r, pad: pad + width]
            start = diagonal[i]
            np.add(cost[r - 1, start: start + width], weighted[0, offset], out=row)
            for k, along, down in sides:
                a, d = along[i], down[i]
                np.minimum(cost[r - 1, a: a + width], cost[r - k, d: d + width], out=scratch)
                scratch += weighted[k - 1, offset]
                np.minimum(row, scratch, out=row)
            if i <= free[0] and lo[i] == 0:
                row[0] = left_out * i  # the path may start here
    ends = np.arange(n - 1 - free[1], n)
    last = cost[top + ends, pad + m - 1 - lo[ends]] + left_out * (n - 1 - ends)
    if not np.isfinite(last).any():
        return None
    choice = _choices(cost[top:], distance, lo, pad, steps)
    return _backtrack(choice, lo.tolist(), int(ends[np.argmin(last)]), m, steps)


def _band_distances(source, target, lo, width):
    """Squared pose distances of each source frame i to target frames lo[i] + (0 .. width - 1)."""
    n = source.shape[0]
    distance = np.empty((n, width))
    target_sq = np.einsum("ij,ij->i", target, target)
    source_sq = np.einsum("ij,ij->i", source, source)
    # a block's products span its rows' bands: about rows + width target frames
    rows = int(np.clip(width // 2, 16, _BLOCK_ROWS))
    for block_start in range(0, n, rows):
        block = slice(block_start, min(block_start + rows, n))
        block_lo = lo[block]
        first, last = int(block_lo[0]), int(block_lo[-1])
        # |t|^2 - 2 s.t over the target frames of the block's bands, then each row's band
        spanned = np.multiply(source[block] @ target[first: last + width].T, -2.0)
        spanned += target_sq[first: last + width]
        out = distance[block]
        if first == last:  # a block of the full grid, or of a band standing still
            out[:] = spanned
        else:
            windows = np.lib.stride_tricks.sliding_window_view(spanned, width, axis=1)
            out[:] = windows[np.arange(out.shape[0]), block_lo - first]
        out += source_sq[block, None]
        np.maximum(out, 0.0, out=out)
    return distance


def _choices(cost, distance, lo, pad, steps):
    """The step into each band cell of least accumulated cost: (n, width) int8 step indices,
    the first such step where several tie."""
    n, width = distance.shape
    windows = np.lib.stride_tricks.sliding_window_view(cost, width, axis=1)
    choice = np.zeros((n, width), dtype=np.int8)
    candidate = np.empty((_BLOCK_ROWS, width))
    for block_start in range(1, n, _BLOCK_ROWS):
        block = slice(block_start, min(block_start + _BLOCK_ROWS, n))
        rows = np.arange(block.start, block.stop)
        best = cost[block, pad: pad + width]
        out = candidate[: rows.shape[0]]
        for k in range(len(steps) - 1, -1, -1):
            di, dj = steps[k]
            previous = np.maximum(rows - di, 0)
            np.multiply(distance[block], di + dj, out=out)
            out += windows[previous, pad + lo[rows] - lo[previous] - dj]
            out[rows < di] = np.inf
            np.putmask(choice[block], out == best, k)
    return choice


def _backtrack(choice, lo, last, m, steps):
    """The path (steps, 2) ending at source frame ``last``, target frame m - 1, back to the
    target's first frame (every cell of which is a start)."""
    i, j = last, m - 1
    path = [(i, j)]
    while j > 0:
        di, dj = steps[choice[i, j - lo[i]]]
        i, j = i - di, j - dj
        path.append((i, j))
    return np.array(path[::-1], dtype=np.int64)


def _dense_correspondence(path, target_frames):
    """Per target frame: the source time and the span of gathered source frames."""
    source_time = np.empty(target_frames)
    span = np.full((target_frames, 2), -1, dtype=np.int64)
    source_time[0] = path[0, 0]
    span[0] = path[0, 0]
    (i0, j0), (i1, j1) = path[:-1].T, path[1:].T
    dj = j1 - j0
    one = dj == 1  # (1, 1) or (k, 1): gathers source frames i0 + 1 .. i1
    span[j1[one], 0], span[j1[one], 1] = i0[one] + 1, i1[one]
    source_time[j1[one]] = 0.5 * (i0[one] + 1 + i1[one])
    many = ~one  # (1, k): copies i1 at j1, interpolates the target frames skipped
    span[j1[many], 0], span[j1[many], 1] = i1[many], i1[many]
    source_time[j1[many]] = i1[many]
    for skipped in range(1, int(dj.max())):
        step = dj > skipped
        source_time[j0[step] + skipped] = i0[step] + skipped / dj[step]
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
        spline = make_interp_spline(np.arange(values.shape[0]), values, k=3, axis=0)
        out[~gathered] = spline(alignment.source_time[~gathered])
    return out


def resample(values: np.ndarray, times: np.ndarray) -> np.ndarray:
    """Cubic-spline samples of curves (n, d) at fractional frame ``times`` (k,): (k, d)."""
    values = np.asarray(values, dtype=np.float64)
    times = np.clip(np.asarray(times, dtype=np.float64), 0, values.shape[0] - 1)
    return make_interp_spline(np.arange(values.shape[0]), values, k=3, axis=0)(times)


def limit_slope(curve: np.ndarray, max_slope: float) -> np.ndarray:
    """Make a time curve (frames,) strictly increasing with per-frame slope in the limits.

    The first value is kept; each step is clipped to [1 / max_slope, max_slope].
    """
    steps = np.clip(np.diff(curve), 1.0 / max_slope, max_slope)
    return curve[0] + np.concatenate([[0.0], np.cumsum(steps)])


def invert(curve: np.ndarray, origin: float | None = None) -> np.ndarray:
    """Invert a strictly increasing time curve (frames,).

    ``curve[j]`` is the time, in frames of another motion, of frame j. Returns, for each
    whole frame k = 0 .. floor(curve[-1] - curve[0]) of that other motion, at the time
    ``origin + k`` (``origin`` is ``curve[0]`` unless given), the fractional frame j with
    ``curve(j) = origin + k`` (thesis eq. 10); held at the first or last frame where that
    time lies before or after the curve.
    """
    if np.any(np.diff(curve) <= 0):
        raise GaitAnalogyError("a time-alignment curve must be strictly increasing to invert")
    origin = curve[0] if origin is None else origin
    frames = np.arange(int(np.floor(curve[-1] - curve[0] + 1e-9)) + 1) + origin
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
