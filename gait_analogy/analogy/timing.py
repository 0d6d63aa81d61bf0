"""Timing as a DOF (thesis eq. 8 to 10): B''s frames in B' time, from A''s rhythm on A.

The alignment curves S_A->B and S_A'->B (source times, in seconds, on B's frames) are fitted
as one more DOF and the fit applied to B's own clock, S_B->B(t) = t. The result, B's frames
expressed in B' time, is made strictly increasing within the slope limit, inverted, and used
to resample B'~: B' then has A''s rhythm relative to A.
"""

import numpy as np

from . import timewarp
from .fit import DEFAULT_WEIGHTS, Weights, fit
from .stride_harmonics import HARMONICS, stride_waves

_END_FRAMES = 0.05  # share of A's frames at each end left out of the rhythm's fit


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
    harmonics = HARMONICS if phase[-1] - phase[0] >= 2 else int(phase[-1] - phase[0] >= 1)

    def waves(at):
        return stride_waves(at, harmonics)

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
           weights: Weights = DEFAULT_WEIGHTS, max_slope: int = 2) -> np.ndarray:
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
