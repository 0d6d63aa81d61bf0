"""Left-right symmetry of a gait: symmetry indices of the paw pairs and of the joints, and the
vertical movement asymmetry of head and pelvis within each stride.

A symmetry index compares a left and a right value: ``SI = 100 (L - R) / ((L + R) / 2)``
percent, 0 for a symmetric gait, positive where the left value is larger. Pairs are the hind
paws (LH, RH) and the fore paws (LF, RF).

The vertical movement asymmetry is measured as in lameness studies: head and pelvis go up and
down twice per stride of a symmetric gait, once per stance of each paw of a pair. Each stride
of the left paw (touchdown to touchdown) is split at the right paw's touchdown; the height,
less the line between its values at the stride's two ends (the drift of a sloping floor or a
rising dog), has a minimum and a maximum in each half. MinDiff is
the left half's minimum minus the right half's, MaxDiff the same for the maxima (millimetres):
a positive MinDiff means the body drops less while the left paw starts its stance, the sign of
a lameness on the left.
"""

import numpy as np

from .footfalls import Footfalls
from .paws import PAW_LABELS

PAIRS = {"hind": ("LH", "RH"), "fore": ("LF", "RF")}


def symmetry_index(left, right):
    """``100 (left - right) / ((left + right) / 2)`` percent; None if a value is missing or
    both are 0."""
    if left is None or right is None or not np.isfinite(left) or not np.isfinite(right):
        return None
    mean = 0.5 * (left + right)
    return None if mean == 0 else float(100.0 * (left - right) / mean)


def stance_times(footfalls: Footfalls, paw: str) -> np.ndarray:
    """Durations (s) of the paw's stances that begin and end inside the motion."""
    return np.array([(stop - start) / footfalls.fps for start, stop in footfalls.stances(paw)
                     if start > 0 and stop < footfalls.frames])


def _next_after(times, frame):
    later = times[times > frame]
    return int(later[0]) if later.size else None


def steps(footfalls: Footfalls, paw: str, other: str) -> list:
    """``(other's touchdown, paw's next touchdown)`` frame pairs: the steps that end on ``paw``,
    each taken before ``other`` lands again."""
    mine, theirs = footfalls.touchdowns(paw), footfalls.touchdowns(other)
    found = []
    for start in theirs:
        end = _next_after(mine, start)
        again = _next_after(theirs, start)
        if end is not None and (again is None or end <= again):
            found.append((int(start), end))
    return found


def _mean(values):
    values = np.asarray(values, dtype=np.float64)
    return float(values.mean()) if values.size else None


def pair_symmetry(footfalls: Footfalls, paw_tips: np.ndarray, axis: np.ndarray) -> dict:
    """Stance time, step time and step length of each pair, left, right and their SI.

    ``paw_tips`` (frames, 4, 3) metres, LH, LF, RH, RF; ``axis`` (frames, 3) the unit
    horizontal direction of travel per frame (see :func:`landmarks.body_axis`). A step's time
    runs from the other paw's touchdown to this paw's next; its length is the distance along the
    direction of travel between the two paws' positions at those touchdowns.
    """
    tips = np.asarray(paw_tips, dtype=np.float64)
    result = {}
    for pair, (left, right) in PAIRS.items():
        entry = {}
        stance = {side: _mean(stance_times(footfalls, paw))
                  for side, paw in (("left", left), ("right", right))}
        times, lengths = {}, {}
        for side, paw, other in (("left", left, right), ("right", right, left)):
            found = steps(footfalls, paw, other)
            p, o = PAW_LABELS.index(paw), PAW_LABELS.index(other)
            times[side] = _mean([(end - start) / footfalls.fps for start, end in found])
            lengths[side] = _mean([float((tips[end, p] - tips[start, o]) @ axis[end])
                                   for start, end in found])
        for key, values in (("stance_time_s", stance), ("step_time_s", times),
                            ("step_length_m", lengths)):
            entry[key] = {**values,
                          "symmetry_index_percent": symmetry_index(values["left"],
                                                                   values["right"])}
        result[pair] = entry
    return result


def range_of_motion_symmetry(cycle_summary: dict) -> dict:
    """``{joint: {"left_deg", "right_deg", "symmetry_index_percent"}}`` from the ranges of
    :func:`joint_angles.gait_cycle_summary` (keys ``hip_L``, ``hip_R``, ...)."""
    joints = dict.fromkeys(name.rsplit("_", 1)[0] for name in cycle_summary)
    result = {}
    for joint in joints:
        left = cycle_summary.get(f"{joint}_L", {}).get("range_deg")
        right = cycle_summary.get(f"{joint}_R", {}).get("range_deg")
        result[joint] = {"left_deg": left, "right_deg": right,
                         "symmetry_index_percent": symmetry_index(left, right)}
    return result


def vertical_asymmetry(height: np.ndarray, footfalls: Footfalls, left: str,
                       right: str) -> dict:
    """MinDiff and MaxDiff (mm) of a height curve (frames,) in metres, per stride of ``left``
    split at ``right``'s touchdown, and their means: ``{"strides", "min_diff_mm",
    "max_diff_mm", "per_stride": [{"start_frame", "min_diff_mm", "max_diff_mm"}, ...]}``."""
    height = np.asarray(height, dtype=np.float64)
    lefts, rights = footfalls.touchdowns(left), footfalls.touchdowns(right)
    per_stride = []
    for start, stop in zip(lefts[:-1], lefts[1:], strict=True):
        middle = rights[(rights > start + 1) & (rights < stop - 1)]
        if middle.size != 1:
            continue
        frames = np.arange(start, stop + 1)
        z = height[frames]
        z = z - np.interp(frames, (start, stop), (z[0], z[-1]))  # the stride's drift
        split = int(middle[0]) - start
        first, second = z[:split], z[split:]
        per_stride.append({
            "start_frame": int(start),
            "min_diff_mm": 1000.0 * float(first.min() - second.min()),
            "max_diff_mm": 1000.0 * float(first.max() - second.max()),
        })
    return {
        "strides": len(per_stride),
        "min_diff_mm": _mean([s["min_diff_mm"] for s in per_stride]),
        "max_diff_mm": _mean([s["max_diff_mm"] for s in per_stride]),
        "per_stride": per_stride,
    }


def gait_symmetry(footfalls: Footfalls, paw_tips: np.ndarray, axis: np.ndarray,
                  cycle_summary: dict, *, head: np.ndarray, pelvis: np.ndarray,
                  symmetric: bool) -> dict:
    """The symmetry of one motion: ``{"pairs": pair_symmetry, "range_of_motion":
    range_of_motion_symmetry, "vertical": {"head": ..., "pelvis": ...} or None}``.

    ``head`` and ``pelvis`` are (frames, 3) positions in metres (see
    :func:`landmarks.head_and_pelvis`); the head is split by the fore paws' strides, the pelvis
    by the hind paws'. ``vertical`` is None for an asymmetric gait (a gallop or a bound), whose
    head and pelvis do not move twice per stride.
    """
    vertical = None
    if symmetric:
        vertical = {
            "head": vertical_asymmetry(np.asarray(head)[:, 2], footfalls, *PAIRS["fore"]),
            "pelvis": vertical_asymmetry(np.asarray(pelvis)[:, 2], footfalls, *PAIRS["hind"]),
        }
    return {
        "pairs": pair_symmetry(footfalls, paw_tips, axis),
        "range_of_motion": range_of_motion_symmetry(cycle_summary),
        "vertical": vertical,
    }
