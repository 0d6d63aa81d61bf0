"""The motion analogy A : A' :: B : B' (thesis sec. 3.4 to 3.7): B' from A, A' and B.

Takes A, A' and B (:class:`~gait_analogy.motion.Motion`, the same DOFs; optionally their
stride phases, limbs and stances) and gives a :class:`Synthesis`: B' with the alignments, the
fit and the timing that made it. The steps: A aligned onto B and A' onto A
(:mod:`timewarp`, in :mod:`pose_space`), the per-DOF fit (:mod:`fit`), the root's change
(:mod:`root_change`), what repeats over strides (:mod:`over_strides`), each limb's change
(:mod:`limb_change`), the timing (:mod:`timing`).
"""

from dataclasses import dataclass, field

import numpy as np

from ..motion import Motion, analysed_together, from_analysis_space, moved
from . import body_turns, cut_ends, limb_rhythm, pose_space, timewarp
from .fit import DEFAULT_WEIGHTS, Fit, Weights, fit
from .limb_change import limbs_at_their_phase, stance_weights
from .over_strides import change_over_strides, travel_over_strides
from .root_change import root_change_in_body_axes, root_turned_in_body_axes, root_turns_at_phase
from .timing import phase_timing, retime

_LAST_FRAME = 0.1  # B' keeps a last frame its timing misses by less than this (frames)
SCALE_SHARE = 0.9  # of A''s change that a scale must explain to be carried as a (spatial fit)


@dataclass(frozen=True)
class Synthesis:
    """The result B' with what produced it, for reports and checks.

    ``healthy_alignment`` maps A onto B's frames, ``affected_alignment`` A' onto A's (the
    same dog, so a closer match than A' onto B; S_A'->B is the two composed); ``fit`` holds
    a(t), b(t) per DOF on B's frames, in pose space; ``timing`` is B's frames expressed in B' frames
    (frames_B,), strictly increasing, the curve S_B->B' of eq. 10 before inversion; ``used``
    the (first, last) frames of A and of A' used (fractional for A'), of the motions given
    (all of them unless they had frames to spare).
    """

    motion: Motion
    healthy_alignment: timewarp.Alignment
    affected_alignment: timewarp.Alignment
    fit: Fit
    timing: np.ndarray
    warped_healthy: np.ndarray = field(repr=False)
    warped_affected: np.ndarray = field(repr=False)
    used: tuple = ()


def synthesize(healthy: Motion, affected: Motion, target: Motion, /, *,
               weights: Weights = DEFAULT_WEIGHTS, max_slope: int = 2,
               stride_phases: tuple | None = None, limbs=None,
               free_ends: tuple = ((0, 0), (0, 0)), sessions_apart: bool = False,
               stances: tuple | None = None) -> Synthesis:
    """Make B' from A (healthy), A' (affected) and B (target), all with the same DOFs.

    The motions are taken as they are (crop them to corresponding strides first). A and A'
    should already be carried onto B's proportions (:func:`motion.scale_locations`). B' has
    B's frame rate and DOF order. Curves are fitted and aligned in pose space
    (:mod:`pose_space`): A and A' about A's mean pose, B about its own; A is aligned to B by
    the shapes of their curves (:func:`pose_space.matched_spreads`), A' to A as they are.

    ``stride_phases``: optionally the stride phase of A's and of B's frames, (frames_A,) and
    (frames_B,) (:func:`stride_phase.stretch_phase`, from their footfalls). With them, the
    timing carries A''s rhythm over to B at the same phase of the stride
    (:func:`timing.phase_timing`); without, at the frames the pose alignment of A onto B matched.
    ``limbs``: optionally the joint names of the four limbs, each top to paw; with them, A''s
    rhythm is the one its limbs share (:mod:`limb_rhythm`), else that of the whole pose.
    ``free_ends``: for A and for A', how many of its first and last frames are to spare (a
    source cut from a session with frames beyond the strides matched): its alignment
    (A onto B, A' onto A) may leave them out (:func:`timewarp.align`), so that where its
    cut's ends are a few frames off the target's phase the poses still meet.
    ``sessions_apart``: A and A' were rebuilt from two sessions of markers on the dog (their
    skeletons differ): A' is aligned to A about its own mean pose, and A' to A and A to B
    without the limbs' short end segments (:func:`session_features`).
    ``stances``: optionally where each paw (LH, LF, RH, RF) of A and of B is on the ground,
    (frames_A, 4) and (frames_B, 4), 1 in stance and 0 in swing (the footfalls' contacts);
    with them and ``limbs``, a hind limb's change made by its own motion is made separately
    in its stance and its swing (:func:`limb_change.change_by_stance_and_swing`).
    """
    used = ((0, healthy.frames - 1), (0, affected.frames - 1))
    if stances is not None and (len(stances[0]) != healthy.frames
                                or len(stances[1]) != target.frames):
        raise ValueError(f"stances of {len(stances[0])} and {len(stances[1])} frames for "
                         f"motions of {healthy.frames} and {target.frames}")
    apart = (limbs or ()) if sessions_apart else None  # the limbs whose ends are left out
    prepared_target = _prepared_target(target, apart)
    healthy_alignment = None
    if any(free_ends[0]) or any(free_ends[1]):
        healthy, affected, phase, used, healthy_alignment = _trimmed(
            healthy, affected, prepared_target, free_ends, max_slope,
            None if stride_phases is None else stride_phases[0], apart)
        if stride_phases is not None:
            stride_phases = (phase, stride_phases[1])
        if stances is not None:
            stances = (np.asarray(stances[0])[used[0][0]:used[0][1] + 1], stances[1])
    b_motion, travel, b_reference, _ = prepared_target
    a_motion, a2_motion, (a_shape, b_shape, a_features, a2_features) = _prepared(
        healthy, affected, prepared_target, apart)
    if healthy_alignment is None:
        healthy_alignment = timewarp.align(a_shape, b_shape, max_slope=max_slope)
    if limbs:
        affected_alignment, limb_times = limb_rhythm.align_limbs(a2_features, a_features,
                                                                 a_motion, limbs, max_slope)
    else:
        affected_alignment = timewarp.align(a2_features, a_features, max_slope=max_slope)
    healthy_time = timewarp.refine(a_shape, b_shape, healthy_alignment)
    affected_on_healthy = timewarp.refine(a2_features, a_features, affected_alignment)
    affected_time = np.interp(healthy_time, np.arange(a_motion.frames), affected_on_healthy)
    warped_healthy = timewarp.resample(a_motion.values, healthy_time)
    affected_at = timewarp.sampler(a2_motion.values)
    warped_affected = affected_at(affected_time)
    if limbs:
        affected_on_healthy = limb_rhythm.shared_rhythm(affected_on_healthy, limb_times)
        carried = limb_rhythm.carried_by_limbs(a_motion, limbs)
        warped_affected[:, carried] = affected_at(
            np.interp(healthy_time, np.arange(a_motion.frames), affected_on_healthy))[:, carried]
    spatial = fit(warped_healthy, warped_affected, weights=weights, fps=b_motion.fps,
                  min_scale_share=SCALE_SHARE)
    spatial = root_change_in_body_axes(spatial, b_motion, warped_healthy, warped_affected,
                                       np.interp(healthy_time, np.arange(a_motion.frames),
                                                 body_turns.travel_yaw(a_motion)))
    if stride_phases is not None:
        spatial = travel_over_strides(spatial, b_motion, stride_phases[1])
        spatial = change_over_strides(spatial, b_motion, stride_phases[1])
        spatial = root_turns_at_phase(spatial, b_motion, np.interp(
            healthy_time, np.arange(a_motion.frames), stride_phases[0]), stride_phases[1])
        if limbs:
            on_b = None if stances is None else (
                stance_weights(stances[0], a_motion.fps, healthy_time),
                stance_weights(stances[1], b_motion.fps))
            spatial = limbs_at_their_phase(spatial, b_motion, warped_healthy,
                                           warped_affected, stride_phases[1], limbs,
                                           stances=on_b)
    aligned_result = root_turned_in_body_axes(spatial, b_motion)
    if stride_phases is None:
        # A's seconds in B's: a change of rhythm within A's strides carries over in proportion
        # to B's strides, not as so many of A's seconds.
        to_b = (b_motion.frames - 1) / b_motion.fps / ((a_motion.frames - 1) / a_motion.fps)
        timing = retime(healthy_time / a_motion.fps * to_b,
                        affected_time / a2_motion.fps * to_b, fps=b_motion.fps,
                        weights=weights, max_slope=max_slope)
        # the pose alignment's first frames are matched by force and say nothing of a delay
        timing = timing - timing[0]
        first, last = 0.0, timing[-1]
    else:
        on_b = phase_timing(*stride_phases, affected_on_healthy,
                            fps=(a_motion.fps, b_motion.fps))
        timing = retime(*on_b, fps=b_motion.fps, weights=weights, max_slope=max_slope)
        # B's first and last frames fall where A''s rhythm puts them: B' starts with B's
        # first frame and holds as many frames as the rhythm puts between the two
        start, end = on_b[1][0] * b_motion.fps, on_b[1][-1] * b_motion.fps
        first, last = timing[0], timing[0] + end - start
    # B' frame k at B' time first + k, to the last frame B's timing reaches (or misses by less
    # than the fit's smoothing)
    count = int(np.floor(last - first + _LAST_FRAME)) + 1
    frames = np.interp(first + np.arange(count, dtype=np.float64), timing,
                       np.arange(timing.size))
    result = b_motion.with_values(timewarp.resample(aligned_result, frames))
    travel = moved(travel, pose_space.distance_at(aligned_result, b_motion, frames[0]))
    result = pose_space.from_pose_space(result, b_reference)
    return Synthesis(
        motion=from_analysis_space(result, travel),
        healthy_alignment=healthy_alignment,
        affected_alignment=affected_alignment,
        fit=spatial,
        timing=timing,
        warped_healthy=warped_healthy,
        warped_affected=warped_affected,
        used=used,
    )


def _prepared_target(target, apart=None):
    """B in pose space, its travel, its reference pose and its features (without the limbs'
    end segments where ``apart``): found once for the alignments of both A and the A cut
    from it (:func:`_trimmed`)."""
    (b_motion, travel), = analysed_together(target)
    b_motion, b_reference = pose_space.to_own_pose_space(b_motion)
    b_features = pose_space.features(b_motion)
    if apart is not None:
        b_features = without_limb_ends(b_features, b_motion, apart)
    return b_motion, travel, b_reference, b_features


def _prepared(healthy, affected, prepared_target, apart=None):
    """A and A' in B's DOF order and pose space (about A's mean pose), and the features the
    alignments compare: A's and B's shapes (:func:`pose_space.matched_spreads`), A's and A''s
    features as they are; B as :func:`_prepared_target` gives it."""
    b_motion, _, _, b_features = prepared_target
    (a_motion, _), (a2_motion, _) = analysed_together(healthy, affected, like=b_motion)
    a_motion, a_reference = pose_space.to_own_pose_space(a_motion)
    a2_motion = pose_space.to_pose_space(a2_motion, a_reference)
    a_features, a2_features = pose_space.features(a_motion), pose_space.features(a2_motion)
    if apart is not None:
        a_features, a2_features = session_features(a_features, a2_features, a_motion, apart)
    shapes = pose_space.matched_spreads(a_features, b_features)
    return a_motion, a2_motion, (*shapes, a_features, a2_features)


def _trimmed(healthy, affected, prepared_target, free_ends, max_slope, healthy_phase,
             apart=None):
    """(A, A', A's stride phase or None, the frames of each used (see :class:`Synthesis`),
    the cropped A's alignment onto B) without the frames to spare (``free_ends``, see
    :func:`synthesize`) that the alignments leave out: A from the frame where its alignment
    onto B starts to the one where it ends, A' between the (fractional) frames of its
    alignment onto A that show them (:func:`cut_ends.cut_between`). A's alignment, cropped
    to the frames it joins (:func:`timewarp.from_first_source_frame`), is the cropped A's."""
    *_, (a_shape, b_shape, a_features, a2_features) = _prepared(healthy, affected,
                                                                 prepared_target, apart)
    healthy_alignment = timewarp.align(a_shape, b_shape, max_slope=max_slope,
                                       free_ends=free_ends[0])
    first, last = int(healthy_alignment.path[0, 0]), int(healthy_alignment.path[-1, 0])
    on_healthy = timewarp.refine(a2_features, a_features, timewarp.align(
        a2_features, a_features, max_slope=max_slope, free_ends=free_ends[1]))
    phase = None if healthy_phase is None else healthy_phase[first:last + 1]
    ends = float(on_healthy[first]), float(on_healthy[last])
    return healthy.crop(first, last + 1), cut_ends.cut_between(affected, *ends), phase, \
        ((first, last), ends), timewarp.from_first_source_frame(healthy_alignment)


def session_features(healthy: np.ndarray, affected: np.ndarray, motion: Motion, limbs, /
                     ) -> tuple:
    """A's and A''s alignment features (frames, features) for two sessions of markers on the
    dog: A' moved to A's mean, and the rotations of each limb's two last segments (a paw and
    the metatarsus or metacarpus above it) left out of both. ``motion`` names the columns
    (A in pose space); ``limbs`` the joint names of each limb, top to paw (none: no limb is
    left out).

    A marker stuck a few millimetres elsewhere in the second session turns a short segment by
    degrees throughout; as it is, that offset pulls each frame of A' towards the frames of A
    whose pose happens to lie that way. The short end segments, whose markers sit 2 to 5 cm
    apart, turn by tens of degrees between the sessions with the skin's movement and the
    markers' re-placement: on the soft-tissue marker captures B' came 1 to 3 frames late. The
    fit still carries A''s posture and every segment as they are.
    """
    affected = affected - affected.mean(axis=0) + healthy.mean(axis=0)
    return without_limb_ends(healthy, motion, limbs), without_limb_ends(affected, motion, limbs)


def without_limb_ends(features: np.ndarray, motion: Motion, limbs, /) -> np.ndarray:
    """``features`` (frames, features) of ``motion`` with the rotations of each limb's two
    last segments (``limbs``: joint names, top to paw) set to 0 (see :func:`session_features`).
    """
    ends = {joint for limb in limbs for joint in list(limb)[-2:]}
    columns = [i for i, name in enumerate(motion.dof_names)
               if ".rot_" in name and name.split(".")[0] in ends]
    features = features.copy()
    features[:, columns] = 0.0
    return features
