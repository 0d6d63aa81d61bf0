"""Harmonics of the stride phase: what repeats in every stride of a curve, and that played
at another phase.

Takes a stride phase (frames,) (counted in strides, :mod:`gait.stride_phase`) and curves
(frames, k); gives the cosines and sines of its first harmonics, their amplitudes fitted with
a linear trend, and what moves them from one phase to another.
"""

import numpy as np

HARMONICS = 4  # of the stride phase in A''s rhythm: features down to an eighth of a stride


def stride_waves(phase, harmonics: int) -> np.ndarray:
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


def repeating(values, phase):
    """The amplitudes (2 * harmonics, k) of the first :data:`HARMONICS` harmonics of the
    stride ``phase`` (frames,) in ``values`` (frames, k), fitted with a linear trend."""
    frames = np.arange(values.shape[0], dtype=np.float64)
    design = np.column_stack([np.ones_like(frames), frames, stride_waves(phase, HARMONICS)])
    return np.linalg.lstsq(design, values, rcond=None)[0][2:]


def played_at(values, phase, at):
    """What to add to ``values`` (frames, k) so that what their harmonics of the stride
    ``phase`` (frames,) (:func:`repeating`) held at each frame's phase comes at that frame's
    phase ``at`` (frames,) instead."""
    return (stride_waves(at, HARMONICS) - stride_waves(phase, HARMONICS)) \
        @ repeating(values, phase)
