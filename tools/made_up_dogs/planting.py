"""Made-up dogs that plant their paws: each paw tip held still through its stance.

A condition changes joint curves (:mod:`synthetic`), and noise moves every joint; either makes
the paws of a made-up dog slide, which a real dog's paws do not. :func:`plant_paws` holds each
paw tip, through each of its stances (found by :func:`footfalls.find_footfalls`), where it was
in the middle of the stance, at the floor's height, blending in and out over a few frames. The
hip and stifle (shoulder and elbow) are turned by two-link inverse kinematics, keeping the
knee's (elbow's) bending plane, the hock's (carpus's) and the paw's world orientation, so what
the condition did to the distal joints and to the trunk stays as it was.
"""

import numpy as np
from scipy.spatial.transform import Rotation

from gait_analogy import skeleton as sk
from gait_analogy.gait.footfalls import find_footfalls, paw_tips
from gait_analogy.gait.paws import PAW_LABELS
from gait_analogy.motion import Motion

_LIMBS = {  # paw label: (upper, lower, distal, paw) joints of the canine skeleton
    "LH": ("thigh_L", "shin_L", "hock_L", "rear_paw_L"),
    "LF": ("upper_arm_L", "forearm_L", "metacarpus_L", "front_paw_L"),
    "RH": ("thigh_R", "shin_R", "hock_R", "rear_paw_R"),
    "RF": ("upper_arm_R", "forearm_R", "metacarpus_R", "front_paw_R"),
}
_BLEND_S = 0.06  # the hold eases in before and out after each stance over this long (s)


def plant_paws(skeleton: sk.Skeleton, motion: Motion) -> Motion:
    """The motion of the canine ``skeleton`` with every paw tip still through its stances.

    The floor is the lowest paw's median height over its stances. Where a leg cannot reach its
    held tip, the chain is stretched as far as it goes (the tip stays above the target).
    """
    positions, rotations = sk.forward_kinematics(skeleton, motion)
    tips = paw_tips(skeleton, motion)
    footfalls = find_footfalls(tips, motion.fps)
    floor = min(float(np.median(tips[footfalls.contact[:, p], p, 2]))
                for p in range(4) if footfalls.contact[:, p].any())
    values = motion.values.copy()
    blend = max(1, int(round(_BLEND_S * motion.fps)))
    for p, label in enumerate(PAW_LABELS):
        target, weight = _held(tips[:, p], footfalls.stances(label), floor, blend)
        if not weight.any():
            continue
        upper, lower, distal, paw = (skeleton.index(j) for j in _LIMBS[label])
        hip, knee = positions[:, upper], positions[:, lower]
        hock = positions[:, distal]
        goal = tips[:, p] + weight[:, None] * (target - tips[:, p])
        new_hock = hock + goal - tips[:, p]  # the distal segment and paw keep their pose
        l1 = np.linalg.norm(skeleton.offsets[lower])
        l2 = np.linalg.norm(skeleton.offsets[distal])
        new_knee = _knee(hip, new_hock, knee, l1, l2)
        parent = rotations[skeleton.parents[upper]]
        upper_world = _turned(rotations[upper], knee - hip, new_knee - hip)
        lower_world = _turned(rotations[lower], hock - knee, new_hock - new_knee)
        for joint, world, above in ((upper, upper_world, parent),
                                    (lower, lower_world, upper_world),
                                    (distal, rotations[distal], lower_world)):
            columns = [motion.index(f"{skeleton.joints[joint]}.rot_{a}") for a in "xyz"]
            values[:, columns] = sk.euler_from_rotations(above.inv() * world)
    return motion.with_values(values)


def _held(tip, stances, floor, blend):
    """The held tip (frames, 3) and the hold's weight (frames,) 0..1 for one paw."""
    frames = tip.shape[0]
    target = tip.copy()
    weight = np.zeros(frames)
    for start, stop in stances:
        middle = (start + stop - 1) // 2
        spot = np.array([tip[middle, 0], tip[middle, 1], floor])
        lo, hi = max(start - blend, 0), min(stop + blend, frames)
        ramp = np.ones(hi - lo)
        frame = np.arange(lo, hi)
        ramp[frame < start] = (frame[frame < start] - (start - blend - 1)) / (blend + 1)
        ramp[frame >= stop] = (stop + blend - frame[frame >= stop]) / (blend + 1)
        ramp = ramp * ramp * (3 - 2 * ramp)
        take = ramp > weight[lo:hi]
        weight[lo:hi][take] = ramp[take]
        target[lo:hi][take] = spot
    return target, weight


def _knee(hip, hock, knee, l1, l2):
    """The middle joint (frames, 3) of the chain hip-knee-hock with links l1, l2, in the plane
    of the hip, the target hock and the current knee (bending the same way)."""
    line = hock - hip
    distance = np.linalg.norm(line, axis=1)
    reach = np.clip(distance, abs(l1 - l2) * 1.001, (l1 + l2) * 0.999)
    axis = line / distance[:, None]
    along = (l1**2 - l2**2 + reach**2) / (2 * reach)
    across = np.sqrt(np.maximum(l1**2 - along**2, 0.0))
    bend = (knee - hip) - np.sum((knee - hip) * axis, axis=1, keepdims=True) * axis
    bend /= np.maximum(np.linalg.norm(bend, axis=1, keepdims=True), 1e-12)
    return hip + axis * along[:, None] + bend * across[:, None]


def _turned(world, old, new):
    """``world`` rotations turned by the shortest rotation taking direction ``old`` to ``new``
    (both (frames, 3))."""
    a = old / np.linalg.norm(old, axis=1, keepdims=True)
    b = new / np.linalg.norm(new, axis=1, keepdims=True)
    axis = np.cross(a, b)
    sine = np.linalg.norm(axis, axis=1)
    angle = np.arctan2(sine, np.sum(a * b, axis=1))
    axis = np.where(sine[:, None] > 1e-12, axis / np.maximum(sine[:, None], 1e-12), 0.0)
    return Rotation.from_rotvec(axis * angle[:, None]) * world
