"""Strides matched between captures: the strides of one motion most like another's, and the
frames of one session that show given frames of another session of the same dog.

Takes two motions' :class:`strides.Gait` (their strides, steady stretches and stride phase)
and gives (start, stop) frame ranges; strides are compared by speed relative to the trunk,
turn, duration and duty factor, each against the tolerances of a steady stretch.
"""

import numpy as np

from .footfall_patterns import reference_strides
from .phase_ranges import PHASE_SLACK
from .strides import DUTY_STEP, EVEN, TURN_DEG, Gait


def matching_strides(source: Gait, like: list, like_size: float, begin: float,
                     span: float, *, fewer: bool = False,
                     like_usual: tuple | None = None) -> tuple | None:
    """The whole strides of one of ``source``'s steady stretches to cut ``span`` strides from
    stride phase ``begin`` (0..1) from, those most like the strides ``like``.

    ``like``: :class:`strides.Stride` list of the motion to match (the target's strides, or the
    healthy strides already chosen), of a dog whose trunk is ``like_size`` m long. Strides
    are compared one by one where there are as many, else on average: speed relative to the
    trunk, turn, duration and duty factor, each against the tolerance of a steady stretch
    (30 %, 45 degrees, 30 %, 0.15). With ``fewer``, where no stretch holds enough strides,
    the stretches holding the most are compared (the cut then repeats whole strides, see
    :func:`phase_ranges.match_ranges`). Returns ``((start, stop), strides)``: the frames (the last
    touchdown included) and the :class:`strides.Stride` list; None when no steady stretch holds
    enough strides (with ``fewer``: when the source has none). ``like_usual``: for strides of
    the same dog, (median speed m/s, median duration s) of the moving strides of the motion
    ``like`` comes from: speeds and durations are then compared relative to each motion's
    usual ones, since a condition slows a whole session.
    """
    needed = max(1, int(np.ceil(begin + span - PHASE_SLACK)))
    usual = None
    if like_usual is not None:
        usual = (float(np.median([s.speed for s in source.strides])),
                 float(np.median([s.duration for s in source.strides])))
    wanted = _features(like, like_size, like_usual)
    best = None
    for stretch in source.stretches:
        inside = source.strides_within((stretch.start, stretch.stop))
        count = min(needed, len(inside)) if fewer else needed
        for k in range(len(inside) - count + 1):
            window = inside[k:k + count]
            have = _features(window, source.size, usual)
            if len(window) != len(like):
                have, want = have.mean(axis=0), wanted.mean(axis=0)
            else:
                want = wanted
            rank = (-count, float(np.mean(np.sum((have - want) ** 2, axis=-1))))
            if best is None or rank < best[0]:
                best = (rank, window)
    if best is None:
        return None
    window = best[1]
    return (window[0].start, min(window[-1].stop + 1, source.footfalls.frames)), window


_GAP = 1.0  # the cost of a stride of one session left without a match in the other
_ALIGNED = 0.6  # two sessions are one when this share of the shorter one's strides match


def session_frames(source: Gait, like: Gait, frames: tuple) -> tuple | None:
    """The (start, stop) frames of ``source`` that show the frames ``frames`` (start, stop)
    of ``like``: two sessions of one dog, the second (``source``) the first with a condition
    (slower, other footfalls).

    Each session's whole sequence of left hind strides (touchdown to touchdown, standing and
    turning included) is told by its stride durations relative to the session's median one,
    and, where both dogs move, speeds relative to the median and turns; the two sequences are
    aligned stride for stride in order, a stride of either left unmatched where the detector
    found one more or one fewer (Needleman-Wunsch, a gap costing one steady tolerance). Each
    end of ``frames`` goes to the same phase of the stride of ``source`` matched to its own
    stride (or to the nearest matched one's neighbour). None when the sessions do not align
    (fewer than 60 % of the shorter one's strides matched within the tolerances: another
    session) or an end's stride is more than one stride from a matched one.
    """
    mine, theirs = _stride_sequence(source), _stride_sequence(like)
    if not len(mine) or not len(theirs):
        return None
    cost = np.sum((theirs[:, None] - mine[None]) ** 2, axis=-1)  # (like, source)
    cost = np.where(np.isnan(cost), _nan_free(theirs, mine), cost)
    pairs = _aligned(cost)
    if sum(cost[i, j] < 2.0 for i, j in pairs) < _ALIGNED * min(cost.shape):
        return None
    matched = np.array(pairs)
    frame_numbers = np.arange(source.phase.size, dtype=np.float64)

    def shown(frame):
        phase = like.phase[frame]
        k = int(np.floor(phase))
        i, j = matched[np.argmin(np.abs(matched[:, 0] - k))]
        if abs(i - k) > 1:
            return None
        return float(np.interp(j + phase - i, source.phase, frame_numbers))

    start, end = shown(frames[0]), shown(frames[1] - 1)
    if start is None or end is None or end - start < 1:
        return None
    # A cut to the first or last frame of ``like`` goes to the capture's own within a tenth of
    # a stride: the stride phase is extrapolated there, and no frames are lost.
    if frames[0] == 0 and np.interp(start, frame_numbers, source.phase) - source.phase[0] \
            <= PHASE_SLACK:
        start = 0
    if frames[1] == like.phase.size and \
            source.phase[-1] - np.interp(end, frame_numbers, source.phase) <= PHASE_SLACK:
        end = source.phase.size - 1
    return int(round(start)), int(round(end)) + 1


def _stride_sequence(gait):
    """(strides, 3): log duration, speed (relative to the session's medians) and turn of each
    left hind stride of ``gait``, in steady tolerances; speed and turn NaN where the dog does
    not move."""
    pairs = reference_strides(gait.footfalls)
    durations = np.array([b - a for a, b in pairs], dtype=np.float64)
    moving = {s.start: s for s in gait.strides}
    speed = np.median([s.speed for s in gait.strides]) if gait.strides else 1.0
    rows = []
    for (a, _), duration in zip(pairs, durations, strict=True):
        s = moving.get(a)
        rows.append([np.log(duration / np.median(durations)) / EVEN,
                     np.log(s.speed / speed) / EVEN if s else np.nan,
                     s.turn / TURN_DEG if s else np.nan])
    return np.array(rows).reshape(-1, 3)


def _nan_free(theirs, mine):
    """The cost of strides compared by duration alone (where either dog stands)."""
    return (theirs[:, None, 0] - mine[None, :, 0]) ** 2


def _aligned(cost):
    """The (row, column) pairs of the cheapest in-order alignment of a cost matrix, a row or a
    column left unmatched costing ``_GAP``."""
    n, m = cost.shape
    total = np.zeros((n + 1, m + 1))
    total[:, 0], total[0, :] = np.arange(n + 1) * _GAP, np.arange(m + 1) * _GAP
    for i in range(1, n + 1):
        for j in range(1, m + 1):
            total[i, j] = min(total[i - 1, j - 1] + cost[i - 1, j - 1],
                              total[i - 1, j] + _GAP, total[i, j - 1] + _GAP)
    pairs, i, j = [], n, m
    while i > 0 and j > 0:
        if np.isclose(total[i, j], total[i - 1, j - 1] + cost[i - 1, j - 1]):
            pairs.append((i - 1, j - 1))
            i, j = i - 1, j - 1
        elif np.isclose(total[i, j], total[i - 1, j] + _GAP):
            i -= 1
        else:
            j -= 1
    return pairs[::-1]


def _features(strides, size, usual=None):
    """(strides, 4) speed, turn, duration, duty factor of each stride, in steady tolerances:
    speed relative to ``size`` (m) and duration in seconds, or both relative to ``usual``
    (speed m/s, duration s)."""
    speed, duration = usual if usual is not None else (size, 1.0)
    return np.array([[np.log(s.speed / speed) / EVEN, s.turn / TURN_DEG,
                      np.log(s.duration / duration) / EVEN, s.duty / DUTY_STEP]
                     for s in strides])


def describe_strides(strides: list) -> str:
    """E.g. ``"3 strides at 0.71 m/s, 0.84 s each, turning 4 degrees a stride"``."""
    return (f"{len(strides)} stride{'s' if len(strides) != 1 else ''} at "
            f"{np.mean([s.speed for s in strides]):.2f} m/s, "
            f"{np.mean([s.duration for s in strides]):.2f} s each, turning "
            f"{round(float(np.mean([s.turn for s in strides])))} degrees a stride")
