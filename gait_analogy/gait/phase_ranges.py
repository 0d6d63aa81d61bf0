"""Frame ranges of motions of other lengths cut to the gait phases where a target's range
starts and ends, and the cut pieces joined into one motion.

Takes stride phases (:mod:`stride_phase`, (frames,) each) and gives (start, stop) frame
ranges of each source (whole strides repeated where a source holds too few), sentences for
the user saying which frames were used and why, and the joined motion (:func:`take`).
"""

import numpy as np

from ..errors import GaitAnalogyError
from ..motion import Motion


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
        Stride phase of B (see :func:`stride_phase.stride_phase`).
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


PHASE_SLACK = 0.1  # strides


def holds(phase: np.ndarray, begin: float, span: float) -> bool:
    """Whether the stride phase ``phase`` (frames,) of a source holds ``span`` strides from
    phase ``begin`` (0..1), as :func:`match_ranges` cuts them (without repeating strides)."""
    return bool(_held(np.asarray(phase, dtype=np.float64), begin)[1] >= span)


def _held(phase, begin):
    """(the phase the cut starts at, the strides held from it, the slack, half a frame)."""
    # A capture that starts or ends a little past the phase it should: within 10 % of a stride
    # (or half a frame) the time alignment absorbs it, and no stride is lost.
    half_frame = 0.5 * float(np.median(np.diff(phase)))
    slack = max(half_frame, PHASE_SLACK)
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
