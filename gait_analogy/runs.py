"""Runs of frames: where a boolean (frames,) array holds True, as start and stop frames.

The one run finder of the core: marker gaps and the stretches between them, stances and
swings, a paw's frames away from its plant.
"""

import numpy as np


def run_bounds(mask: np.ndarray, /) -> tuple:
    """``(starts, stops)``: (runs,) int arrays of the first frame and one past the last frame
    of each run of True in the boolean (frames,) array ``mask``, in frame order.

    >>> run_bounds(np.array([True, True, False, True]))
    (array([0, 3]), array([2, 4]))
    """
    padded = np.concatenate(([False], np.asarray(mask, dtype=bool), [False])).view(np.int8)
    edges = np.flatnonzero(np.diff(padded))
    return edges[::2], edges[1::2]


def runs(mask: np.ndarray, /) -> list:
    """The runs of True in the boolean (frames,) array ``mask`` as ``(start, stop)`` frames
    (Python ints; ``stop`` one past the run's last frame), in frame order.

    >>> runs(np.array([False, True, True, False, True]))
    [(1, 3), (4, 5)]
    """
    starts, stops = run_bounds(mask)
    return list(zip(starts.tolist(), stops.tolist(), strict=True))
