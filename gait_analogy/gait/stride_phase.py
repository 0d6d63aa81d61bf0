"""Stride phase: where each frame of a motion is in its strides, counted in strides.

0, 1, 2 ... at the left hind paw's touchdowns (or another reference paw's), linear in between
and extended beyond the first and last; its fractional part is the phase within the stride
(see :mod:`strides` for the conventions). Takes a motion's :class:`footfalls.Footfalls` and
gives (frames,) arrays: of the whole motion, with every paw's course inside each stride, of a
steady stretch, and of ranges joined as :func:`phase_ranges.take` joins them.
"""

import numpy as np

from ..errors import GaitAnalogyError
from .footfalls import Footfalls, stride_period
from .paws import PAW_LABELS, PAW_NAMES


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


def joined_phase(phase: np.ndarray, segments: list) -> np.ndarray:
    """The stride phase of the frames of ``segments`` ((start, stop) ranges of a motion whose
    stride phase is ``phase`` (frames,)) joined as :func:`phase_ranges.take` joins them: each
    piece after the first goes on by as many whole strides as the cut went back, so that the
    phase counts on across each join."""
    phase = np.asarray(phase, dtype=np.float64)
    pieces = []
    for start, stop in segments:
        piece = phase[start:stop]
        if pieces:
            piece = piece + np.round(pieces[-1][-1] - piece[0])
        pieces.append(piece)
    return np.concatenate(pieces)
