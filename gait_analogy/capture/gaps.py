"""Marker gaps: short ones filled, long ones kept as gaps and reported; low-pass filtering.

A gap is a run of frames where a marker is not seen (NaN). Gaps inside the trial up to
``max_gap`` frames are filled with a cubic spline through the marker's seen frames
(Woltring 1985, "On optimal smoothing and derivative estimation from noisy displacement data
in biomechanics", Human Movement Science 4:229-245, fills short gaps the same way); longer
ones and those at the start or end of the trial stay NaN, so a missing marker never turns
into a position at the origin.
"""

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.signal import butter, filtfilt

from ..runs import runs


@dataclass(frozen=True)
class Gap:
    """A run of missing frames of one marker: ``start`` (0-based) and ``length`` (frames)."""

    marker: str
    start: int
    length: int


def fill_gaps(markers: dict, max_gap: int) -> tuple:
    """Fill short interior gaps of each marker (frames, 3).

    Returns ``(filled, gaps_filled, gaps_left)``: the markers with short gaps filled (new
    arrays), and the :class:`Gap` lists of what was filled and what is still missing. A marker
    seen on fewer than 4 frames is left as it is.
    """
    filled, done, left = {}, [], []
    for name, points in markers.items():
        points = np.array(points, dtype=np.float64)
        missing = ~np.isfinite(points).all(axis=1)
        seen = np.flatnonzero(~missing)
        short = []
        for start, stop in runs(missing):
            interior = start > 0 and stop < len(points)
            if interior and stop - start <= max_gap and len(seen) >= 4:
                short.append(Gap(name, start, stop - start))
            else:
                left.append(Gap(name, start, stop - start))
        if short:
            frames = np.concatenate([np.arange(g.start, g.start + g.length) for g in short])
            points[frames] = CubicSpline(seen, points[seen], axis=0)(frames)
            done += short
        filled[name] = points
    return filled, done, left


def lowpass(points: np.ndarray, rate: float, cutoff: float) -> np.ndarray:
    """Zero-lag 4th-order Butterworth low-pass (Winter, Biomechanics and Motor Control of
    Human Movement, ch. 2) of (frames, 3) positions, run by run between gaps.

    Runs too short for the filter (under 16 frames) are left unfiltered; a cutoff at or above
    the Nyquist frequency returns the data unchanged.
    """
    if cutoff >= rate / 2:
        return points.copy()
    b, a = butter(2, cutoff / (rate / 2))  # 2nd order run twice (filtfilt): 4th order
    out = points.copy()
    missing = ~np.isfinite(points).all(axis=1)
    for start, stop in runs(~missing):
        if stop - start >= 16:
            out[start:stop] = filtfilt(b, a, points[start:stop], axis=0)
    return out
