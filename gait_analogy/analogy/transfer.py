"""The motion analogy A : A' :: B : B' (thesis sec. 3.4 to 3.7), per DOF and for timing.

The fit (thesis eq. 3 to 6, in the consistent direction A -> A')
-----------------------------------------------------------------
For one DOF with time-aligned curves x = A~ and y = A'~ (frames,), find smooth a(t), b(t) with
``y ~ a x + b`` by minimizing::

    E(a, b) = ||diag(x) a + b - y||^2 + wa r^2 ||D a||^2 + wb r^2 ||D b||^2 + eps ||a - 1||^2

Conventions that make the result meaningful whatever the units:

- **About each subject's own posture.** x and y are taken relative to A's mean, and B' is made
  about B's mean: ``B' = mean(B) + a (B - mean(B)) + b``. Offsetting a DOF by a constant in A,
  A' and B then offsets B' by the same constant, which the thesis's plain form does not do
  when a != 1.
- **Unit-free weights.** x and y are divided by the spread s of A and A' about A's mean (their
  RMS), so a DOF that moves 1 degree or 60, in degrees or radians, gets the same fit; b comes
  back multiplied by s. The weights are those of curves of unit spread sampled at 60 fps: at
  another rate the difference terms are rescaled by ``r = fps / 60`` so that a(t) and b(t) keep
  the same smoothness in seconds. The thesis's values wa = 2e6, wb = 2 are the defaults.
- **First differences.** D is the (frames - 1, frames) forward-difference matrix. The thesis's
  eq. 5 uses central differences inside, whose null space holds the frame-to-frame alternating
  sequence, so noise at the highest frequency would pass its smoothing untouched.
- **A DOF that does not move.** Where x carries no information (A's spread under 1e-6 of the
  pair's), a = 1 and b is the smoothed offset; elsewhere a small ``eps`` pull of a towards 1
  keeps the system well-posed. Never NaN.
- **A scale only where the change is one** (``min_scale_share``, the spatial fit's 0.9). With
  b(t) nearly free, a(t) is set by the curves' details: a change that comes and goes with the
  stride (a paw lifted higher at mid-swing, a stiffer swing) is taken in part for a scale of
  the whole swing, and that scale, applied to B's own swing, changes B at every phase. Where a
  constant scale of A's curve (least squares) explains less than that share of the variance
  of A''s change y - x, the DOF gets a = 1 and the change is carried as it is at each moment,
  b(t) = y - x smoothed; where it explains more (a hip's range cut by a third), a(t) is fitted.

The normal equations form a symmetric positive definite system with bandwidth 2 when a and b
are interleaved, solved by banded Cholesky in O(frames) per DOF.

Timing (thesis eq. 8 to 10)
---------------------------
The alignment curves S_A->B and S_A'->B (source times, in seconds, on B's frames) are fitted
as one more DOF and the fit applied to B's own clock, S_B->B(t) = t. The result, B's frames
expressed in B' time, is made strictly increasing within the slope limit, inverted, and used
to resample B'~: B' then has A''s rhythm relative to A.
"""

import functools
from dataclasses import dataclass, field

import numpy as np

from ..errors import GaitAnalogyError
from ..frame_curves import gaussian_smooth, solve_tridiagonal
from ..motion import Motion, analysed_together, from_analysis_space, moved, root_rotation_columns
from . import body_turns, cut_ends, limb_rhythm, pose_space, timewarp

REFERENCE_FPS = 60.0
_PRIOR_A = 1e-6
_SPREAD_FLOOR = 1e-9
_LAST_FRAME = 0.1  # B' keeps a last frame its timing misses by less than this (frames)
_STILL = 1e-6  # A's spread, relative to A and A' together, below which a DOF does not move
SCALE_SHARE = 0.9  # of A''s change that a scale must explain to be carried as a (spatial fit)


@dataclass(frozen=True)
class Weights:
    """Smoothness weights of a(t) and b(t), unit-free (see the module docstring)."""

    wa: float = 2e6
    wb: float = 2.0

    def __post_init__(self):
        if not (self.wa >= 0 and self.wb >= 0):
            raise GaitAnalogyError(f"weights must be non-negative; got wa={self.wa}, wb={self.wb}")


@dataclass(frozen=True)
class Fit:
    """Per-DOF analogy parameters on the target's frames.

    ``a`` is unitless, ``b`` in the DOF's units; both (frames, dofs). ``source_mean`` (dofs,)
    is A's posture about which the fit was made.
    """

    a: np.ndarray
    b: np.ndarray
    source_mean: np.ndarray

    def apply(self, target: np.ndarray) -> np.ndarray:
        """Thesis eq. 7 about the target's own posture: (frames, dofs) -> (frames, dofs)."""
        target_mean = target.mean(axis=0)
        return target_mean + self.a * (target - target_mean) + self.b


def fit(healthy: np.ndarray, affected: np.ndarray, /, *, weights: Weights = Weights(),
        fps: float = REFERENCE_FPS, min_scale_share: float = 0.0) -> Fit:
    """Fit ``affected ~ a * healthy + b`` per DOF on time-aligned curves of shape (frames, dofs).

    ``min_scale_share`` (0 to 1): DOFs whose change from ``healthy`` to ``affected`` a constant
    scale of ``healthy`` explains less of (share of its variance) get a = 1 (see the module
    docstring); 0 fits a(t) everywhere.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.linspace(0, 4 * np.pi, 240)[:, None]
    >>> f = fit(10 * np.sin(t), 5 * np.sin(t) + 3)
    >>> round(float(f.a.mean()), 3), round(float(f.b.mean()), 3)
    (0.5, 3.0)
    """
    x = np.asarray(healthy, dtype=np.float64)
    y = np.asarray(affected, dtype=np.float64)
    if x.shape != y.shape or x.ndim != 2:
        raise GaitAnalogyError(
            f"fit needs two aligned (frames, dofs) arrays; got {x.shape} and {y.shape}"
        )
    if x.shape[0] < 2:
        raise GaitAnalogyError("fit needs at least 2 aligned frames")
    if not (np.isfinite(x).all() and np.isfinite(y).all()):
        raise GaitAnalogyError("aligned curves contain NaN or infinite values; fill gaps first")
    mean = x.mean(axis=0)
    xc, yc = x - mean, y - mean
    spread = np.sqrt(0.5 * (np.mean(xc**2, axis=0) + np.mean(yc**2, axis=0)))
    spread = np.where(spread > _SPREAD_FLOOR, spread, 1.0)
    xn, yn = xc / spread, yc / spread
    rate = (fps / REFERENCE_FPS) ** 2
    still = np.sqrt(np.mean(xn**2, axis=0)) < _STILL
    if min_scale_share > 0:
        still |= scale_share(xn, yn) < min_scale_share
    # the change smoothed for every DOF (the still ones keep it), a(t) and b(t) fitted for
    # the others
    a, b = np.ones_like(xn), _smooth(yn - xn, weights.wb * rate)
    a[:, ~still], b[:, ~still] = _solve(xn[:, ~still], yn[:, ~still], weights.wa * rate,
                                        weights.wb * rate)
    return Fit(a=a, b=b * spread, source_mean=mean)


def scale_share(healthy: np.ndarray, affected: np.ndarray, /) -> np.ndarray:
    """Per DOF (dofs,), the share of the variance of the change ``affected - healthy`` that a
    constant scale of ``healthy`` explains (least squares), both (frames, dofs) about
    ``healthy``'s mean: 1 for a pure change of range, near 0 for a change that comes and goes
    at some phases."""
    x = np.asarray(healthy, dtype=np.float64)
    change = np.asarray(affected, dtype=np.float64) - x
    change = change - change.mean(axis=0)
    x = x - x.mean(axis=0)
    power = np.sum(x**2, axis=0)
    covariance = np.sum(change * x, axis=0)
    explained = covariance**2 / np.maximum(power, np.finfo(float).tiny)
    return explained / np.maximum(np.sum(change**2, axis=0), np.finfo(float).tiny)


def _smooth(y, w):
    """argmin_b ||b - y||^2 + w ||D b||^2 for each column of y (frames, k)."""
    n = y.shape[0]
    if not y.shape[1]:
        return y.copy()
    diagonal = 1.0 + w * np.r_[1.0, np.full(n - 2, 2.0), 1.0]
    return solve_tridiagonal(np.full(n - 1, -w), diagonal, np.full(n - 1, -w), y)


def _solve(x, y, wa, wb):
    """The normal equations of every DOF solved at once; x, y (frames, dofs) -> a, b.

    Per frame i the unknowns (a_i, b_i) of each DOF are a block of two, coupled to the next
    frame's by the smoothness weights: a block-tridiagonal system per DOF.
    """
    n, dofs = x.shape
    second = np.ones(n)
    second[1:-1] = 2.0  # diagonal of D^T D
    diagonal = np.empty((n, dofs, 2, 2))
    diagonal[..., 0, 0] = x**2 + (wa * second + _PRIOR_A)[:, None]
    diagonal[..., 0, 1] = diagonal[..., 1, 0] = x
    diagonal[..., 1, 1] = (1.0 + wb * second)[:, None]
    beside = np.zeros((n - 1, dofs, 2, 2))  # a_i -- a_{i+1} and b_i -- b_{i+1}
    beside[..., 0, 0], beside[..., 1, 1] = -wa, -wb
    rhs = np.stack([x * y + _PRIOR_A, y], axis=-1)[..., None]
    solution = solve_tridiagonal(beside, diagonal, beside, rhs)[..., 0]
    return solution[..., 0], solution[..., 1]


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
               weights: Weights = Weights(), max_slope: int = 2,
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
    (:func:`phase_timing`); without, at the frames the pose alignment of A onto B matched.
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
    in its stance and its swing (:func:`change_by_stance_and_swing`).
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


def travel_over_strides(spatial: Fit, motion: Motion, phase: np.ndarray, /) -> Fit:
    """``spatial`` with b(t) of the root's travel (its distance along and across the heading)
    kept as what changes over strides and what repeats in every stride of ``motion`` (B;
    ``phase`` (frames,) its stride phase), the rest smoothed over a stride.

    A' is compared with A at the frames its alignment gives, a few tenths of a frame off and
    not the same in every stride, and at a trot that is a centimetre of travel. The change of
    the distance is taken as a linear trend (a steady change of speed), the first four
    harmonics of the stride phase (a lurch in every stride, fitted by least squares) and the
    remainder smoothed with weight the stride's frames squared (:func:`fit`'s smoothing, in
    frames).
    """
    phase = np.asarray(phase, dtype=np.float64)
    if not phase[-1] - phase[0] > 0:
        return spatial
    columns = _travel_columns(motion)
    b = spatial.b.copy()
    b[:, columns] = _over_strides(b[:, columns], phase, _HARMONICS, 1.0, shrink=False)
    return Fit(a=spatial.a, b=b, source_mean=spatial.source_mean)


def root_turns_at_phase(spatial: Fit, motion: Motion, healthy_phase: np.ndarray,
                       phase: np.ndarray, /) -> Fit:
    """``spatial`` with the part of the root's rotation change b(t) that repeats in every
    stride moved to B's phase of the stride.

    b(t) is on B's frames through the pose alignment of A onto B, which can match two dogs'
    poses (a slow walk against a faster, turning one) a fifth of a stride off the phase of
    their footfalls: the condition's roll and pitch of the trunk with the stride would come
    at another moment of B's stride. ``healthy_phase`` (frames_B,) is A's stride phase at
    B's frames through that alignment, ``phase`` (frames_B,) B's own (strides). Where the
    two differ on average by more than the footfalls' own precision (``PHASE_PRECISION``),
    the root's b(t) is fitted by least squares as a linear trend and the first four
    harmonics of A's phase, and those harmonics are played again at B's phase, frame by
    frame: the alignment's lead wanders along the walk (on the uncut real sessions 0.215 of
    a stride, 0.085 RMS about that), and moving them by the mean lead alone left the trunk's
    roll up to a tenth of a stride off. The rest of b(t) stays as it is. Within that
    precision nothing is moved: from footfall to footfall the phase of a noisy capture
    jitters by a few hundredths of a stride, where the pose alignment is the steadier.
    """
    healthy_phase = np.asarray(healthy_phase, dtype=np.float64)
    phase = np.asarray(phase, dtype=np.float64)
    lead = np.angle(np.mean(np.exp(2j * np.pi * (healthy_phase - phase)))) / (2 * np.pi)
    columns = root_rotation_columns(motion)
    if abs(lead) <= PHASE_PRECISION or columns is None:
        return spatial
    b = spatial.b.copy()
    b[:, columns] += _played_at(b[:, columns], healthy_phase, phase)
    return Fit(a=spatial.a, b=b, source_mean=spatial.source_mean)


def root_change_in_body_axes(spatial: Fit, motion: Motion, healthy: np.ndarray,
                             affected: np.ndarray, healthy_yaw: np.ndarray, /) -> Fit:
    """``spatial`` with the root's rotation change as a turn in the body's axes
    (:mod:`body_turns`) where the fit carries it as a change, not a scale (a = 1 in the
    root's three rotation DOFs): b(t) there the turn from A to A' at B's frames in A's axes
    of travel. ``healthy`` and ``affected`` (frames_B, dofs) are A and A' at B's frames,
    ``healthy_yaw`` (frames_B,) A's direction of travel there (:func:`body_turns.travel_yaw`);
    ``motion`` (B) names the columns. Play it with :func:`root_turned_in_body_axes`.

    Where a scale of the root's rotation explains A''s change (:data:`SCALE_SHARE`; the
    made-up hip dysplasia's wider roll), it stays a scale of B's own rotation vectors: with
    B = A, B' is then A' within a millimetre, as the curves fitted as they are give it.
    """
    columns = _turned_root_columns(spatial, motion)
    if columns is None:
        return spatial
    b = spatial.b.copy()
    b[:, columns] = body_turns.change_in_body_axes(healthy[:, columns], affected[:, columns],
                                                   healthy_yaw)
    return Fit(a=spatial.a, b=b, source_mean=spatial.source_mean)


def root_turned_in_body_axes(spatial: Fit, motion: Motion, /) -> np.ndarray:
    """``spatial`` applied to B (``motion``, pose space), the root's rotation turned by its
    b(t) in B's own axes of travel where :func:`root_change_in_body_axes` made it a turn:
    (frames_B, dofs)."""
    values = spatial.apply(motion.values)
    columns = _turned_root_columns(spatial, motion)
    if columns is not None:
        values[:, columns] = body_turns.turned_in_body_axes(
            motion.values[:, columns], spatial.b[:, columns], body_turns.travel_yaw(motion))
    return values


def _turned_root_columns(spatial, motion):
    """The root's rotation columns where ``spatial`` carries no scale of them, else None."""
    columns = root_rotation_columns(motion)
    return None if columns is None or np.any(spatial.a[:, columns] != 1.0) else columns


PHASE_PRECISION = 0.05  # strides: footfall phases and a pose alignment agree to about this


def limbs_at_their_phase(spatial: Fit, motion: Motion, healthy: np.ndarray,
                         affected: np.ndarray, phase: np.ndarray, limbs, /, *,
                         stances: tuple | None = None) -> Fit:
    """``spatial`` with the change of every limb made by B's own motion of that limb
    (:func:`change_by_own_motion`) where the pose alignment put the limbs off B's in their
    swing.

    b(t) is on B's frames through the pose alignment of A onto B, which matches whole poses:
    two unlike walks keep other lags between their limbs (on the shared real dog a slow,
    straight walk with each paw down three quarters of the stride, against a faster, turning
    one: the alignment put A's limbs 0.1 to 0.2 of a stride off B's in their swing), and a
    change of a limb's swing came at another moment of B's. ``healthy`` and ``affected``
    (frames_B, dofs) are A and A' at B's frames (the pose alignment), ``phase`` (frames_B,)
    B's stride phase, ``limbs`` the joint names of each limb. The limbs' rotations in A and
    in B, each DOF over its spread, are taken as a linear trend and the first four harmonics
    of B's phase (least squares); their lag is the share of a stride, within half a stride,
    by which B's cycle of every limb's DOFs together best matches A's (least squares over a
    stride, to 1/200 of a stride): one figure over all the limbs, which a limb's own noise
    moves less than its own lag. Where it exceeds :data:`LIMB_LAG`, the alignment does not
    match the two walks' limbs, and every limb's DOFs get a = 1 and b(t) the change as A's
    own motion of each DOF makes it, played on B's. With less than a whole stride of B, or
    the lag within :data:`LIMB_LAG`, ``spatial`` is returned as it is.
    ``stances``: optionally A's and B's stance weights on B's frames, (frames_B, 4) each
    (:func:`stance_weights`; paws LH, LF, RH, RF, the order of ``limbs``): the hind limbs'
    change is then made separately in stance and in swing (:func:`change_by_stance_and_swing`).
    Not the fore limbs': on the shared real dog their change followed the pelvis hiked with
    the lame hind's stance (held by the planted fore paw), which comes at another moment of
    another walk's fore stance, and B' of an uncut session lost a twentieth of the condition
    recovered.
    """
    phase = np.asarray(phase, dtype=np.float64)
    if phase[-1] - phase[0] < 1:
        return spatial
    columns = [[motion.index(f"{joint}.rot_{axis}") for joint in limb for axis in "xyz"
                if f"{joint}.rot_{axis}" in motion.dof_names] for limb in limbs]
    source, target = np.asarray(healthy), motion.values
    every = [column for limb in columns for column in limb]
    if not every or abs(_cycle_lag(source[:, every], target[:, every], phase)) <= LIMB_LAG:
        return spatial
    a, b = spatial.a.copy(), spatial.b.copy()
    for paw, limb in enumerate(columns):
        if not limb:
            continue
        a[:, limb] = 1.0
        if stances is not None and paw in _HIND:
            b[:, limb] = change_by_stance_and_swing(
                source[:, limb], np.asarray(affected)[:, limb], target[:, limb],
                stances[0][:, paw], stances[1][:, paw])
        else:
            b[:, limb] = change_by_own_motion(source[:, limb], np.asarray(affected)[:, limb],
                                              target[:, limb])
    return Fit(a=a, b=b, source_mean=spatial.source_mean)


_HIND = (0, 2)  # the hind paws' places in LH, LF, RH, RF


def change_by_own_motion(healthy: np.ndarray, affected: np.ndarray, target: np.ndarray,
                         /) -> np.ndarray:
    """The change (frames_B, k) that B's own motion ``target`` (frames_B, k) gets where each
    DOF changes with its own motion as in A: ``affected - healthy`` (A' and A at the same
    frames, (frames, k)) fitted per DOF by least squares as a constant, a scale of A's curve
    about its mean and a scale of its rate of change per frame (a lead), and those three
    played on B's curve.

    A change that follows the dog's own limb angles (a hip's range cut about its neutral, a
    swing shortened or played ahead) is then sized and timed by B's own swing, stride by
    stride, where b(t) as it is carries A's swing, larger at a faster walk, and A's strides'
    differences. The rate of change is per frame of B's, to which A's curves are aligned, so
    a lead of a share of A's stride becomes the same share of B's.
    """
    change = np.empty(np.shape(target))
    for k in range(change.shape[1]):
        coefficients = np.linalg.lstsq(_own_motion(healthy[:, k]),
                                       affected[:, k] - healthy[:, k], rcond=None)[0]
        change[:, k] = _own_motion(target[:, k]) @ coefficients
    return change


def change_by_stance_and_swing(healthy: np.ndarray, affected: np.ndarray,
                               target: np.ndarray, healthy_stance: np.ndarray,
                               target_stance: np.ndarray, /) -> np.ndarray:
    """The change (frames_B, k) of B's motion ``target`` (frames_B, k) where each DOF changes
    with its own motion as in A, and differently in the limb's stance and in its swing: as
    :func:`change_by_own_motion` (A' and A as ``affected`` and ``healthy``, (frames, k)), but
    the constant and the scale of A's curve fitted for A's stance and for A's swing
    (``healthy_stance`` (frames,), 1 in stance, 0 in swing, blended between) and played on B's
    stance and swing (``target_stance`` (frames_B,)); one lead for both.

    A paw kept planted, a hip's range cut through the stance or a swing shortened changes a
    limb by so many degrees through its stance and otherwise in its swing; B, walking with
    each paw down longer than A, gets the stance's change through its own longer stance. A
    DOF keeps the change of :func:`change_by_own_motion` unless the split leaves at most
    :data:`SPLIT_GAIN` of the squared residual that a single fit leaves on A: A's frames
    follow one another closely, and a split that explains little of them follows their noise.
    """
    change = np.empty(np.shape(target))
    for k in range(change.shape[1]):
        delta = affected[:, k] - healthy[:, k]
        fits = []
        for columns, played in ((_own_motion(healthy[:, k]), _own_motion(target[:, k])),
                                (_split(_own_motion(healthy[:, k]), healthy_stance),
                                 _split(_own_motion(target[:, k]), target_stance))):
            coefficients = np.linalg.lstsq(columns, delta, rcond=None)[0]
            fits.append((np.sum((columns @ coefficients - delta) ** 2), played @ coefficients))
        (single_residual, single), (residual, split) = fits
        change[:, k] = split if residual <= SPLIT_GAIN * single_residual else single
    return change


SPLIT_GAIN = 0.3  # share of the single fit's squared residual a stance/swing split must reach


def _split(own, stance):
    """Own-motion columns (frames, 3) (:func:`_own_motion`) as (frames, 5): the constant and
    the curve once weighted by ``stance`` (frames,) and once by the swing, one rate."""
    stance = stance[:, None]
    return np.hstack([own[:, :2] * stance, own[:, :2] * (1 - stance), own[:, 2:]])


def stance_weights(contact: np.ndarray, fps: float, times: np.ndarray | None = None
                   ) -> np.ndarray:
    """Stance weights (frames, 4), 1 in stance and 0 in swing, from paw contacts (frames, 4)
    (booleans or 0/1) blended over :data:`STANCE_BLEND` seconds at touchdown and lift-off, at
    fractional frames ``times`` (k,) (then (k, 4)) or at every frame."""
    contact = np.asarray(contact, dtype=np.float64)
    blended = np.clip(gaussian_smooth(contact, STANCE_BLEND * fps), 0.0, 1.0)
    if times is None:
        return blended
    frames = np.arange(contact.shape[0], dtype=np.float64)
    return np.column_stack([np.interp(times, frames, column) for column in blended.T])


STANCE_BLEND = 0.05  # s: a paw's stance blended in and out over this


def _own_motion(curve):
    """(frames, 3) columns of one DOF's curve (frames,): a constant, the curve about its mean
    and its rate of change per frame."""
    return np.column_stack([np.ones_like(curve), curve - curve.mean(), np.gradient(curve)])


# strides: the limbs' lag together beyond which the pose alignment did not match the two
# walks' limbs: 0.13 on the uncut real sessions (each limb 0.095 to 0.155), at most 0.01 on
# every other case (cut at strides, made-up, marker captures; each limb up to 0.04).
LIMB_LAG = 0.07
_LAGS = np.linspace(-0.5, 0.5, 201)  # strides: the lags :func:`_cycle_lag` tries
_CYCLE = np.linspace(0.0, 1.0, 200, endpoint=False)  # phases of a stride it compares


def _cycle_lag(source, target, phase):
    """The share of a stride (-0.5 to 0.5) by which the cycle of ``target`` (frames, k),
    each curve over its spread, best matches that of ``source`` (the same shape): ``source``
    at stride phase p looks like ``target`` at p + lag (``phase`` (frames,) of both)."""
    def cycle(values):
        spread = values.std(axis=0)
        spread = np.where(spread > _SPREAD_FLOOR, spread, 1.0)
        return _repeating(values / spread, phase)

    # the squared distance of the cycles over the phases compared, |W_lag t - W s|^2 with W
    # the harmonics at those phases, t and s the amplitudes, less |W s|^2 (the same for every
    # lag): products of the harmonics' 2 h x 2 h sums (:func:`_lagged_wave_products`), not
    # the cycles themselves (lags x phases x curves)
    target_amplitudes, source_amplitudes = cycle(target), cycle(source)
    squares, products = _lagged_wave_products()
    cost = (np.einsum("lab,ab->l", squares, target_amplitudes @ target_amplitudes.T)
            - 2 * np.einsum("lab,ab->l", products, target_amplitudes @ source_amplitudes.T))
    return float(_LAGS[int(np.argmin(cost))])


@functools.cache
def _lagged_wave_products():
    """For every lag :func:`_cycle_lag` tries, the stride's harmonics over a cycle at that
    lag (W_lag, (cycle phases, 2 * harmonics)) times themselves and times the harmonics at no
    lag: (W_lag^T W_lag, W_lag^T W_0), each (lags, 2 * harmonics, 2 * harmonics), made once."""
    phases = (_CYCLE[None, :] + _LAGS[:, None]).ravel()
    lagged = _stride_waves(phases, _HARMONICS).reshape(_LAGS.size, _CYCLE.size, -1)
    unlagged = _stride_waves(_CYCLE, _HARMONICS)
    return (np.einsum("lpa,lpb->lab", lagged, lagged),
            np.einsum("lpa,pb->lab", lagged, unlagged))


def _repeating(values, phase):
    """The amplitudes (2 * harmonics, k) of the first :data:`_HARMONICS` harmonics of the
    stride ``phase`` (frames,) in ``values`` (frames, k), fitted with a linear trend."""
    frames = np.arange(values.shape[0], dtype=np.float64)
    design = np.column_stack([np.ones_like(frames), frames, _stride_waves(phase, _HARMONICS)])
    return np.linalg.lstsq(design, values, rcond=None)[0][2:]


def _played_at(values, phase, at):
    """What to add to ``values`` (frames, k) so that what their harmonics of the stride
    ``phase`` (frames,) (:func:`_repeating`) held at each frame's phase comes at that frame's
    phase ``at`` (frames,) instead."""
    return (_stride_waves(at, _HARMONICS) - _stride_waves(phase, _HARMONICS)) \
        @ _repeating(values, phase)


def change_over_strides(spatial: Fit, motion: Motion, phase: np.ndarray, /) -> Fit:
    """``spatial`` with b(t) of every DOF but the root's travel kept as what changes slowly
    over strides and what repeats in every stride of ``motion`` (B; ``phase`` (frames,) its
    stride phase), each repeating harmonic shrunk by how much of it is stride-to-stride
    scatter (:func:`repeating_share`).

    A condition of a steady gait repeats in every stride; the movement of markers on the skin
    and the captures' noise do not (their frequencies are not locked to the stride), yet at 1
    and 2 Hz they lie inside the stride's band, where no smoothing of b(t) tells them apart.
    The change is a linear trend, the first :data:`_POSE_HARMONICS` harmonics of the stride
    phase and the rest smoothed over a quarter of a stride (weight a quarter of the stride's
    frames squared: over a whole stride it lost details of a clean capture's condition). Where
    fewer than two whole strides are given, ``spatial`` is returned as it is.
    """
    phase = np.asarray(phase, dtype=np.float64)
    if phase[-1] - phase[0] < 2:
        return spatial
    columns = np.setdiff1d(np.arange(spatial.b.shape[1]), _travel_columns(motion))
    b = spatial.b.copy()
    b[:, columns] = _over_strides(b[:, columns], phase, _POSE_HARMONICS, 0.25, shrink=True)
    return Fit(a=spatial.a, b=b, source_mean=spatial.source_mean)


def _travel_columns(motion):
    """The columns of the root's distance along and across the heading."""
    return [motion.index(f"{motion.root}.loc_{axis}") for axis in "xy"]


def _over_strides(values, phase, harmonics, smoothing, *, shrink):
    """(frames, k) curves as a linear trend, the first ``harmonics`` harmonics of the stride
    ``phase`` (frames,) (least squares; each shrunk by :func:`repeating_share` if ``shrink``)
    and the rest smoothed with weight (``smoothing`` strides in frames) squared."""
    stride_frames = (phase.size - 1) / (phase[-1] - phase[0])
    frames = np.arange(values.shape[0], dtype=np.float64)
    line = np.polynomial.polynomial.polyfit(frames, values, 1)
    trend = np.polynomial.polynomial.polyval(frames, line).T.reshape(values.shape)
    residual = values - trend
    waves = _stride_waves(phase, harmonics)
    coefficients = np.linalg.lstsq(waves, residual, rcond=None)[0]
    if shrink:
        coefficients = coefficients * np.tile(
            repeating_share(residual, phase, harmonics, coefficients), (2, 1))
    periodic = waves @ coefficients
    return trend + periodic + _smooth(residual - periodic, (smoothing * stride_frames) ** 2)


def repeating_share(values: np.ndarray, phase: np.ndarray, harmonics: int,
                    coefficients: np.ndarray, /) -> np.ndarray:
    """How much of each harmonic of the stride in ``values`` (frames, k) repeats in every
    stride, (harmonics, k) between 0 and 1.

    ``coefficients`` (2 * harmonics, k) are the cosines' and sines' amplitudes fitted over all
    of ``phase`` (frames,). Each whole stride (a unit of phase from the first frame's) is
    fitted on its own (a constant and the harmonics); the scatter of those fits about their
    mean, divided by the number of strides, is the power of the all-strides amplitude that
    chance alone gives. The share is 1 - that power over the amplitude's power (positive
    part): 1 for a harmonic the strides agree on, 0 for one that is mostly scatter.
    """
    per_stride = _per_stride_fits(values, phase, harmonics)  # (strides, 2 * harmonics, k)
    if len(per_stride) < 2:
        return np.ones((harmonics, values.shape[1]))
    chance = per_stride.var(axis=0, ddof=1) / len(per_stride)
    chance = chance[:harmonics] + chance[harmonics:]
    power = coefficients[:harmonics] ** 2 + coefficients[harmonics:] ** 2
    return np.clip(1.0 - chance / np.maximum(power, np.finfo(float).tiny), 0.0, 1.0)


def _per_stride_fits(values, phase, harmonics):
    """The harmonics' amplitudes (strides, 2 * harmonics, k) of each whole stride of
    ``phase`` (frames,) with more frames than unknowns, fitted to ``values`` (frames, k) by
    least squares with a constant, all strides in one batch: each stride's frames in rows of
    its own, padded with zero rows (which leave a least-squares fit as it is)."""
    strides = int(np.floor(phase[-1] - phase[0]))
    which = np.floor(phase - phase[0]).astype(int)
    members = np.flatnonzero((which >= 0) & (which < strides))
    members = members[np.argsort(which[members], kind="stable")]
    groups = which[members]
    counts = np.bincount(groups, minlength=strides)
    slots = np.arange(members.size) - (np.cumsum(counts) - counts)[groups]
    unknowns = 2 * harmonics + 1
    design = np.zeros((strides, counts.max(initial=0), unknowns))
    design[groups, slots, 0] = 1.0
    design[groups, slots, 1:] = _stride_waves(phase[members], harmonics)
    stacked = np.zeros(design.shape[:2] + values.shape[1:])
    stacked[groups, slots] = values[members]
    kept = counts > unknowns
    # lstsq's cut-off of small singular values, for each stride's own rows
    cutoff = np.finfo(float).eps * np.maximum(counts[kept], unknowns)
    return (np.linalg.pinv(design[kept], rcond=cutoff) @ stacked[kept])[:, 1:]


_HARMONICS = 4  # of the stride phase in A''s rhythm: features down to an eighth of a stride
_POSE_HARMONICS = 8  # of the stride phase in the poses' change: down to a sixteenth
_END_FRAMES = 0.05  # share of A's frames at each end left out of the rhythm's fit


def _stride_waves(phase, harmonics: int) -> np.ndarray:
    """Cosines and sines of the first ``harmonics`` harmonics of the stride phase,
    (frames, 2 * harmonics): the k-th as the first turned k times (complex products, a
    cosine and a sine per frame instead of per frame and harmonic)."""
    angle = 2 * np.pi * np.asarray(phase, dtype=np.float64).ravel()
    waves = np.empty((angle.size, harmonics), dtype=np.complex128)
    if harmonics:
        waves[:, 0] = np.cos(angle) + 1j * np.sin(angle)
    for k in range(1, harmonics):
        np.multiply(waves[:, k - 1], waves[:, 0], out=waves[:, k])
    return np.hstack([waves.real, waves.imag])


def stride_rhythm(healthy_phase: np.ndarray, affected_on_healthy: np.ndarray, /) -> tuple:
    """A''s timing on A as a steady change of stride duration and a rhythm of the stride.

    ``healthy_phase`` (frames_A,) is A's stride phase, ``affected_on_healthy`` (frames_A,)
    A''s frame at each of A's frames. A''s delay on A (frames) is fitted by least squares as
    ``(stretch - 1) * frame + rhythm(phase) + constant``, the rhythm a sum of the first four
    harmonics of the stride phase: what repeats in every stride. The frames at A's ends,
    where the alignment holds A' and A together by force, are left out. Returns ``stretch``
    (A''s stride duration over A's) and the rhythm, a function of the stride phase (A'
    frames, zero on average over a stride).
    """
    phase = np.asarray(healthy_phase, dtype=np.float64)
    frames = np.arange(phase.size, dtype=np.float64)
    harmonics = _HARMONICS if phase[-1] - phase[0] >= 2 else int(phase[-1] - phase[0] >= 1)

    def waves(at):
        return _stride_waves(at, harmonics)

    end = int(np.ceil(_END_FRAMES * phase.size))
    kept = slice(end, phase.size - end) if phase.size - 2 * end >= 4 * harmonics + 4 else \
        slice(None)
    design = np.column_stack([frames, np.ones_like(frames), waves(phase)])[kept]
    delay = (np.asarray(affected_on_healthy, dtype=np.float64) - frames)[kept]
    coefficients = np.linalg.lstsq(design, delay, rcond=None)[0]
    stretch, periodic = 1.0 + coefficients[0], coefficients[2:]
    return stretch, lambda at: waves(at) @ periodic


def phase_timing(healthy_phase: np.ndarray, target_phase: np.ndarray,
                 affected_on_healthy: np.ndarray, /, *, fps: tuple) -> tuple:
    """S_A->B and S_A'->B (seconds, (frames_B,) each) by stride phase, for :func:`retime`.

    ``healthy_phase`` (frames_A,) and ``target_phase`` (frames_B,) are A's and B's stride
    phases, ``affected_on_healthy`` (frames_A,) A''s frame at each of A's frames (the
    alignment of A' onto A), ``fps`` A's and B's frame rates (A' is at A's rate). A''s timing
    is taken as a steady stretch and a rhythm of the stride (:func:`stride_rhythm`). S_A->B
    is B's own clock; S_A'->B that clock stretched, plus the rhythm at each of B's frames'
    phase, in B's seconds (A's frames times the ratio of the two dogs' stride durations). The
    rhythm is known at whatever phase B starts and ends, and B' starts where B's first frame
    falls in it.

    Two dogs, or one dog at two speeds, walk the same stride with other poses at each phase,
    so an alignment by pose matches frames up to a tenth of a stride off the phase, and a
    condition that hurries one part of the stride would be carried to another part of B's.
    """
    healthy_phase = np.asarray(healthy_phase, dtype=np.float64)
    target_phase = np.asarray(target_phase, dtype=np.float64)
    stretch, rhythm = stride_rhythm(healthy_phase, affected_on_healthy)
    # B's stride over A's in frames, both the mean over the motion
    b_frames_per_a = ((target_phase.size - 1) / (target_phase[-1] - target_phase[0])
                      / ((healthy_phase.size - 1) / (healthy_phase[-1] - healthy_phase[0])))
    clock = np.arange(target_phase.size, dtype=np.float64)
    affected = stretch * clock + b_frames_per_a * rhythm(target_phase)
    return clock / fps[1], affected / fps[1]


def retime(healthy_time: np.ndarray, affected_time: np.ndarray, /, *, fps: float,
           weights: Weights = Weights(), max_slope: int = 2) -> np.ndarray:
    """Timing as a DOF (thesis eq. 8, 9): B's frames expressed in B' frames, shape (frames,).

    ``healthy_time`` and ``affected_time`` are S_A->B and S_A'->B: for each of B's frames, the
    time in seconds of the corresponding frame of A and of A'. The fit of the second on the
    first is applied to B's own clock; the curve starts where B's first frame falls in B' time
    (B' frame 0 is at time 0), is strictly increasing and its slope stays within
    [1 / max_slope, max_slope].
    """
    clock = np.arange(healthy_time.shape[0]) / fps
    timing_fit = fit(healthy_time[:, None], affected_time[:, None], weights=weights, fps=fps)
    b_prime_time = timing_fit.apply(clock[:, None])[:, 0] * fps
    return timewarp.limit_slope(b_prime_time, max_slope)
