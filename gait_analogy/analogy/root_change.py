"""The root's rotation change carried onto B: as a turn in the body's axes of travel, and
at B's phase of the stride.

Takes a :class:`fit.Fit` on B's frames, B (pose space), A and A' at B's frames and the stride
phases; gives the fit with the root's b(t) so made, and B's values with the turn played.
"""

import numpy as np

from ..motion import Motion, root_rotation_columns
from . import body_turns
from .fit import Fit
from .stride_harmonics import played_at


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
    b[:, columns] += played_at(b[:, columns], healthy_phase, phase)
    return Fit(a=spatial.a, b=b, source_mean=spatial.source_mean)


def root_change_in_body_axes(spatial: Fit, motion: Motion, healthy: np.ndarray,
                             affected: np.ndarray, healthy_yaw: np.ndarray, /) -> Fit:
    """``spatial`` with the root's rotation change as a turn in the body's axes
    (:mod:`body_turns`) where the fit carries it as a change, not a scale (a = 1 in the
    root's three rotation DOFs): b(t) there the turn from A to A' at B's frames in A's axes
    of travel. ``healthy`` and ``affected`` (frames_B, dofs) are A and A' at B's frames,
    ``healthy_yaw`` (frames_B,) A's direction of travel there (:func:`body_turns.travel_yaw`);
    ``motion`` (B) names the columns. Play it with :func:`root_turned_in_body_axes`.

    Where a scale of the root's rotation explains A''s change (:data:`transfer.SCALE_SHARE`; the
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
