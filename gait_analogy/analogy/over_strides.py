"""The change A to A' kept as what changes over strides and what repeats in every stride.

Takes a :class:`fit.Fit` on B's frames, B (:class:`~gait_analogy.motion.Motion`, pose space)
and B's stride phase; gives the fit with b(t) as a linear trend, the stride's harmonics (each
shrunk by how much of it is stride-to-stride scatter) and the rest smoothed.
"""

import numpy as np

from ..motion import Motion
from .fit import Fit, smooth
from .stride_harmonics import HARMONICS, stride_waves


def travel_over_strides(spatial: Fit, motion: Motion, phase: np.ndarray, /) -> Fit:
    """``spatial`` with b(t) of the root's travel (its distance along and across the heading)
    kept as what changes over strides and what repeats in every stride of ``motion`` (B;
    ``phase`` (frames,) its stride phase), the rest smoothed over a stride.

    A' is compared with A at the frames its alignment gives, a few tenths of a frame off and
    not the same in every stride, and at a trot that is a centimetre of travel. The change of
    the distance is taken as a linear trend (a steady change of speed), the first four
    harmonics of the stride phase (a lurch in every stride, fitted by least squares) and the
    remainder smoothed with weight the stride's frames squared (:func:`fit.fit`'s smoothing, in
    frames).
    """
    phase = np.asarray(phase, dtype=np.float64)
    if not phase[-1] - phase[0] > 0:
        return spatial
    columns = _travel_columns(motion)
    b = spatial.b.copy()
    b[:, columns] = _over_strides(b[:, columns], phase, HARMONICS, 1.0, shrink=False)
    return Fit(a=spatial.a, b=b, source_mean=spatial.source_mean)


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
    waves = stride_waves(phase, harmonics)
    coefficients = np.linalg.lstsq(waves, residual, rcond=None)[0]
    if shrink:
        coefficients = coefficients * np.tile(
            repeating_share(residual, phase, harmonics, coefficients), (2, 1))
    periodic = waves @ coefficients
    return trend + periodic + smooth(residual - periodic, (smoothing * stride_frames) ** 2)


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
    design[groups, slots, 1:] = stride_waves(phase[members], harmonics)
    stacked = np.zeros(design.shape[:2] + values.shape[1:])
    stacked[groups, slots] = values[members]
    kept = counts > unknowns
    # lstsq's cut-off of small singular values, for each stride's own rows
    cutoff = np.finfo(float).eps * np.maximum(counts[kept], unknowns)
    return (np.linalg.pinv(design[kept], rcond=cutoff) @ stacked[kept])[:, 1:]


_POSE_HARMONICS = 8  # of the stride phase in the poses' change: down to a sixteenth
