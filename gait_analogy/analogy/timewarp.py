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
the full search finds (``tests/core/test_timewarp.py``).

Several alignments of motions of the same lengths (the whole pose and each limb of A' onto A)
are searched together (:func:`align_all`): each source frame is one vectorised step over the
bands of all of them, each pair keeping to its own band and finding the path it would alone.
Distances are computed per block of source frames and the rows searched in runs that stay in
the processor's cache; of each cell only the step of least cost is kept, the path is read
back from those, so memory grows with the band's cells at one byte each.

Warping follows the thesis's three cases for each target frame:

- one source frame to one target frame: copy;
- several source frames to one target frame (a (k, 1) step): their mean;
- target frames skipped by a (1, k) step: a cubic spline through the source frames,
  evaluated between the two source frames the step joins.
"""

from dataclasses import dataclass

import numpy as np

from ..errors import GaitAnalogyError
from ..frame_curves import cubic_spline

_BLOCK_ROWS = 256  # at most this many source frames' distances are computed at once
_FULL_SEARCH_PAIRS = 1_000_000
_POOLED_FRAMES = 4  # frames per frame of the coarse alignment
_BAND_RADIUS = 128  # frames searched either side of the coarse alignment's cells
_RUN_CELLS = 16_384  # cells of the rows searched between two choices of steps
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
    return align_all([(source, target)], max_slope=max_slope, search=search,
                     free_ends=free_ends)[0]


def align_all(pairs, /, *, max_slope: int = 2, search: str = "auto",
              guide: int | None = None, free_ends: tuple = (0, 0)) -> list:
    """:func:`align` of several (source, target) pairs at once, one :class:`Alignment` each.

    Every source has the same number of frames n, every target m; the features of each pair
    may differ (the limbs of one motion, say). The pairs are searched together, one
    vectorised step per source frame for all of them, each in its own band and with the
    path it would have alone. ``guide``: for pairs that are features of the same two motions
    (the whole pose and each limb, say), the index of the pair whose pooled alignment sets
    every pair's band in a banded search, instead of each pair's own. ``free_ends``: as
    :func:`align`'s, the same for every pair.
    """
    pairs = [(np.asarray(s, dtype=np.float64), np.asarray(t, dtype=np.float64))
             for s, t in pairs]
    lengths = {(s.shape[0], t.shape[0]) for s, t in pairs}
    if len(lengths) != 1:
        raise GaitAnalogyError(f"motions aligned together must share their lengths; got "
                               f"{sorted(lengths)} frames")
    (n, m), = lengths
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
    sources, targets = [s for s, _ in pairs], [t for _, t in pairs]
    full = (search == "full" or (search == "auto" and n * m <= _FULL_SEARCH_PAIRS)
            or min(n, m) < 2 * _POOLED_FRAMES)
    free = tuple(int(np.clip(f, 0, n - 2)) for f in free_ends)
    left_out = np.zeros(len(pairs))  # each pair's charge of a source frame left out at an end
    # the coarse paths do not depend on the charge: found once for every round
    coarse = None if full else _coarse_paths(sources, targets, max_slope, guide, free)
    for _ in range(_ROUNDS if any(free) else 1):
        if full:
            band = (np.zeros(n, dtype=np.int64), m)
            paths = _search(sources, targets, [band] * len(pairs), max_slope, free, left_out)
        else:
            paths = _banded_search(sources, targets, max_slope, coarse, free, left_out)
        if any(path is None for path in paths) or not any(free):
            break
        costs = np.array([_mean_cost(source, target, path) for source, target, path
                          in zip(sources, targets, paths, strict=True)])
        if np.allclose(costs, left_out):
            break
        left_out = costs
    if any(path is None for path in paths):
        raise GaitAnalogyError(
            "no alignment within the slope limit joins the first and last frames"
        )
    alignments = []
    for path in paths:
        source_time, span = _dense_correspondence(path, m)
        alignments.append(Alignment(path=path, source_time=source_time, span=span))
    return alignments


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


def _coarse_paths(sources, targets, max_slope, guide, free):
    """Each pair's path through its motions pooled over ``_POOLED_FRAMES`` frames, or pair
    ``guide``'s for every pair: the alignments whose bands :func:`_banded_search` searches.

    The coarse alignment takes one more frame per step than ``max_slope`` only where pooling
    rounds the lengths beyond the limit.
    """
    pooled = [(_pool(source), _pool(target)) for source, target in
              (zip(sources, targets, strict=True) if guide is None else
               [(sources[guide], targets[guide])])]
    n_c, m_c = pooled[0][0].shape[0], pooled[0][1].shape[0]
    within = max(n_c - 1, m_c - 1) <= max_slope * (min(n_c, m_c) - 1)
    coarse = [alignment.path for alignment in
              align_all(pooled, max_slope=max_slope if within else max_slope + 1,
                        free_ends=tuple(f // _POOLED_FRAMES for f in free))]
    return coarse * len(sources) if guide is not None else coarse


def _banded_search(sources, targets, max_slope, coarse, free, left_out):
    """The best path of each pair within a band around its ``coarse`` path
    (:func:`_coarse_paths`); ``free`` and ``left_out`` as :func:`_search`'s.

    A pair's band is doubled until the path found keeps ``max_slope`` frames clear of its
    inner edges; at the full width this is the full search.
    """
    n, m = sources[0].shape[0], targets[0].shape[0]
    paths = [None] * len(sources)
    pending, radius = list(range(len(sources))), _BAND_RADIUS
    while pending:
        bands = [_band_around(coarse[p], n, m, radius) for p in pending]
        found = _search([sources[p] for p in pending], [targets[p] for p in pending], bands,
                        max_slope, free, left_out[pending])
        for p, (lo, width), path in zip(pending, bands, found, strict=True):
            if width == m or (path is not None and
                              _clear_of_edges(path, lo, width, m, max_slope)):
                paths[p] = path
        pending = [p for p in pending if paths[p] is None]
        radius *= 2
    return paths


def _pool(features):
    """Means of consecutive groups of ``_POOLED_FRAMES`` frames (the last may be shorter)."""
    n, f = features.shape[0], _POOLED_FRAMES
    starts = np.arange(0, n, f)
    sums = features[starts].copy()
    for k in range(1, f):
        sums[: (n - k - 1) // f + 1] += features[k::f]
    return sums / np.diff(np.r_[starts, n])[:, None]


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


def _common_band(bands, m):
    """One band (lo (n,), width) of an m-frame target that holds every band (lo, width)."""
    lo = np.minimum.reduce([band_lo for band_lo, _ in bands])
    width = max(int((band_lo + band_width - lo).max()) for band_lo, band_width in bands)
    return np.minimum(lo, m - width), width


def _clear_of_edges(path, lo, width, m, margin):
    """True if no cell of ``path`` lies within ``margin`` frames of an inner band edge."""
    i, j = path[:, 0], path[:, 1]
    near_low = (j - lo[i] < margin) & (lo[i] > 0)
    near_high = (lo[i] + width - 1 - j < margin) & (lo[i] + width < m)
    return not (near_low | near_high).any()


def _search(sources, targets, bands, max_slope, free=(0, 0), left_out=None):
    """Slope-limited DP of each pair (n, d) x (m, d) over its band (lo (n,), width); the best
    path of each pair, or None where no path joins the first and last frames. ``free``: the
    sources' first and last frames a path may leave out (see :func:`align`), each charged
    that pair's ``left_out`` (pairs,).

    ``lo`` is non-decreasing; source frame i searches target frames lo[i] + (0 .. width - 1).
    The pairs share one band that holds all of theirs (:func:`_common_band`); to each pair,
    the cells outside its own band are out of reach, so it finds the path it would alone.
    A row of cells holds every pair's band, each between inf cells, so that each source frame
    is one vectorised step for all pairs: the accumulated cost of each step into the row
    (its predecessors' costs plus the weighted distance), and their least. Distances are
    computed for blocks of rows, searched in runs small enough to stay in the processor's
    cache; only a run's rows and the ``max_slope`` before them are kept, and of every cell
    the step of least cost (the first where several tie, as in a cell-by-cell search).
    """
    n, m, pairs = sources[0].shape[0], targets[0].shape[0], len(sources)
    steps = _steps(max_slope)
    lo, width = _common_band(bands, m)
    top = max_slope  # rows kept before the run's: inf before frame 0
    lo_rows = np.r_[np.zeros(top, dtype=np.int64), lo]
    shift = max(int((lo_rows[di:] - lo_rows[:-di]).max()) for di in range(1, max_slope + 1))
    pad = max_slope  # inf cells left of every band, and ``shift`` more on its right
    cells = pad + width + shift  # of one pair in a row
    span = (pairs - 1) * cells + width  # from the first pair's band to the last's
    block_rows = max(int(np.clip(width // 2, 16, _BLOCK_ROWS)), top)
    run_rows = int(np.clip(_RUN_CELLS // span, top, block_rows))
    row_cells = pairs * cells
    cost = np.full((top + run_rows) * row_cells, np.inf)  # the run's rows after ``top`` more
    cost[top * row_cells + pad:: cells][:pairs] = 0.0
    distance = np.full((block_rows, pairs, cells), np.inf)
    # whole rows (of ``row_cells``), so that the operations over a run's rows are on
    # contiguous memory; the rows' cells from ``pad`` on, ``span`` of them, are searched
    weighted = np.empty((max_slope, run_rows, row_cells))
    candidates = np.full((len(steps), run_rows, row_cells), np.inf)
    differs = np.empty((run_rows, row_cells), dtype=bool)
    choice = np.zeros((n, row_cells), dtype=np.int8)
    features = _stacked(sources, targets)
    left_out = np.zeros(pairs) if left_out is None else np.asarray(left_out, dtype=np.float64)
    ends = np.arange(n - 1 - free[1], n)  # the rows a path may end on
    end_cost = np.full((ends.size, pairs), np.inf)  # their costs at the target's last frame
    # per row i and step (di, dj): where the predecessor cells start in row i - di, counted
    # from the start of row i in ``cost``, and the step's weight (di + dj - 2 in ``weights``)
    starts = [(pad + lo_rows[top:] - lo_rows[top - di: top + n - di] - dj - di * row_cells
               ).tolist() for di, dj in steps]
    # each step's predecessor starts, weighted distances and candidates, row by row
    moves = [(starts[q], list(weighted[di + dj - 2, :, pad: pad + span]),
              list(candidates[q, :, pad: pad + span])) for q, (di, dj) in enumerate(steps)]
    (_, _, diagonal), (_, _, second), *others = moves
    add, minimum, last_start, first_end = np.add, np.minimum, free[0], int(ends[0])
    for block_start in range(0, n, block_rows):
        block = slice(block_start, min(block_start + block_rows, n))
        within = distance[: block.stop - block.start, :, pad: pad + width]
        _band_distances(*features, lo[block], width, block, within.transpose(1, 0, 2))
        for pair, (band_lo, band_width) in enumerate(bands):
            _out_of_band(within[:, pair], band_lo[block] - lo[block], band_width)
        rows = distance.reshape(block_rows, row_cells)
        for run_start in range(block.start, block.stop, run_rows):
            count = min(run_rows, block.stop - run_start)
            first = 1 if run_start == 0 else 0
            for weight, step_weighted in enumerate(weighted, start=2):
                np.multiply(rows[run_start - block.start:][:count], float(weight),
                            out=step_weighted[:count])
            for offset in range(first, count):
                i, at = run_start + offset, (top + offset) * row_cells
                for step_starts, step_weighted, step_candidates in moves:
                    start = at + step_starts[i]
                    add(cost[start: start + span], step_weighted[offset], step_candidates[offset])
                row = cost[at + pad: at + pad + span]
                minimum(diagonal[offset], second[offset], out=row)
                for _, _, step_candidates in others:
                    minimum(row, step_candidates[offset], out=row)
                if i <= last_start and lo[i] == 0:
                    row[:: cells][:pairs] = left_out * i  # a path may start here
                if i >= first_end and m - 1 - lo[i] < width:
                    end_cost[i - first_end] = row[m - 1 - lo[i]:: cells][:pairs]
            # the step chosen: how many steps, in order, come before the first of least cost
            best = cost[(top + first) * row_cells: (top + count) * row_cells].reshape(
                count - first, row_cells)
            chosen = choice[run_start + first: run_start + count]
            different = differs[: count - first]
            np.not_equal(candidates[0, first:count], best, out=different)
            np.copyto(chosen, different)
            for q in range(1, len(steps) - 1):
                different &= candidates[q, first:count] != best
                chosen += different
            cost[: top * row_cells] = cost[count * row_cells: (count + top) * row_cells]
    charged = end_cost + np.outer(n - 1 - ends, left_out)
    return [_backtrack(choice.ravel(), np.arange(n) * row_cells + pad + pair * cells - lo,
                       int(ends[np.argmin(charged[:, pair])]), m, steps)
            if np.isfinite(charged[:, pair]).any() else None for pair in range(pairs)]


def _out_of_band(distance, offset, band_width):
    """Make inf the cells of ``distance`` (rows, width) outside a band of ``band_width``
    cells starting at ``offset`` (rows,) in each row."""
    rows, width = distance.shape
    if band_width < width:
        outside = (offset[:, None] + band_width + np.arange(width - band_width)) % width
        np.put_along_axis(distance, outside, np.inf, axis=1)


def _stacked(sources, targets):
    """The pairs' features for distances computed together, as one product each: per source
    (n, d + 2) its frames' -2 s, |s|^2 and 1, per target (d + 2, m) its frames' t, 1 and
    |t|^2 (so that a row times a column is |s - t|^2)."""
    return ([np.column_stack([-2.0 * s, np.einsum("ij,ij->i", s, s), np.ones(len(s))])
             for s in sources],
            # rows in memory order: products with few features are twice as fast
            [np.ascontiguousarray(np.column_stack([t, np.ones(len(t)),
                                                   np.einsum("ij,ij->i", t, t)]).T)
             for t in targets])


def _band_distances(sources, targets, lo, width, block, out):
    """Squared pose distances of every pair's source frames of ``block`` (a slice of rows) to
    target frames lo + (0 .. width - 1), ``lo`` being theirs, written to ``out`` (pairs, rows,
    width); the features as :func:`_stacked` gives them."""
    first, last = int(lo[0]), int(lo[-1])
    columns = slice(first, last + width)
    # the distances to the target frames of the block's bands, then each row's band
    spanned = np.empty((len(sources), block.stop - block.start, last - first + width))
    for pair, (source, target) in enumerate(zip(sources, targets, strict=True)):
        np.matmul(source[block], target[:, columns], out=spanned[pair])
    if first == last:  # a block of the full grid, or of a band standing still
        gathered = spanned
    else:
        pairs, rows, spanned_columns = spanned.shape
        windows = np.lib.stride_tricks.as_strided(
            spanned, (pairs, rows, spanned_columns - width + 1, width),
            spanned.strides + spanned.strides[-1:], writeable=False)
        gathered = windows[:, np.arange(rows), lo - first]
    np.maximum(gathered, 0.0, out=gathered)  # on contiguous memory, then one copy to ``out``
    out[...] = gathered


def _backtrack(choice, row_start, last, m, steps):
    """The path (steps, 2) into cell (``last``, m - 1) of an n x m grid, back to the target's
    first frame (where a path starts), from the step chosen into each cell: that of (i, j) at
    ``choice[row_start[i] + j]``."""
    row_start, chosen = row_start.tolist(), memoryview(choice)
    rows, columns = [di for di, _ in steps], [dj for _, dj in steps]
    i, j = last, m - 1
    taken = []
    while j > 0:
        q = chosen[row_start[i] + j]
        taken.append(q)
        i, j = i - rows[q], j - columns[q]
    moves = np.array(steps, dtype=np.int64)[taken[::-1]]
    return np.vstack([[(i, 0)], (i, 0) + np.cumsum(moves, axis=0)])


def from_first_source_frame(alignment: Alignment) -> Alignment:
    """``alignment`` of the source cropped to the frames its path joins (from its first
    matched source frame to its last), the source's frames numbered from 0 again.

    A path that left frames out at the source's ends (``free_ends``) is, cropped, the path
    the search with fixed ends finds on the cropped source (the same steps at the same cost
    between the same end pairs), so a cut source need not be aligned again.
    """
    path = alignment.path - (alignment.path[0, 0], 0)
    source_time, span = _dense_correspondence(path, alignment.target_frames)
    return Alignment(path=path, source_time=source_time, span=span)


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
        out[~gathered] = cubic_spline(values)(alignment.source_time[~gathered])
    return out


def resample(values: np.ndarray, times: np.ndarray) -> np.ndarray:
    """Cubic-spline samples of curves (n, d) at fractional frame ``times`` (k,): (k, d)."""
    return sampler(values)(times)


def sampler(values: np.ndarray):
    """The cubic spline through curves (n, d), as a function from fractional frame times
    (k,), held within the curves' frames, to samples (k, d): for sampling the same curves
    more than once (:func:`resample` once)."""
    values = np.asarray(values, dtype=np.float64)
    spline = cubic_spline(values)
    last = values.shape[0] - 1

    def sample(times):
        return spline(np.clip(np.asarray(times, dtype=np.float64), 0, last))

    return sample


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
