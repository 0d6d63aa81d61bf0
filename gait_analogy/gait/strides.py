"""Strides: the gait of an armature's motion and its steady stretches.

Conventions (of this module, :mod:`stride_phase`, :mod:`phase_ranges` and
:mod:`stride_matching`):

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

from ..motion import heading_of
from . import paws as pw
from .footfall_patterns import FootfallPattern, footfall_pattern, landings, reference_strides
from .footfalls import Footfalls, find_footfalls
from .landmarks import find_trunk
from .paws import PAW_LABELS
from .stride_phase import stride_phase

EVEN = 0.3  # neighbouring strides of a stretch differ by less than this in duration, speed
TURN_DEG = 45.0  # ... and turn by less than this (degrees per stride)
DUTY_STEP = 0.15  # ... and their mean duty factors by less than this (one gait)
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
            and abs(stride.duration / previous.duration - 1) < EVEN
            and abs(stride.speed / previous.speed - 1) < EVEN
            and abs(_turn(stride.heading - previous.heading)) < TURN_DEG
            and abs(stride.duty - previous.duty) < DUTY_STEP)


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
