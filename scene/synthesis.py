"""B' armatures from healthy (A), affected (A') and target (B) armatures: gait.synthesize's work.

Each B' is a new armature with B's bones and its own action; the inputs are only read.
"""

import functools

import bpy
import numpy as np

from ..gait_analogy.analogy import cut_ends
from ..gait_analogy.analogy import transfer as analogy
from ..gait_analogy.analogy.standard import standard
from ..gait_analogy.errors import GaitAnalogyError
from ..gait_analogy.gait import phase_ranges, stride_matching, stride_phase
from ..gait_analogy.gait.footfall_patterns import check_compatible
from ..gait_analogy.gait.paws import parse_paws
from ..gait_analogy.motion import same_dofs, scale_locations
from . import armature, gaits
from .keys import INPUT_KEYS, RESULT_KEY, TARGET_FRAMES_KEY

ROLES = ("healthy", "affected", "target")
_SPARE = 0.15  # strides: frames a source cut from its session gets beyond each end, to spare


def synthesize(context, names, *, ranges, standards, weights, max_slope=2, paws="",
               report, progress=None):
    """Make every B' of the analogy; returns the new armature objects, linked into
    ``context``'s scene's collection, keyed from its start frame.

    ``names``: per role of :data:`ROLES`, a list of armature names; ``ranges``: per role,
    (first, last) frame or (0, 0) for all; ``standards``: per role "healthy" and "affected",
    whether several motions are averaged into one; ``weights``: :class:`fit.Weights`;
    ``paws``: "LH=bone,..." or empty. Each note on what was cut or repeated goes to
    ``report`` (one line; the same note may come again); ``progress(done, total)`` is called as
    results are made.
    """
    paw_bones = parse_paws(paws) if paws.strip() else None
    inputs = {role: [_Input(obj, ranges[role], paw_bones)
                     for obj in _armatures(names[role], role)]
              for role in ROLES}
    jobs = []
    for target in inputs["target"]:
        _check_bones(target, inputs["healthy"] + inputs["affected"])
        size = armature.rest_size(target.obj)
        # A is matched to B's strides, A' to the strides chosen of the first A (the same dog:
        # the strides most like them, so that what differs is the condition).
        like = target.like()
        chosen = {}
        for role in ("healthy", "affected"):
            matched = [_matched(source, target, report, like) for source in inputs[role]]
            like = matched[0][3] or like
            chosen[role] = _normalized([m[:3] + m[4:] for m in matched], size,
                                       standards[role], _dog_size(inputs, role))
        jobs += [(target, a, a2) for a in chosen["healthy"] for a2 in chosen["affected"]]
    results = []
    for done, (target, a, a2) in enumerate(jobs):
        # A''s rhythm on A times B' by stride phase, unless A' repeats strides at joins of
        # its own (not at A's): then by the pose alignment
        phases = None if a[2] is None or a2[4] or target.used_phase() is None else \
            (a[2], target.used_phase())
        limbs = None if target.gait is None else gaits.limb_bones(target.obj, target.gait)
        stances = None if a[5] is None or target.gait is None else \
            (a[5], target.gait.footfalls.contact[slice(*target.used)])
        synthesis = analogy.synthesize(a[1], a2[1], target.used_motion(), weights=weights,
                                       max_slope=max_slope, stride_phases=phases, limbs=limbs,
                                       free_ends=(a[3][:2], a2[3][:2]),
                                       sessions_apart=_sessions_apart(inputs, a[0], a2[0]),
                                       stances=stances)
        for (label, _, _, (*_, origin), *_), used in zip((a, a2), synthesis.used, strict=True):
            if origin is not None:
                report(f"{label}: frames {origin + used[0]:.1f}-{origin + used[1]:.1f}, "
                             "where its poses meet those of the motion it is aligned to.")
        results.append(_write_result(context, target, a[0], a2[0], synthesis.motion))
        if progress is not None:
            progress(done + 1, len(jobs))
    return results


def _armatures(names, role):
    """The armature objects of a list of names; raises for missing ones."""
    found = []
    for name in names:
        obj = bpy.data.objects.get(name)
        if obj is None or obj.type != "ARMATURE":
            raise GaitAnalogyError(f"{role} {name!r} is not an armature in this file")
        if obj.animation_data is None or obj.animation_data.action is None:
            raise GaitAnalogyError(f"{role} armature {name!r} has no action")
        found.append(obj)
    if not found:
        raise GaitAnalogyError(f"choose at least one {role} armature")
    return found


def _check_bones(target, others):
    for other in others:
        try:
            same_dofs(target.motion, other.motion)
        except GaitAnalogyError as error:
            raise GaitAnalogyError(
                f"armatures {target.obj.name!r} and {other.obj.name!r} do not share their "
                f"bones: {error}"
            ) from None


class _Input:
    """An input armature: its motion over the chosen frames, and its gait where it has one."""

    def __init__(self, obj, frame_range, paws):
        self.obj = obj
        self.explicit = tuple(frame_range) != (0, 0)
        start, end = frame_range if self.explicit else (None, None)
        self.first = armature.frame_span(obj, start, end)[0]
        sampled = {}  # the action's rotation curves, sampled once for the motion and the gait
        self.motion = armature.read_motion(obj, start, end, sampled=sampled)
        self.paws = paws
        try:
            self.gait = gaits.analyse(obj, start, end, paws, sampled=sampled)
        except GaitAnalogyError as error:
            self.gait, self.gait_error = None, str(error)

    @functools.cached_property
    def session(self):
        """(the gait of the whole action, the frame of it where ``motion`` starts), or None
        where its strides cannot be found: the strides of a chosen range in its session."""
        if not self.explicit:
            return (self.gait, 0) if self.gait is not None else None
        try:
            whole = gaits.analyse(self.obj, None, None, self.paws)
        except GaitAnalogyError:
            return None
        return whole, self.first - armature.frame_span(self.obj)[0]

    @property
    def used(self):
        """The (start, stop) frames of ``motion`` to use: the chosen frames as they are, else
        those the gait analysis picked (its steady stretch)."""
        if self.explicit or self.gait is None:
            return 0, self.motion.frames
        return self.gait.used

    def used_motion(self):
        return self.motion.crop(*self.used)

    def phase_over(self, start, stop):
        """The stride phase of ``motion``'s frames (frames,) as the footfalls of its frames
        ``start`` to ``stop - 1`` give it (:func:`stride_phase.stretch_phase`), or None where the
        strides were not found. Of chosen frames, their session's footfalls where they are
        known: inside a capture the footfalls before and after a chosen range tell its first
        and last strides' course, which the range alone cannot."""
        if self.gait is None:
            return None
        if self.explicit and self.session is not None:
            whole, offset = self.session
            return stride_phase.stretch_phase(whole.footfalls, offset + start,
                                         offset + stop)[offset:offset + self.motion.frames]
        return stride_phase.stretch_phase(self.gait.footfalls, start, stop)

    def used_phase(self):
        return None if self.gait is None else \
            self.phase_over(*self.used)[slice(*self.used)]

    def like(self):
        """(strides, trunk length m, None, None, None) of the frames used, for sources to
        match (see :func:`_matched`); None without a gait."""
        if self.gait is None:
            return None
        return self.gait.strides_within(self.used), self.gait.size, None, None, None

    def used_note(self):
        """A sentence naming the frames used (the action's numbers) and why."""
        start, stop = self.used
        frames = f"frames {self.first + start}-{self.first + stop - 1}"
        if self.explicit:
            return f"{self.obj.name}: {frames}, as chosen."
        if self.gait is None:
            return f"{self.obj.name}: {frames}, all (strides not found: {self.gait_error})."
        return (f"{self.obj.name}: {frames}, {self.gait.why}; "
                f"{self.gait.pattern.describe()}.")


def _matched(source, target, report, like):
    """(armature, the source's motion cut to the gait phases where the target's frames start
    and end, the cut's stride phase (:meth:`_Input.phase_over` its frames) or None, what a
    source of the same dog is to be like or None, (the cut's frames to spare at its start
    and end, the action's frame of its first frame or None where it has none to spare),
    whether its strides are repeated at joins of its own, not at those of the same dog's
    motion cut before, its paws' contacts on the cut's frames (frames, 4) or None).

    Refuses a source whose gait is not the target's. Frames the user chose, or motions whose
    strides cannot be found, are taken as they are; otherwise the source is cut from the
    frames of its session that show the same dog's motion cut before (the same strides at
    the same phases, see :func:`stride_matching.session_frames`), else from the whole strides of
    its steady stretches most like ``like`` (see :func:`stride_matching.matching_strides`), or from
    its longest steady stretch where none holds enough strides; the target's frames are
    those of its steady stretch. A cut from the session gets a few more frames of it at each
    end (:func:`_spared`), which the analogy's alignments may leave out. ``like`` is
    (strides, trunk length m, placement, same dog, phase):
    ``placement`` (motion, first frame, last frame) of a motion of the same dog cut before,
    whose first and last poses the cut's ends are moved to, to a part of a frame
    (:func:`cut_ends.matching_frame`); ``same dog`` (that motion's :class:`_Input`, the
    (start, stop) frame ranges of it joined, one unless strides were repeated) or None: the
    source is cut to the same strides of its session, piece by piece;
    ``phase``: the stride phase (frames,) that the cut is to cover, that motion's own where
    the user chose its frames, else None (the target's).
    """
    report(target.used_note())
    if source.gait is None or target.gait is None:
        missing = source if source.gait is None else target
        report(f"{missing.obj.name}: strides not found ({missing.gait_error}); its frames "
                     "are used as they are")
        return source.obj, source.motion, None, None, (0, 0, None), False, None
    check_compatible(source.gait.pattern, target.gait.pattern, source.obj.name,
                     target.obj.name)
    report(source.used_note())
    if source.explicit:
        whole = [(0, source.motion.frames)]
        return source.obj, source.motion, source.phase_over(*whole[0]), \
            _like(source, source.gait.strides, whole, source.gait.phase), (0, 0, None), False, \
            source.gait.footfalls.contact
    name = source.obj.name
    phase = target.gait.phase[slice(*target.used)]
    if like is not None and like[4] is not None:
        phase = like[4]
    window = None
    begin, span = float(np.mod(phase[0], 1.0)), float(phase[-1] - phase[0])
    same = session = None
    if like is not None and like[3] is not None:
        if like[3][0].session is not None:
            session = like[3][0].session[0]
        same = _same_strides(source, *like[3])
    if same is not None:
        listed = ", ".join(f"{source.first + a}-{source.first + b - 1}" for a, b in same)
        report(f"{name}: frames {listed}, the same strides of its session as the same "
                     "dog's motion cut before, at the same phases.")
        pieces = same
    elif like is not None and like[0]:
        # Whole strides of one stretch; else the frames used where they hold B's strides (a
        # capture used whole, partial strides at its ends); else the most alike of the
        # stretches holding the most strides, unless the frames used hold more.
        usual = _usual(session.strides) if session is not None else None
        window = stride_matching.matching_strides(source.gait, *like[:2], begin, span,
                                                  like_usual=usual)
        used = source.gait.phase[slice(*source.used)]
        if window is None and not phase_ranges.holds(used, begin, span):
            window = stride_matching.matching_strides(source.gait, *like[:2], begin, span,
                                                      fewer=True, like_usual=usual)
            if window is not None and len(window[1]) < used[-1] - used[0]:
                window = None
        if window is not None:
            start, stop = window[0]
            report(f"{name}: frames {source.first + start}-{source.first + stop - 1}, "
                   f"{stride_matching.describe_strides(window[1])}: of its steady strides "
                   f"those most like {stride_matching.describe_strides(like[0])}.")
    if same is None:
        _, segments, cut_notes = phase_ranges.match_ranges(
            phase, {name: source.gait.phase}, target_name=target.obj.name,
            source_ranges={name: window[0] if window is not None else source.used},
            numbers={name: source.first, target.obj.name: target.first + target.used[0]})
        for note in cut_notes:
            report(note)
        pieces = segments[name]
    chosen = window[1] if window is not None else source.gait.strides
    if like is not None and like[2] is not None and len(pieces) == 1:
        start, end = _posed(source, pieces[0], like[2], report)
        first, stop = int(round(start)), int(round(end)) + 1
        (start, end), free = _spared(source, start, end)
        cut = cut_ends.cut_between(source.motion, start, end)
        times = np.linspace(start, end, cut.frames)
        cut_phase = np.interp(times, np.arange(source.motion.frames),
                              source.phase_over(int(start), int(np.ceil(end)) + 1))
        return source.obj, cut, cut_phase, _like(source, chosen, [(first, stop)], None), \
            (*free, source.first + start), False, _contact_at(source, times)
    if len(pieces) == 1:
        (first, last), free = _spared(source, pieces[0][0], pieces[0][1] - 1)
        first, stop = int(first), int(last) + 1
        return source.obj, source.motion.crop(first, stop), \
            source.phase_over(first, stop)[first:stop], \
            _like(source, chosen, [(first, stop)], None), (*free, source.first + first), False, \
            source.gait.footfalls.contact[first:stop]
    # strides repeated to cover B, joined at whole frames, the stride phase counting on
    # across each join; frames to spare before the first piece and after the last
    (first, last), free = _spared(source, pieces[0][0], pieces[-1][1] - 1)
    joined = [(int(first), pieces[0][1]), *pieces[1:-1], (pieces[-1][0], int(last) + 1)]
    own_joins = like is not None and like[3] is not None and same is None
    return source.obj, phase_ranges.take(source.motion, joined), \
        stride_phase.joined_phase(source.phase_over(min(a for a, _ in joined),
                                                    max(b for _, b in joined)), joined), \
        _like(source, chosen, pieces, None), \
        (*free, None), own_joins, \
        np.concatenate([source.gait.footfalls.contact[a:b] for a, b in joined])


def _contact_at(source, times):
    """The paws' contacts (k, 4), 0 to 1, of ``source``'s motion at fractional frames
    ``times`` (k,)."""
    contact = source.gait.footfalls.contact.astype(np.float64)
    frames = np.arange(contact.shape[0], dtype=np.float64)
    return np.column_stack([np.interp(times, frames, column) for column in contact.T])


def _same_strides(source, before, pieces):
    """(the (start, stop) frame ranges of ``source`` that show the ranges ``pieces`` of
    ``before`` (an :class:`_Input` of the same dog cut before): the same strides of its
    session at the same phases (:func:`stride_matching.session_frames`), so that where strides are
    repeated the joins fall at the same strides and phases of both), or None."""
    if before.session is None:
        return None
    whole, offset = before.session
    same = [stride_matching.session_frames(source.gait, whole, (a + offset, b + offset))
            for a, b in pieces]
    return None if None in same else same


def _like(source, chosen, pieces, phase):
    """What the next source of the same dog is to be like (see :func:`_matched`): the strides
    of ``chosen`` (:class:`strides.Stride` list of ``source.gait``) that the frames cut
    ``pieces`` ((start, stop) ranges joined, several where strides were repeated) overlap,
    and ``phase``."""
    overlapped = [s for s in chosen
                  if any(s.stop > first and s.start < stop - 1 for first, stop in pieces)]
    placement = (source.motion, pieces[0][0], pieces[0][1] - 1) if len(pieces) == 1 else None
    return overlapped, source.gait.size, placement, (source, pieces), phase


def _usual(moving):
    """(median speed m/s, median duration s) of :class:`strides.Stride` list ``moving``, or
    None for none."""
    if not moving:
        return None
    return (float(np.median([s.speed for s in moving])),
            float(np.median([s.duration for s in moving])))


def _posed(source, piece, placement, report):
    """(start, end) fractional frames, both included, of ``source`` near the (start, stop)
    frames ``piece``, where its poses are those of ``placement`` (see :func:`_matched`) at
    its first and last frame (see :func:`cut_ends.matching_frame`)."""
    motion, first, last = placement
    period = int(round(source.gait.pattern.stride_period * source.gait.footfalls.fps))
    start = cut_ends.matching_frame(source.motion, piece[0], motion, first, period)
    end = cut_ends.matching_frame(source.motion, piece[1] - 1, motion, last, period)
    if end - start < 1:
        return float(piece[0]), float(piece[1] - 1)
    report(f"{source.obj.name}: frames {source.first + start:.1f}-"
                 f"{source.first + end:.1f}, where its poses are those at the ends of the "
                 "motion of the same dog cut before.")
    return start, end


def _spared(source, start, end):
    """((start, end) frames of ``source``, both included, with up to :data:`_SPARE` of a
    stride more of its motion at each end; (frames to spare at the start, at the end)): the
    frames added and as many again, which its alignment may leave out where the cut's ends
    are off the target's phase."""
    spare = int(round(_SPARE * source.gait.pattern.stride_period * source.gait.footfalls.fps))
    before = int(min(spare, np.floor(start)))
    after = int(min(spare, np.floor(source.motion.frames - 1 - end)))
    return (start - before, end + after), (2 * before, 2 * after)


def _sessions_apart(inputs, healthy_label, affected_label):
    """Whether A and A' (by label) are the same dog's armatures with bones of other lengths:
    each rebuilt from its own session of markers."""
    found = {source.obj.name: source.obj for role in ("healthy", "affected")
             for source in inputs[role]}
    if healthy_label not in found or affected_label not in found:
        return False
    lengths = [[bone.length for bone in found[label].data.bones]
               for label in (healthy_label, affected_label)]
    return len(lengths[0]) == len(lengths[1]) and not np.allclose(*lengths, rtol=1e-4)


def _dog_size(inputs, role):
    """The size (m) the ``role``'s motions are carried from onto the target's: for A', where
    one healthy capture is given, that capture's, A and A' being the same dog (two sessions
    of one dog rebuilt from markers get bone lengths a few millimetres apart, which would
    scale A''s speed and height by another factor than A's, a change that is no condition);
    else None, each armature's own."""
    if role == "affected" and len(inputs["healthy"]) == 1:
        return armature.rest_size(inputs["healthy"][0].obj)
    return None


def _normalized(matched, target_size, as_standard, source_size=None):
    """(label, motion, stride phase, spare, own joins, contacts) from (armature, motion,
    stride phase, spare, own joins, contacts), the motions carried onto the target's
    proportions (thesis sec. 3.2);
    ``spare``: the frames to spare at the motion's start and end and the action's frame of
    its first frame (None where it has none to spare); ``own joins``: whether strides are
    repeated at joins of its own, not at those of the same dog's motion cut before;
    ``contacts``: its paws' (frames, 4) or None. A standard has no one phase, no frames to
    spare, no joins and no contacts. ``source_size``: the size
    (m) to carry every motion from, if not its own armature's."""
    scaled = [(obj.name, scale_locations(m, target_size / (source_size or
                                                           armature.rest_size(obj))),
               phase, free, joins, contact) for obj, m, phase, free, joins, contact in matched]
    if as_standard and len(scaled) > 1:
        label = "standard(" + "+".join(name for name, *_ in scaled) + ")"
        return [(label, standard([m for _, m, *_ in scaled]), None, (0, 0, None), False,
                 None)]
    return scaled


def _write_result(context, target, healthy_label, affected_label, motion):
    """A new armature with B's bones and the synthesized motion; the inputs stay as they are."""
    target_obj = target.obj
    name = f"{target_obj.name} as {affected_label}"
    obj = armature.copy_armature(context, target_obj, name, context.scene.collection)
    armature.write_motion(obj, motion, name, context.scene.frame_start)
    obj[armature.FPS_KEY] = motion.fps
    obj[RESULT_KEY] = f"{healthy_label} : {affected_label} :: {target_obj.name}"
    start, stop = target.used
    obj[TARGET_FRAMES_KEY] = (target.first + start, target.first + stop - 1)
    for key, label in zip(INPUT_KEYS.values(), (healthy_label, affected_label, target_obj.name),
                          strict=True):
        obj[key] = label
    return obj
