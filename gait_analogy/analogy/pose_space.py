"""Pose space: joint rotations as rotation vectors about a subject's mean pose, in body axes.

The analogy fits and aligns curves that must not depend on how a capture was written: the
rest pose of the rig (bones along +X or along +Y), the file's Euler order, or which way the
dog walked. A motion in analysis space (:func:`motion.to_analysis_space`: the root's heading
and travel taken out) carries each joint's rotation R_j relative to its parent as Euler
angles; here each becomes

    v_j(t) = W_j log(Rm_j^-1 R_j(t))        (degrees, shape (frames, 3))

with Rm_j the subject's mean rotation of joint j (the chordal mean over frames), W_j the
joint's mean orientation in the body's frame (forward +X, left +Y, up +Z, by forward
kinematics over the hierarchy), and log the rotation vector (the exponential map). The three
components are turns about the body's forward, left and up axes at the joint: ``rot_y`` of a
limb joint is its flexion. A constant change of a joint's rest frame C_j changes R_j to
C_p^-1 R_j C_j, Rm_j and W_j with it, and leaves v_j as it was. The rotation vector is kept
continuous across frames where the deviation passes half a turn.

The root's travel (forward and leftward speed in analysis space) becomes the distance from
the first frame along and across the heading: a distance, so that capture noise in the speed
does not pile up into a drift when B' is integrated back, and so that a condition that keeps
the dog's path while it slows down changes the timing, not the path. B''s distance is taken
from its start again after the fit (about B's mean, a change of scale would move the start).

Both motions of one subject (A and A') use one :class:`Reference`, made from A, so that what
the condition changed shows as a change of v; B has its own.
"""

from dataclasses import dataclass

import numpy as np

from .. import quaternions
from .. import skeleton as sk
from ..motion import Motion


@dataclass(frozen=True)
class Reference:
    """A subject's mean pose: per joint the mean rotation and the mean body-frame orientation."""

    joints: tuple
    mean: dict  # joint -> unit quaternion (4,), scalar last
    body: dict  # joint -> unit quaternion (4,), scalar last


def joints_of(motion: Motion) -> tuple:
    """The joints with rotation channels, in the order of the motion's DOFs."""
    return tuple(dict.fromkeys(n.rsplit(".", 1)[0] for n in motion.dof_names
                               if n.endswith(".rot_x")))


def _quaternions(motion: Motion, joint: str) -> np.ndarray:
    """The joint's rotations (frames, 4) from its Euler DOFs."""
    return sk.quaternions_from_euler(
        motion.values[:, [motion.index(f"{joint}.rot_{axis}") for axis in "xyz"]])


def _world(motion: Motion, local: dict) -> dict:
    """World (body-frame) rotations (frames, 4) per joint by forward kinematics over
    ``joint_parents`` from the local ones, ``local`` (joint -> (frames, 4)).

    A joint without a known parent is taken as hanging from the world.
    """
    parents = dict(motion.joint_parents)
    world = {}

    def of(joint):
        if joint not in world:
            parent = parents.get(joint)
            world[joint] = (local[joint] if parent not in local
                            else quaternions.product(of(parent), local[joint]))
        return world[joint]

    for joint in local:
        of(joint)
    return world


def reference(motion: Motion) -> Reference:
    """The mean pose of ``motion`` (in analysis space)."""
    return _reference(motion, {joint: _quaternions(motion, joint) for joint in joints_of(motion)})


def _reference(motion, local):
    """:func:`reference` from the joints' rotations, ``local`` (joint -> (frames, 4))."""
    world = _world(motion, local)
    return Reference(joints=tuple(local),
                     mean={j: quaternions.mean(local[j]) for j in local},
                     body={j: quaternions.mean(world[j]) for j in local})


def to_own_pose_space(motion: Motion) -> tuple:
    """(``motion`` in pose space about its own mean pose, that :class:`Reference`): as
    :func:`reference` then :func:`to_pose_space`, the joints' rotations converted once."""
    local = {joint: _quaternions(motion, joint) for joint in joints_of(motion)}
    ref = _reference(motion, local)
    return _to_pose_space(motion, ref, local), ref


def _travel_columns(motion: Motion) -> list:
    return [motion.index(f"{motion.root}.loc_{axis}") for axis in "xy"]


def to_pose_space(motion: Motion, ref: Reference) -> Motion:
    """Rotation DOFs as rotation vectors (degrees) about ``ref``'s mean pose, in body axes,
    and the root's travel as the distance from the first frame."""
    return _to_pose_space(motion, ref, {})


def _to_pose_space(motion, ref, local):
    """:func:`to_pose_space`, with the joints' rotations where ``local`` (joint -> (frames,
    4)) has them."""
    values = motion.values.copy()
    travel = _travel_columns(motion)
    values[:, travel] = _distance(values[:, travel], motion.fps)
    for joint in ref.joints:
        rotations = local[joint] if joint in local else _quaternions(motion, joint)
        deviation = quaternions.product(quaternions.inverse(ref.mean[joint]), rotations)
        vector = _continuous(quaternions.rotation_vectors(deviation))
        columns = [motion.index(f"{joint}.rot_{axis}") for axis in "xyz"]
        values[:, columns] = np.degrees(quaternions.rotate(ref.body[joint], vector))
    return motion.with_values(values)


def from_pose_space(motion: Motion, ref: Reference) -> Motion:
    """Euler rotation DOFs again from pose space about ``ref`` (undoes :func:`to_pose_space`)."""
    values = motion.values.copy()
    travel = _travel_columns(motion)
    distance = values[:, travel] - values[:1, travel]  # from the start, like the timing
    values[:, travel] = _speed(distance, motion.fps)
    for joint in ref.joints:
        columns = [motion.index(f"{joint}.rot_{axis}") for axis in "xyz"]
        vector = quaternions.rotate(quaternions.inverse(ref.body[joint]),
                                    np.radians(values[:, columns]))
        values[:, columns] = sk.euler_from_quaternions(quaternions.product(
            ref.mean[joint], quaternions.from_rotation_vectors(vector)))
    return motion.with_values(values)


def distance_at(values: np.ndarray, motion: Motion, time: float) -> np.ndarray:
    """How far (2,: along and across the heading) the root of pose-space curves ``values``
    (frames, dofs; DOFs as ``motion``'s) has travelled from their first frame at the
    fractional frame ``time``."""
    travel = values[:, _travel_columns(motion)]
    return np.array([np.interp(time, np.arange(travel.shape[0]), column) - column[0]
                     for column in travel.T])


_STANDING = 0.05  # subject sizes per second: the least mean speed the speed is taken against
SPEED_WEIGHT = 50.0  # degrees that the subject's mean speed weighs in pose distances
HEIGHT_WEIGHT = 100.0  # degrees that one subject size of the root's height weighs


def features(motion: Motion) -> np.ndarray:
    """Curves (frames, features) for pose distances of a motion in pose space.

    Rotation vectors in degrees; the root's height in subject sizes, one size weighing like
    100 degrees (one centimetre of a Labrador like one degree); its forward and leftward speed
    relative to its mean forward speed, the mean speed weighing like 50 degrees. The distance
    travelled is left out: it only grows, and would tie the alignment to the clock.
    """
    values = motion.values * np.where(motion.rotation_mask(), 1.0, 0.0)
    travel = _travel_columns(motion)
    speed = _speed(motion.values[:, travel], motion.fps)
    mean = max(float(np.mean(np.abs(speed[:, 0]))), _STANDING * motion.size)
    values[:, travel] = speed / mean * SPEED_WEIGHT
    height = motion.index(f"{motion.root}.loc_z")
    values[:, height] = motion.values[:, height] * HEIGHT_WEIGHT / motion.size
    return values


def matched_spreads(source: np.ndarray, target: np.ndarray) -> tuple:
    """Features (frames, features) of two subjects, each column about its subject's mean and
    brought to the two subjects' mean spread (RMS): the same shapes, amplitude set aside.

    Two dogs, or one dog walking slower, swing a joint through ranges of different size; an
    alignment on the features as they are lingers where the larger swing peaks and hurries
    elsewhere, off the gait phase. Scaled like this, the frames of A and B that correspond
    are those at the same point of each curve's own swing. Each column keeps the weight of
    its mean spread, so the large limb motions still set the phase.
    """
    source_centred = source - source.mean(axis=0)
    target_centred = target - target.mean(axis=0)
    source_spread = np.sqrt(np.mean(source_centred ** 2, axis=0))
    target_spread = np.sqrt(np.mean(target_centred ** 2, axis=0))
    spread = 0.5 * (source_spread + target_spread)
    floor = _SPREAD_FLOOR * max(float(spread.max(initial=0.0)), 1e-12)
    return (source_centred * (spread / np.maximum(source_spread, floor)),
            target_centred * (spread / np.maximum(target_spread, floor)))


_SPREAD_FLOOR = 1e-6  # of the largest column's spread: a column that does not move


def _distance(speed, fps):
    """Distance from the first frame (frames, 2) of per-frame forward-step speeds (frames, 2)."""
    return np.vstack([np.zeros((1, 2)), np.cumsum(speed[:-1] / fps, axis=0)])


def _speed(distance, fps):
    """Per-frame speeds again from distances (undoes :func:`_distance`; the last step
    repeated)."""
    steps = np.diff(distance, axis=0) * fps
    return np.vstack([steps, steps[-1:]])


def _continuous(vectors: np.ndarray) -> np.ndarray:
    """Rotation vectors (frames, 3) without the jump where a rotation passes half a turn.

    v and v (1 - 2 pi / |v|) are the same rotation; each frame takes the one nearest the
    previous frame's.
    """
    out = vectors.copy()
    x, y, z = np.diff(vectors, axis=0).T
    if not np.any(np.sqrt(x * x + y * y + z * z) > np.pi / 2):
        return out
    angle = np.linalg.norm(vectors, axis=1)
    axis = vectors / np.maximum(angle, 1e-12)[:, None]
    for i in range(1, len(out)):
        base = out[i - 1]
        candidates = axis[i][None, :] * (angle[i] + 2 * np.pi * np.arange(-2, 3))[:, None]
        out[i] = candidates[np.argmin(np.sum((candidates - base) ** 2, axis=1))]
    return out
