"""Footfalls: when each paw is on the ground, from its tip's height and speed.

The one contact detector of the extension: strides, gait names, the report and the footskate
cleanup all use :func:`find_footfalls`. Paw trajectories are arrays (frames, 4, 3) of paw-tip
positions in metres, Z-up, paws in the order ``PAW_LABELS`` = LH, LF, RH, RF. Frames are 0-based
indices; a range is ``(start, stop)`` like a slice (``stop`` excluded).
"""

from dataclasses import dataclass

import numpy as np

from .. import skeleton as sk
from ..errors import GaitAnalogyError
from ..frame_curves import gaussian_smooth
from ..motion import Motion
from ..runs import run_bounds, runs
from .paws import PAW_LABELS, PAW_NAMES

_SMOOTH_S = 0.02  # Gaussian smoothing of paw trajectories before detection (s)
_MIN_VALID = 0.5  # fraction of frames a paw must have data in
_STILL = 0.005  # fraction of the dog's size per second: speeds this close are equally slow
_LOW = 0.1  # a stance goes on while the paw is within this fraction of its lift above ground
_WOBBLE = 3.0  # a wobbling tip's stance ends are looked for this many wobbles off its plant
_BRISK = 0.2  # ... and placed where its speed passes this share of its swing speed (95th pct.)
_WOBBLY = 0.15  # ... when the wobble is more than this share of the paws' lift in swing


def _paw_index(paw) -> int:
    if isinstance(paw, str):
        if paw not in PAW_LABELS:
            raise GaitAnalogyError(f"unknown paw {paw!r}; paws are {', '.join(PAW_LABELS)}")
        return PAW_LABELS.index(paw)
    return int(paw)


@dataclass(frozen=True)
class Footfalls:
    """Which paws are planted on which frames.

    ``contact`` is a boolean array (frames, 4), True where the paw (LH, LF, RH, RF) is in
    stance; ``fps`` the frame rate (frames per second).
    """

    contact: np.ndarray
    fps: float

    @property
    def frames(self) -> int:
        return self.contact.shape[0]

    def touchdowns(self, paw) -> np.ndarray:
        """Frames (int array) that begin a stance of ``paw`` (a label or 0..3) after frame 0."""
        c = self.contact[:, _paw_index(paw)]
        return np.flatnonzero(c[1:] & ~c[:-1]) + 1

    def liftoffs(self, paw) -> np.ndarray:
        """Frames (int array) that begin a swing of ``paw`` after frame 0."""
        c = self.contact[:, _paw_index(paw)]
        return np.flatnonzero(~c[1:] & c[:-1]) + 1

    def stances(self, paw) -> list:
        """(start, stop) frame ranges of the stances of ``paw``, cut at the motion's ends."""
        return runs(self.contact[:, _paw_index(paw)])


def paw_tips(skeleton: sk.Skeleton, motion: Motion, paws: tuple = sk.PAWS) -> np.ndarray:
    """World positions (frames, 4, 3) in metres of the end sites of ``paws`` (LH, LF, RH, RF
    joints; by default the canine skeleton's), by forward kinematics."""
    positions, rotations = sk.forward_kinematics(skeleton, motion)
    ends = sk.end_positions(skeleton, positions, rotations)
    return np.stack([ends[paw] for paw in paws], axis=1)


def find_footfalls(
    paw_tips: np.ndarray,
    fps: float,
    *,
    size: float | None = None,
    min_stance: float = 0.04,
    min_swing: float = 0.08,
    rolling: bool = False,
) -> Footfalls:
    """Find when each paw is planted, from its height and horizontal speed.

    Parameters
    ----------
    paw_tips : (frames, 4, 3) array
        Paw-tip positions (metres, Z-up), paws in the order LH, LF, RH, RF. NaN marks a gap;
        gaps are bridged linearly (each paw needs data in at least half the frames).
    fps : float
        Frames per second.
    size : float, optional
        A length for the dog's size (metres): the thresholds scale with it. By default the
        median distance between the hind and fore paw of a side (about the trunk's length).
    min_stance, min_swing : float
        Shortest stance and swing (seconds, never under 2 frames); shorter ones are noise:
        short swings are merged into the stances around them, then short stances dropped,
        also at the motion's ends (so no touchdown or lift-off is placed on a few frames
        there that cannot be told apart).
    rolling : bool
        Also count as stance the frames next to each stance where the paw is still within 10 %
        of its highest lift above its ground level and not fast (touching down, rolling off:
        on the ground as a viewer sees it; what the footskate cleanup holds). Off for gait
        timing, whose touchdowns are where the paw stops.

    Returns
    -------
    Footfalls

    A paw counts as landing when it is low and slow and as lifting when it is high or fast
    (hysteresis). Low and high are 4 % and 8 % of ``size`` above the paw's own ground level
    (its median height over its slowest 30 % of frames), or a quarter and a half of its usual
    clearance (the 95th percentile) if that is more; slow and fast are 0.2 and 0.4 ``size``/s
    plus a quarter and a half of the dog's speed, or a quarter and a half of the way from the
    paw's slow to its fast speeds (10th and 90th percentiles) if that is more. A paw whose
    ground level is more than 15 % of ``size`` above the lowest paw's never lands (a limb
    carried). Each stance's ends are then moved to where the paw, for at least ``min_swing``,
    leaves the position it had at its slowest frame near that end by more than 1.5 % of
    ``size`` (or 4.5 standard deviations of the noise left on the lightly smoothed tips, if that
    is more; plus the drift of a paw that slides), so that the stance and swing durations do
    not depend on the thresholds (then extended with ``rolling``).

    On a marker capture with soft-tissue movement the rebuilt tips wobble on their plants (1 to
    2 cm on the skin move a rebuilt paw tip by up to 8 cm), and a distance from the plant places
    a stance's ends several frames off. Where three times the tips' wobble (the 90th
    percentile of a planted tip's height off a line through the middle of each stance, the
    median of the paws) is more than the tolerance above and than 15 % of the paws' clearance,
    each end is looked for three wobbles off the plant, then moved to the nearest frame
    outwards where the tip's horizontal speed passes a fifth of its swing speed (95th
    percentile), where a steady tip leaves its plant. Made for overground walks (on
    a treadmill the paws do not stop).
    """
    tips = _checked_tips(paw_tips, fps)
    frames = tips.shape[0]
    sigma = _SMOOTH_S * fps
    smooth = _smooth(tips, sigma)
    if size is None:
        size = _body_length(smooth)
    if not size > 0:
        raise GaitAnalogyError(f"the dog's size must be a positive length; got {size}")
    duration = (frames - 1) / fps
    speed = float(np.linalg.norm(smooth[-1, :, :2].mean(0) - smooth[0, :, :2].mean(0)) / duration)
    horizontal = np.linalg.norm(np.gradient(smooth[:, :, :2], axis=0) * fps, axis=2)
    # Ground level: the paw's height where it is slowest (its plants), not its lowest point, so
    # a paw that dips below the floor in swing (an edited or synthesized motion) still lands.
    # Not a paw held up while the dog stands: only frames no higher than most of the paw's.
    slowest = (horizontal <= np.percentile(horizontal, 30, axis=0)) & (
        smooth[:, :, 2] <= np.percentile(smooth[:, :, 2], 60, axis=0))
    noise = _raw_noise(tips, smooth, sigma, slowest)
    # The stance ends are placed on lightly smoothed tips: heavy smoothing drags a fast paw's
    # approach into its planted frames.
    fine_sigma = 0.75 * sigma
    fine = _smooth(tips, fine_sigma)
    noise *= _gain(fine_sigma)
    ground = np.array([np.median(smooth[slowest[:, p], p, 2]) for p in range(4)])
    min_frames = max(2, int(round(min_stance * fps)))
    min_swing_frames = max(2, int(round(min_swing * fps)))
    coarse, fast, clearances = {}, {}, []
    for p in range(4):
        if ground[p] - ground.min() > 0.15 * size:
            continue
        height = smooth[:, p, 2] - ground[p]
        clearance = np.percentile(height, 95)
        clearances.append(clearance)
        slow, fast[p] = np.percentile(horizontal[:, p], [10, 90])
        thresholds = (
            max(0.04 * size, 0.25 * clearance),
            max(0.08 * size, 0.5 * clearance),
            max(0.2 * size + 0.25 * speed, slow + 0.25 * (fast[p] - slow)),
            max(0.4 * size + 0.5 * speed, slow + 0.5 * (fast[p] - slow)),
        )
        coarse[p] = _hysteresis(height, horizontal[:, p], *thresholds)
    # Soft-tissue movement is the capture's, not one paw's: the paws' median wobble, where it
    # is a good part of their lift (a real paw rolling on its pads moves a few millimetres).
    wobble = _WOBBLE * float(np.median([_wobble(c, fine[:, p, 2]) for p, c in coarse.items()])) \
        if coarse else 0.0
    if wobble < _WOBBLY * float(np.median(clearances or [0.0])):
        wobble = 0.0
    contact = np.zeros((frames, 4), dtype=bool)
    for p, stance in coarse.items():
        tolerance = (max(0.015 * size, 4.5 * noise[p]), wobble,
                     _BRISK * np.percentile(horizontal[:, p], 95))
        refined = _refine(stance, fine[:, p], horizontal[:, p], tolerance,
                          (min_frames, min_swing_frames), _STILL * size)
        if rolling:
            lifted = fine[:, p, 2] - ground[p]
            low = (lifted <= _LOW * np.percentile(np.abs(lifted), 99)) & (
                (horizontal[:, p] <= fast[p]) | (lifted <= 0.0))
            refined = _while_low(refined, low)
        merged = ~_drop_short(~refined, min_swing_frames, ends=True)
        contact[:, p] = _drop_short(merged, min_frames, ends=True)
    return Footfalls(contact, float(fps))


def _wobble(stance, height, core=0.5):
    """How far (m) a planted paw's tip strays up and down on its plant (soft-tissue movement,
    not a slide, which keeps it on the floor): the 90th percentile of its height's distance
    from a straight line (least squares) over the middle ``core`` share of each ``stance``
    (frames,) bool run; ``height`` (frames,) m. All runs at once."""
    starts, stops = run_bounds(stance)
    margins = ((stops - starts) * (1 - core) / 2).astype(np.int64)
    starts, stops = starts + margins, stops - margins
    keep = stops - starts >= 3
    starts, stops = starts[keep], stops[keep]
    if not starts.size:
        return 0.0
    lengths = stops - starts
    run = np.repeat(np.arange(starts.size), lengths)
    frames = np.arange(lengths.sum()) - np.repeat(np.cumsum(lengths) - lengths, lengths)
    values = height[np.repeat(starts, lengths) + frames]
    x = frames - np.repeat((lengths - 1) / 2.0, lengths)  # centred on each run's middle
    y_mean = np.bincount(run, values) / lengths
    slope = np.bincount(run, x * values) / np.bincount(run, x * x)
    return float(np.percentile(np.abs(values - y_mean[run] - slope[run] * x), 90))


def _while_low(stance, low):
    """Stances (frames,) bool extended over the neighbouring frames that are ``low``."""
    out = stance.copy()
    for start, stop in runs(stance):
        while start > 0 and low[start - 1] and not out[start - 1]:
            start -= 1
        while stop < stance.shape[0] and low[stop] and not out[stop]:
            stop += 1
        out[start:stop] = True
    return out


def _checked_tips(paw_tips, fps):
    tips = np.array(paw_tips, dtype=np.float64)
    if tips.ndim != 3 or tips.shape[1:] != (4, 3):
        raise GaitAnalogyError(
            f"paw trajectories must be (frames, 4, 3) for LH, LF, RH, RF; got {tips.shape}"
        )
    if not fps > 0:
        raise GaitAnalogyError(f"frame rate must be positive; got {fps}")
    if tips.shape[0] < 3:
        raise GaitAnalogyError(f"footfalls need at least 3 frames; got {tips.shape[0]}")
    frame_numbers = np.arange(tips.shape[0])
    for p, label in enumerate(PAW_LABELS):
        valid = np.all(np.isfinite(tips[:, p]), axis=1)
        if valid.mean() < _MIN_VALID:
            raise GaitAnalogyError(
                f"the {PAW_NAMES[label]} paw ({label}) has data in only {valid.sum()} of "
                f"{tips.shape[0]} frames; footfalls need at least half"
            )
        for axis in range(3):
            tips[~valid, p, axis] = np.interp(
                frame_numbers[~valid], frame_numbers[valid], tips[valid, p, axis]
            )
    return tips


def _smooth(tips, sigma):
    """Gaussian smoothing over frames (sigma in frames; none under half a frame)."""
    return gaussian_smooth(tips, sigma) if sigma >= 0.5 else tips


def _raw_noise(tips, smooth, sigma, slowest):
    """Standard deviation (m, per axis) of white noise on the tips, (4,).

    From the residual ``tips - smooth`` on each paw's ``slowest`` frames (frames, 4) bool
    (where a fast swing's curvature does not read as noise; the median length of a 3-D
    Gaussian vector is 1.54 sigma; white noise of deviation s leaves s * |d - w| in the
    residual, d the unit impulse and w the filter's kernel).
    """
    lengths = np.linalg.norm(tips - smooth, axis=2)
    residual = np.array([np.median(lengths[slowest[:, p], p]) for p in range(4)]) / 1.54
    if sigma < 0.5:
        return residual
    impulse = _impulse(sigma)
    return residual / np.linalg.norm(impulse - gaussian_smooth(impulse, sigma))


def _impulse(sigma):
    impulse = np.zeros(int(8 * max(sigma, 1.0)) * 2 + 1)
    impulse[impulse.size // 2] = 1.0
    return impulse


def _gain(sigma):
    """By how much a Gaussian filter of ``sigma`` frames scales white noise's deviation."""
    return float(np.linalg.norm(gaussian_smooth(_impulse(sigma), sigma))) if sigma >= 0.5 else 1.0


def _body_length(tips):
    """Median distance (m) between the hind and the fore paw of each side."""
    left = np.linalg.norm(tips[:, 0] - tips[:, 1], axis=1)
    right = np.linalg.norm(tips[:, 2] - tips[:, 3], axis=1)
    size = float(np.median(np.concatenate([left, right])))
    if not size > 1e-3:
        raise GaitAnalogyError(
            "the hind and fore paws are at the same place; are these really four paws?"
        )
    return size


def _hysteresis(height, speed, h_on, h_off, v_on, v_off):
    """Coarse stance (frames,) bool: enter when low and slow, leave when high or fast.

    With ``h_on <= h_off`` and ``v_on <= v_off`` a frame cannot be both, so each frame is in
    the state of the last frame up to it that was either (the first frame's own before any).
    """
    enter = (height < h_on) & (speed < v_on)
    leave = (height > h_off) | (speed > v_off)
    frames = np.arange(height.shape[0])
    last = np.maximum.accumulate(np.where(enter | leave, frames, -1))
    state = height[0] < 0.5 * (h_on + h_off) and speed[0] < 0.5 * (v_on + v_off)
    return np.where(last >= 0, enter[np.maximum(last, 0)], state)


def _refine(coarse, position, speed, tolerance, min_frames, still):
    """Stances whose ends are where the paw leaves its planted position by the tolerance
    (``tolerance``: see :func:`_stance_ends`).

    The planted position at each end of a coarse stance is where the paw was at its slowest
    frame in that third of the stance; a paw that slides while planted may drift from it at
    the rate it moves from one of those frames to the other. Only an excursion as long as the
    shortest swing ends a stance (shorter ones are noise). ``min_frames``: the shortest
    stance and swing, in frames. Speeds within ``still`` (m/s) of a third's slowest count as
    equally slow, and the lowest of those frames is taken: a paw held still does not have its
    plant placed by differences of a micrometre.

    Each stance is looked for from the previous one's lift-off (its floor) to the next coarse
    touchdown. All stances are found at once for guessed floors, the floors then taken from
    the lift-offs found, until they no longer change: each round makes one more stance's
    floor right, so this ends with the floors one stance after another would give, most
    often in the second round.
    """
    frames = coarse.shape[0]
    starts, stops = run_bounds(coarse)
    if not starts.size:
        return np.zeros(frames, dtype=bool)
    ceilings = np.r_[starts[1:], frames]
    floors = np.r_[0, np.minimum(stops[:-1], starts[1:])]  # first guess: the coarse lift-offs
    for _ in range(len(starts)):
        touchdowns, liftoffs, found = _stance_ends(starts, stops, ceilings, floors, position,
                                                   speed, tolerance, min_frames, still)
        reached = np.maximum.accumulate(np.where(found, liftoffs, 0))
        next_floors = np.r_[0, reached[:-1]]
        if np.array_equal(next_floors, floors):
            break
        floors = next_floors
    edges = np.bincount(touchdowns[found], minlength=frames + 1) - \
        np.bincount(liftoffs[found], minlength=frames + 1)
    return np.cumsum(edges[:-1]) > 0


def _stance_ends(starts, stops, ceilings, floors, position, speed, tolerance, min_frames,
                 still):
    """(touchdowns, lift-offs, found) (stances,) of the coarse stances ``starts``-``stops``
    searched between their ``floors`` and ``ceilings`` (see :func:`_refine`); found is False
    for a stance that ends before its floor.

    ``tolerance`` (base m, wobble m, brisk m/s): an end is the first frame outwards, before a
    run of frames off the plant by more than the base tolerance as long as the shortest
    swing (or a run touching the window's ends). Where the tip wobbles on its plant by more
    than the base tolerance (soft-tissue movement), the edge is found at the wobble and then
    moved to the nearest frame outwards where the paw's speed passes ``brisk`` (about where a
    steady tip leaves its plant by the base tolerance; a paw only leaves its plant fast): a
    speed passes it within a frame or so however the tip wobbles, a distance only as far off
    as the wobble takes the tip.
    """
    base, wobble, brisk = tolerance
    stance_frames, swing_frames = min_frames
    begins = np.maximum(starts, floors)
    found = stops > begins
    begins, stops = begins[found], stops[found]
    floors, ceilings = floors[found], ceilings[found]
    third = np.maximum(1, (stops - begins) // 3)
    first = _slowest(position, speed, begins, begins + third, still)
    last = _slowest(position, speed, stops - third, stops, still)
    drift = _length(position[last] - position[first]) / np.maximum(last - first, 1)
    # The plant: the median over a few frames from the slowest one inwards (less noisy).
    landed = _median_rows(position, first, np.minimum(first + stance_frames, stops))
    lifted = _median_rows(position, np.maximum(last + 1 - stance_frames, begins), last + 1)
    frame, window = _ranges(floors, ceilings)
    limit = max(base, wobble)
    before = _kept_away(_off(position, frame, window, landed, first, drift, limit), window,
                        floors, ceilings, swing_frames)
    after = _kept_away(_off(position, frame, window, lifted, last, drift, limit), window,
                       floors, ceilings, swing_frames)
    # the frame outwards where the paw is off its plant: the last before ``first``, the
    # first after ``last`` (a window's end where there is none)
    away_before = _last_where(before & (frame < first[window]), frame, window, floors - 1)
    away_after = _first_where(after & (frame > last[window]), frame, window, ceilings)
    if wobble > base:
        fast = speed > brisk
        away_before = _brisk_before(fast, away_before, first, floors)
        away_after = _brisk_after(fast, away_after, last, ceilings)
    touchdowns = np.zeros(found.size, dtype=np.int64)
    liftoffs = np.zeros(found.size, dtype=np.int64)
    touchdowns[found], liftoffs[found] = away_before + 1, away_after
    return touchdowns, liftoffs, found


def _ranges(begins, ends):
    """The frames of ranges ``begins``-``ends`` (ranges,) end to end, and which range each is
    of: (frames (total,), range index (total,))."""
    lengths = ends - begins
    which = np.repeat(np.arange(begins.size), lengths)
    return begins[which] + np.arange(lengths.sum()) - np.repeat(np.cumsum(lengths) - lengths,
                                                                lengths), which


def _slowest(position, speed, begins, ends, still):
    """Per range ``begins``-``ends`` (ranges,): its lowest frame among those within ``still``
    of its slowest speed (the first of them where several are as low)."""
    frame, which = _ranges(begins, ends)
    offsets = np.cumsum(ends - begins) - (ends - begins)
    slowest = np.minimum.reduceat(speed[frame], offsets)
    height = np.where(speed[frame] <= slowest[which] + still, position[frame, 2], np.inf)
    lowest = np.minimum.reduceat(height, offsets)
    return _first_where(height == lowest[which], frame, which, ends)


def _median_rows(position, begins, ends):
    """Per range ``begins``-``ends`` (ranges,) of a few frames, the median (ranges, 3) of
    ``position``'s rows over it, as ``np.median(axis=0)`` gives it."""
    counts = ends - begins
    rows = begins[:, None] + np.arange(counts.max())
    inside = rows < ends[:, None]
    ordered = np.sort(np.where(inside[..., None], position[np.minimum(rows, ends[:, None] - 1)],
                               np.inf), axis=1)
    take = lambda index: np.take_along_axis(ordered, index[:, None, None], axis=1)[:, 0]  # noqa: E731
    return (take((counts - 1) // 2) + take(counts // 2)) / 2


def _off(position, frame, window, plant, at, drift, tolerance):
    """Frames (total,) of the windows (``frame``, ``window`` as :func:`_ranges` gives them)
    where the paw is off its window's ``plant`` (windows, 3), placed at frame ``at``
    (windows,), by more than ``tolerance`` (m) and its ``drift`` (m per frame) from ``at``."""
    return _length(position[frame] - plant[window]) > \
        tolerance + drift[window] * np.abs(frame - at[window])


def _kept_away(away, window, begins, ends, min_frames):
    """``away`` (total,) bool over the windows (see :func:`_off`) where its runs count: as
    long as ``min_frames``, or touching their window's first or last frame."""
    opening = away.copy()
    opening[1:] &= ~away[:-1] | (window[1:] != window[:-1])
    run = np.cumsum(opening) - 1
    first_frame = np.flatnonzero(opening)
    if not first_frame.size:
        return away
    length = np.bincount(run[away], minlength=first_frame.size)
    run_window = window[first_frame]
    starts_window = first_frame == np.searchsorted(window, run_window)
    ends_window = first_frame + length == np.searchsorted(window, run_window, side="right")
    kept = (length >= min_frames) | starts_window | ends_window
    return away & kept[np.maximum(run, 0)]


def _last_where(mask, frame, window, none):
    """Per window, the last of its ``frame`` where ``mask`` (total,) holds, else ``none``
    (windows,); the windows' frames in order, as :func:`_ranges` gives them."""
    hit = np.flatnonzero(mask)
    last = hit[np.r_[window[hit][1:] != window[hit][:-1], True]] if hit.size else hit
    out = none.copy()
    out[window[last]] = frame[last]
    return out


def _first_where(mask, frame, window, none):
    """Per window, the first of its ``frame`` where ``mask`` (total,) holds, else ``none``."""
    hit = np.flatnonzero(mask)
    first = hit[np.r_[True, window[hit][1:] != window[hit][:-1]]] if hit.size else hit
    out = none.copy()
    out[window[first]] = frame[first]
    return out


def _brisk_before(fast, edge, first, floors):
    """The touchdown edges (the last frame off the plant before ``first``) moved to where the
    speed passes brisk: within a fast run, to its frame nearest the plant (never past
    ``first`` - 1); else outwards to the nearest fast frame, down to ``floors`` - 1."""
    frames = np.arange(fast.size)
    next_slow = np.minimum.accumulate(np.where(fast, fast.size, frames)[::-1])[::-1]
    last_fast = np.maximum.accumulate(np.where(fast, frames, -1))  # at or before each frame
    at = np.maximum(edge, 0)
    inside = edge >= floors
    inward = np.minimum(next_slow[at], first) - 1
    outward = np.where(inside, last_fast[at], -1)
    outward = np.where(outward >= floors, outward, floors - 1)
    return np.where(inside & fast[at], inward, outward)


def _brisk_after(fast, edge, last, ceilings):
    """The lift-off edges (the first frame off the plant after ``last``) moved as
    :func:`_brisk_before` moves the touchdown edges, the other way."""
    frames = np.arange(fast.size)
    last_slow = np.maximum.accumulate(np.where(fast, -1, frames))  # at or before each frame
    next_fast = np.minimum.accumulate(np.where(fast, frames, fast.size)[::-1])[::-1]
    at = np.minimum(edge, fast.size - 1)
    inside = edge < ceilings
    inward = np.maximum(last_slow[at] + 1, last + 1)
    outward = np.minimum(np.where(inside, next_fast[at], fast.size), ceilings)
    return np.where(inside & fast[at], inward, outward)


def _length(vectors):
    """Euclidean length over the last axis, as ``np.linalg.norm`` gives it."""
    return np.sqrt(np.add.reduce(vectors * vectors, axis=-1))


def _drop_short(mask, min_frames, *, ends=False):
    """``mask`` without True runs shorter than ``min_frames``; runs touching an end of the
    mask stay unless ``ends``."""
    out = mask.copy()
    for start, stop in runs(mask):
        inside = start > 0 and stop < mask.shape[0]
        if stop - start < min_frames and (ends or inside):
            out[start:stop] = False
    return out



def stride_period(footfalls: Footfalls) -> float:
    """Median time (s) between successive touchdowns of the same paw, over all paws."""
    intervals = np.concatenate([np.diff(footfalls.touchdowns(p)) for p in PAW_LABELS])
    if intervals.size == 0:
        raise GaitAnalogyError(
            "no paw touches down twice: the motion is shorter than a stride, or the paws "
            "were not found (check that they reach the ground)"
        )
    return float(np.median(intervals)) / footfalls.fps
