"""Strides: the gait of an armature's motion, its steady stretches, stride phase, and the
matching of frame ranges between motions of different lengths.

Conventions:

- Paws come in the order ``PAW_LABELS`` = LH, LF, RH, RF; positions are metres, Z-up.
- Frames are 0-based indices; a range is ``(start, stop)`` like a slice (``stop`` excluded).
- A stride runs from one touchdown of a reference paw (LH unless told) to its next one. The
  stride phase of a frame is a real number that counts strides: 0 at the reference paw's first
  touchdown in the motion, 1 at its second, and so on (negative before the first); its
  fractional part is the phase within the stride, 0..1.
- A steady stretch is a run of whole strides of one gait at an even speed, duration and
  heading: what an uncut session offers between its standing, turning, speeding up and
  slowing down.
"""

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from ..errors import GaitAnalogyError
from ..motion import Motion, heading_of
from . import paws as pw
from .footfall_patterns import FootfallPattern, footfall_pattern, landings, reference_strides
from .footfalls import Footfalls, find_footfalls, stride_period
from .landmarks import find_trunk
from .paws import PAW_LABELS, PAW_NAMES

_EVEN = 0.3  # neighbouring strides of a stretch differ by less than this in duration, speed
_TURN_DEG = 45.0  # ... and turn by less than this (degrees per stride)
_DUTY_STEP = 0.15  # ... and their mean duty factors by less than this (one gait)
_LONGEST = 1.6  # a stride longer than this many median strides holds a stop
_MOVING = 0.3  # a stride's body speed must reach this many trunk lengths per second


class Stride(NamedTuple):
    """A left hind stride of a moving dog: frames ``start`` to ``stop - 1``; the body's
    ``speed`` (m/s) and ``heading`` of travel (degrees); the paws' mean ``duty`` factor; its
    ``duration`` (s); ``turn``: the heading of travel at its end against that at its start
    (degrees, positive to the left; each over a stride's time, so the body's sway cancels)."""

    start: int
    stop: int
    speed: float
    heading: float
    duty: float
    duration: float
    turn: float


@dataclass(frozen=True)
class Stretch:
    """A steady stretch: frames ``start`` to ``stop - 1`` (left hind touchdown to touchdown),
    ``strides`` whole strides; ``speed`` (m/s) and ``turn`` (degrees, heading change from the
    first stride to the last) of the body."""

    start: int
    stop: int
    strides: int
    speed: float
    turn: float

    def describe(self) -> str:
        return (f"frames {self.start}-{self.stop - 1}, {self.strides} strides at "
                f"{self.speed:.2f} m/s turning {self.turn:.0f} degrees")


def steady_stretches(footfalls: Footfalls, body: np.ndarray, size: float) -> list:
    """The steady stretches of a motion, longest first (:class:`Stretch` list).

    ``body`` (frames, 3): a point that travels with the dog (the pelvis), m; ``size``: the
    trunk's length (m). A stride belongs to a stretch when every paw lands once in it and the
    body moves at least 0.3 trunk lengths per second (:func:`moving_strides`); consecutive
    strides stay in one stretch while their durations and speeds differ by less than 30 %,
    their headings by less than 45 degrees and their mean duty factors by less than 0.15.
    """
    return _stretches(moving_strides(footfalls, body, size))


def _stretches(moving):
    """:func:`steady_stretches` from the motion's moving strides (:func:`moving_strides`)."""
    runs, run = [], []
    for stride in moving:
        if run and not _continues(run[-1], stride):
            runs.append(run)
            run = []
        run.append(stride)
    if run:
        runs.append(run)
    stretches = [Stretch(r[0].start, r[-1].stop, len(r), float(np.median([s.speed for s in r])),
                         abs(_turn(r[-1].heading - r[0].heading))) for r in runs]
    return sorted(stretches, key=lambda s: (-s.strides, s.start))


def moving_strides(footfalls: Footfalls, body: np.ndarray, size: float) -> list:
    """The left hind strides in which every paw lands once, the body moves (see
    :func:`steady_stretches`) and that last no more than 1.6 times the median stride (no
    stop within), as :class:`Stride`."""
    body = np.asarray(body, dtype=np.float64)
    strides = []
    pairs = reference_strides(footfalls)
    usual = np.median([b - a for a, b in pairs]) if pairs else 0
    landed = landings(footfalls, pairs)
    for k, (a, b) in enumerate(pairs):
        travel = body[b, :2] - body[a, :2]
        speed = float(np.linalg.norm(travel)) * footfalls.fps / (b - a)
        once = all(landed[p][k] is not None for p in PAW_LABELS)
        if once and b - a <= _LONGEST * usual and speed >= _MOVING * size and np.isfinite(speed):
            strides.append(Stride(a, b, speed, float(np.degrees(heading_of(travel))),
                                  float(footfalls.contact[a:b].mean()), (b - a) / footfalls.fps,
                                  _turn(_heading_at(body, b, b - a)
                                        - _heading_at(body, a, b - a))))
    return strides


def _heading_at(body, frame, period):
    """The heading (degrees) of the body's travel over the stride ``period`` (frames) centred
    on ``frame`` (cut at the motion's ends): over a whole stride the body's sway cancels."""
    a, b = max(frame - period // 2, 0), min(frame + period // 2, len(body) - 1)
    return float(np.degrees(heading_of(body[b, :2] - body[a, :2])))


def _continues(previous, stride):
    return (previous.stop == stride.start
            and abs(stride.duration / previous.duration - 1) < _EVEN
            and abs(stride.speed / previous.speed - 1) < _EVEN
            and abs(_turn(stride.heading - previous.heading)) < _TURN_DEG
            and abs(stride.duty - previous.duty) < _DUTY_STEP)


def _turn(degrees):
    return (degrees + 180.0) % 360.0 - 180.0


@dataclass(frozen=True)
class Gait:
    """What :func:`analyse` finds in one armature's motion.

    ``paws``: label -> point index into ``names`` (the points analysed); ``landmarks``:
    ``{"pelvis", "shoulders", "head"}`` -> point index; ``tips``: (frames, 4, 3) paw-tip
    positions (m); ``footfalls``; ``stretches``: the steady stretches, longest first;
    ``used``: the (start, stop) frames to analyse and match (all frames when the whole
    motion is steady, else the longest stretch); ``why``: a sentence saying why those;
    ``pattern``: the footfall pattern over ``used``; ``phase``: (frames,) stride phase;
    ``strides``: the strides in which the dog moves (:func:`moving_strides`); ``size``: the
    trunk's length (m).
    """

    paws: dict
    landmarks: dict
    names: list
    tips: np.ndarray
    footfalls: Footfalls
    stretches: list
    used: tuple
    why: str
    pattern: FootfallPattern
    phase: np.ndarray
    strides: list
    size: float

    def strides_within(self, frames: tuple) -> list:
        """The moving strides (:class:`Stride`) inside ``frames`` (start, stop)."""
        return [s for s in self.strides if frames[0] <= s.start and s.stop <= frames[1]]


def analyse(names, parents, heads, tails, fps: float, *, override: dict | None = None,
            up=(0.0, 0.0, 1.0)) -> Gait:
    """Paws, footfalls, steady stretches, footfall pattern and stride phase of a motion.

    ``names`` and ``parents`` describe the bones, ``heads`` and ``tails`` are their world
    positions (frames, bones, 3) in metres, ``fps`` the frame rate; ``override`` names the
    paw bones (see :func:`paws.find_paws`). Raises GaitAnalogyError when the motion has too
    few footfalls to tell its pattern or phase.
    """
    found = pw.paw_points(names, parents, heads, tails, up=up, override=override)
    points, paws, tips = found.positions, found.paws, found.tips
    trunk = find_trunk(found.parents, points, paws)
    marks = {"pelvis": trunk.pelvis, "shoulders": trunk.thorax, "head": trunk.nose}
    footfalls = find_footfalls(tips, fps)
    length = float(np.median(np.linalg.norm(points[:, trunk.thorax] - points[:, trunk.pelvis],
                                            axis=1)))
    pelvis = points[:, trunk.pelvis]
    moving = moving_strides(footfalls, pelvis, length)
    stretches = _stretches(moving)
    used, why = _used(footfalls, stretches, moving, pelvis)
    pattern = footfall_pattern(footfalls, [used])
    return Gait(paws, marks, found.names, tips, footfalls, stretches, used, why, pattern,
                stride_phase(footfalls), moving, length)


def _used(footfalls, stretches, moving, body):
    """The frames to analyse and match, and why: when the dog keeps moving in its gait through
    every stride (``moving``: :func:`moving_strides`), all of them, with the frames before the
    first and after the last where it moves on at the same pace (the sentence gives the whole
    strides between left hind touchdowns and the strides those frames hold); else the longest
    steady stretch."""
    total = len(reference_strides(footfalls))
    if not stretches:
        return (0, footfalls.frames), (
            "no steady stretch (strides of even speed, duration and heading): all frames used")
    longest = stretches[0]
    if len(moving) < total:
        return (longest.start, longest.stop), (
            f"the longest steady stretch, {longest.describe()}, of {len(stretches)} found "
            f"({total} strides in all; the others are uneven in speed, duration or heading, or "
            "the dog stops)")
    start, stop = moving[0][0], moving[-1][1]
    if _moves_on(body, footfalls.fps, 0, start, moving[0]):
        start = 0
    if _moves_on(body, footfalls.fps, stop, footfalls.frames - 1, moving[-1]):
        stop = footfalls.frames
    phase = stride_phase(footfalls)
    return (start, stop), (
        f"frames {start}-{stop - 1}: the dog moves in its gait through all {total} strides "
        f"between left hind touchdowns, {phase[stop - 1] - phase[start]:.1f} strides in all "
        f"(the longest steady stretch: {longest.describe()})")


def _moves_on(body, fps, a, b, stride):
    """Whether the body moves from frame ``a`` to ``b`` (less than a stride) at at least half
    the speed of the neighbouring ``stride``."""
    if b <= a:
        return False
    if b - a > _LONGEST * (stride[1] - stride[0]):
        return False
    speed = np.linalg.norm(body[b, :2] - body[a, :2]) * fps / (b - a)
    return bool(speed >= 0.5 * stride[2])


# --- stride phase and range matching --------------------------------------------------------


def stride_phase(footfalls: Footfalls, reference: str = "LH") -> np.ndarray:
    """The stride phase of every frame, shape (frames,): 0, 1, 2 ... at the reference paw's
    touchdowns, linear in between, extended at the ends with the neighbouring stride's period
    (with a single touchdown, the median period of all paws). ``np.mod(phase, 1)`` is the
    phase within the stride."""
    times = footfalls.touchdowns(reference).astype(np.float64)
    if times.size == 0:
        raise GaitAnalogyError(
            f"the {PAW_NAMES[reference]} paw never touches down in {footfalls.frames} frames; "
            "the stride phase needs its touchdowns (pick another reference paw or a longer "
            "motion)"
        )
    if times.size == 1:
        period = stride_period(footfalls) * footfalls.fps
        times = np.array([times[0], times[0] + period])
    frames = np.arange(footfalls.frames, dtype=np.float64)
    count = np.arange(times.size, dtype=np.float64)
    phase = np.interp(frames, times, count)
    before, after = frames < times[0], frames > times[-1]
    phase[before] = (frames[before] - times[0]) / (times[1] - times[0])
    phase[after] = count[-1] + (frames[after] - times[-1]) / (times[-1] - times[-2])
    return phase


def mean_stride_phase(footfalls: Footfalls) -> np.ndarray:
    """The stride phase (:func:`stride_phase`, counted at the left hind touchdowns) with its
    course inside each stride taken from every paw, shape (frames,): each paw's own stride
    phase, less its mean lead on the left hind paw's, averaged over the paws that touch down.
    A touchdown found a frame early or late moves it less than half as much."""
    reference = stride_phase(footfalls)
    phases = [reference]
    for paw in PAW_LABELS[1:]:
        if footfalls.touchdowns(paw).size:
            own = stride_phase(footfalls, paw)
            phases.append(own - np.mean(own - reference))
    return np.mean(phases, axis=0)


def stretch_phase(footfalls: Footfalls, start: int, stop: int) -> np.ndarray:
    """The stride phase of every frame (frames,) as the footfalls of frames ``start`` to
    ``stop - 1`` (and half a stride either side) give it: a count linear between the left
    hind touchdowns there (about 0, 1, 2 ... at them, as :func:`stride_phase` counts), its
    value at each of them fitted by weighted least squares to every paw's touchdowns, each
    paw at a lead of its own on the left hind's; beyond the first and last of them, at the
    pace of the stride next to it.

    Each paw's lead is that of the stretch alone, so whole strides that a paw's count slips
    elsewhere in a session (a touchdown missed, a stop) do not move it. Each paw weighs by
    how steadily it keeps its stride there (1 over the spread of its stride durations, in
    frames, and a frame for the touchdowns' own precision): a paw whose strides last 50 and
    87 frames where the left hind's last 68 and 65 bends the count little, and a touchdown
    found a frame off where the paws keep steady strides moves it by a part of that. Where
    the left hind paw touches down fewer than twice there, the phase of the whole motion
    (:func:`mean_stride_phase`).
    """
    reference = stride_phase(footfalls)
    span = reference[stop - 1] - reference[start]
    period = (stop - 1 - start) / span if span > 0 else 0.0
    low, high = start - _MARGIN * period, stop - 1 + _MARGIN * period
    touchdowns = [footfalls.touchdowns(paw).astype(np.float64) for paw in PAW_LABELS]
    touchdowns = [times[(times >= low) & (times <= high)] for times in touchdowns]
    knots = touchdowns[0]
    if knots.size < 2 or period <= 0:
        return mean_stride_phase(footfalls)
    rows, counts, weights = [], [], []
    for k, times in enumerate(touchdowns):
        if not times.size:
            continue
        at = np.interp(times, np.arange(footfalls.frames), reference)
        lead = np.angle(np.mean(np.exp(2j * np.pi * at))) / (2 * np.pi) if k else 0.0
        own = np.zeros((times.size, len(PAW_LABELS) - 1))
        if k:
            own[:, k - 1] = 1.0
        rows.append(np.hstack([_between(knots, times), own]))
        counts.append(np.round(at - lead))
        spread = np.var(np.diff(times)) if times.size > 2 else 0.0
        weights.append(np.full(times.size, 1.0 / np.sqrt(spread + 1.0)))
    design, counts, weights = (np.concatenate(x) for x in (rows, counts, weights))
    values = np.linalg.lstsq(design * weights[:, None], counts * weights,
                             rcond=None)[0][:knots.size]
    return _between(knots, np.arange(footfalls.frames, dtype=np.float64)) @ values


def _between(knots, at):
    """(len(at), len(knots)) weights that interpolate values at ``knots`` linearly to ``at``,
    and extrapolate them along the first and last interval beyond the ends."""
    segment = np.clip(np.searchsorted(knots, at) - 1, 0, knots.size - 2)
    share = (at - knots[segment]) / (knots[segment + 1] - knots[segment])
    weights = np.zeros((at.size, knots.size))
    rows = np.arange(at.size)
    weights[rows, segment] = 1.0 - share
    weights[rows, segment + 1] = share
    return weights


_MARGIN = 0.5  # strides either side of a stretch whose touchdowns give its phase


def match_ranges(
    target_phase: np.ndarray,
    source_phases: dict,
    *,
    target_name: str = "B",
    target_range: tuple | None = None,
    source_ranges: dict | None = None,
    repeat: bool = True,
    numbers: dict | None = None,
) -> tuple:
    """Cut each source motion to the gait phases the target's range starts and ends at.

    Parameters
    ----------
    target_phase : (target_frames,) array
        Stride phase of B (see :func:`stride_phase`).
    source_phases : dict
        ``{name: (frames,) stride phase}`` of the motions to cut (A, A', ...).
    target_range : (start, stop), optional
        B's frames to cover; all of B by default.
    source_ranges : dict, optional
        ``{name: (start, stop)}``: the frames of a source to cut from (its steady stretch);
        all of it by default.
    repeat : bool
        A source that holds fewer strides than B from B's start phase has its whole strides
        repeated (True), or raises GaitAnalogyError (False).
    numbers : dict, optional
        ``{name: the number the notes give frame 0 of that motion}`` (the target's too), as
        the user's application numbers them; 0 by default.

    Returns
    -------
    (target_range, segments, notes)
        ``segments[name]`` is a list of (start, stop) frame ranges of that source: one range,
        or, where strides are repeated, several whose concatenation (:func:`take`) covers
        B's strides; each range after the first starts at the same phase as the previous one
        ends. ``notes`` are sentences for the user.
    """
    target_phase = np.asarray(target_phase, dtype=np.float64)
    start, stop = (0, target_phase.size) if target_range is None else map(int, target_range)
    if not 0 <= start < stop - 1 < target_phase.size:
        raise GaitAnalogyError(
            f"{target_name}'s frame range {start}..{stop} must hold at least 2 of its "
            f"{target_phase.size} frames"
        )
    first, span = target_phase[start], target_phase[stop - 1] - target_phase[start]
    begin = float(np.mod(first, 1.0))
    numbers = numbers or {}
    number = numbers.get(target_name, 0)
    notes = [
        f"{target_name}: frames {start + number}-{stop - 1 + number}, {span:.2f} strides from "
        f"{begin:.0%} of a stride (0% = left hind touchdown)."
    ]
    segments = {}
    for name, phase in source_phases.items():
        first, last = (source_ranges or {}).get(name, (0, len(phase)))
        cuts = _cut(np.asarray(phase, dtype=np.float64)[first:last], name, begin, span,
                    target_name, repeat, notes, first + numbers.get(name, 0))
        segments[name] = [(a + first, b + first) for a, b in cuts]
    return (start, stop), segments, notes


_PHASE_SLACK = 0.1  # strides


def holds(phase: np.ndarray, begin: float, span: float) -> bool:
    """Whether the stride phase ``phase`` (frames,) of a source holds ``span`` strides from
    phase ``begin`` (0..1), as :func:`match_ranges` cuts them (without repeating strides)."""
    return bool(_held(np.asarray(phase, dtype=np.float64), begin)[1] >= span)


def _held(phase, begin):
    """(the phase the cut starts at, the strides held from it, the slack, half a frame)."""
    # A capture that starts or ends a little past the phase it should: within 10 % of a stride
    # (or half a frame) the time alignment absorbs it, and no stride is lost.
    half_frame = 0.5 * float(np.median(np.diff(phase)))
    slack = max(half_frame, _PHASE_SLACK)
    start = np.ceil(phase[0] - slack - begin) + begin
    return start, phase[-1] + slack - start, slack, half_frame


def _cut(phase, name, begin, span, target_name, repeat, notes, offset=0):
    """Ranges of ``phase`` (frames numbered from 0; ``offset`` is added in the notes)."""
    frames = np.arange(phase.size, dtype=np.float64)
    start, held, slack, half_frame = _held(phase, begin)

    def frame(value):
        return int(round(float(np.interp(value, phase, frames))))

    if held >= span:
        a, b = frame(start), min(frame(start + span) + 1, phase.size)
        if phase[-1] - (start + span) <= slack:
            b = phase.size  # ends within the slack: keep the capture's last frames
        notes.append(f"{name}: frames {a + offset}-{b - 1 + offset}, the same {span:.2f} "
                     "strides.")
        return [(a, b)]
    held = phase[-1] + half_frame - start  # what repeating can use: the frames there are
    if held < 1 or not repeat:
        raise GaitAnalogyError(
            f"{name} holds {max(held, 0):.2f} strides from {begin:.0%} of a stride, where "
            f"{target_name} starts, but {target_name} spans {span:.2f}; "
            + ("a whole stride is needed to repeat; use a longer capture or "
               if held < 1 else "allow repeating whole strides, or ")
            + f"choose a shorter range of {target_name}"
        )
    # Take as much as there is, then go back by whole strides (to the earliest frame of the
    # same phase) and go on from there, until the target's strides are covered.
    end, left, pieces = phase[-1] + half_frame, span, []
    position = start
    while True:
        length = min(left, end - position)
        pieces.append((position, position + length))
        left -= length
        if left <= 1e-9:
            break
        position += length - np.floor(position + length - start)
    cuts = [(frame(a), frame(b)) for a, b in pieces]
    cuts[-1] = (cuts[-1][0], min(cuts[-1][1] + 1, phase.size))
    listed = ", ".join(f"{a + offset}-{b - 1 + offset}" for a, b in cuts)
    notes.append(
        f"{name} holds only {held:.2f} of {target_name}'s {span:.2f} strides from that phase: "
        f"whole strides are repeated to cover them (frames {listed})."
    )
    return cuts


def matching_strides(source: Gait, like: list, like_size: float, begin: float,
                     span: float, *, fewer: bool = False,
                     like_usual: tuple | None = None) -> tuple | None:
    """The whole strides of one of ``source``'s steady stretches to cut ``span`` strides from
    stride phase ``begin`` (0..1) from, those most like the strides ``like``.

    ``like``: :class:`Stride` list of the motion to match (the target's strides, or the
    healthy strides already chosen), of a dog whose trunk is ``like_size`` m long. Strides
    are compared one by one where there are as many, else on average: speed relative to the
    trunk, turn, duration and duty factor, each against the tolerance of a steady stretch
    (30 %, 45 degrees, 30 %, 0.15). With ``fewer``, where no stretch holds enough strides,
    the stretches holding the most are compared (the cut then repeats whole strides, see
    :func:`match_ranges`). Returns ``((start, stop), strides)``: the frames (the last
    touchdown included) and the :class:`Stride` list; None when no steady stretch holds
    enough strides (with ``fewer``: when the source has none). ``like_usual``: for strides of
    the same dog, (median speed m/s, median duration s) of the moving strides of the motion
    ``like`` comes from: speeds and durations are then compared relative to each motion's
    usual ones, since a condition slows a whole session.
    """
    needed = max(1, int(np.ceil(begin + span - _PHASE_SLACK)))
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
            <= _PHASE_SLACK:
        start = 0
    if frames[1] == like.phase.size and \
            source.phase[-1] - np.interp(end, frame_numbers, source.phase) <= _PHASE_SLACK:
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
        rows.append([np.log(duration / np.median(durations)) / _EVEN,
                     np.log(s.speed / speed) / _EVEN if s else np.nan,
                     s.turn / _TURN_DEG if s else np.nan])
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
    return np.array([[np.log(s.speed / speed) / _EVEN, s.turn / _TURN_DEG,
                      np.log(s.duration / duration) / _EVEN, s.duty / _DUTY_STEP]
                     for s in strides])


def describe_strides(strides: list) -> str:
    """E.g. ``"3 strides at 0.71 m/s, 0.84 s each, turning 4 degrees a stride"``."""
    return (f"{len(strides)} stride{'s' if len(strides) != 1 else ''} at "
            f"{np.mean([s.speed for s in strides]):.2f} m/s, "
            f"{np.mean([s.duration for s in strides]):.2f} s each, turning "
            f"{round(float(np.mean([s.turn for s in strides])))} degrees a stride")


def joined_phase(phase: np.ndarray, segments: list) -> np.ndarray:
    """The stride phase of the frames of ``segments`` ((start, stop) ranges of a motion whose
    stride phase is ``phase`` (frames,)) joined as :func:`take` joins them: each piece after
    the first goes on by as many whole strides as the cut went back, so that the phase counts
    on across each join."""
    phase = np.asarray(phase, dtype=np.float64)
    pieces = []
    for start, stop in segments:
        piece = phase[start:stop]
        if pieces:
            piece = piece + np.round(pieces[-1][-1] - piece[0])
        pieces.append(piece)
    return np.concatenate(pieces)


def take(motion: Motion, segments: list) -> Motion:
    """The frames of ``segments`` ((start, stop) ranges) joined into one motion.

    The root's horizontal travel continues across each join (the next piece starts one step,
    at the speed the previous one ended with, after the previous piece's last frame).
    """
    ix, iy = motion.index(f"{motion.root}.loc_x"), motion.index(f"{motion.root}.loc_y")
    pieces = []
    for start, stop in segments:
        piece = motion.crop(start, stop).values.copy()
        if pieces:
            prev = pieces[-1]
            step = prev[-1, [ix, iy]] - prev[-2, [ix, iy]] if len(prev) > 1 else 0.0
            piece[:, [ix, iy]] += prev[-1, [ix, iy]] + step - piece[0, [ix, iy]]
        pieces.append(piece)
    return motion.with_values(np.concatenate(pieces))
