"""The root's change as a turn in the body's axes: forward along the travel, left, up.

In pose space (:mod:`pose_space`) the root's rotation is ``v = log(R Rm^-1)``: its deviation
from the subject's mean, as a rotation vector in the axes of the motion's heading. A change of
posture such as a trunk pitched nose-down or rolled with the stride is a turn T of the root
about the body's own left or forward axis, ``R' = T R``, and those axes follow the direction
the dog travels at each moment. Fitted on ``v`` as it is, A''s change from A is mixed between
the axes wherever A's travel turns off its heading (the real walk A: 18 degrees RMS, up to 41)
and wherever its root is far from its mean pose (``log(T X) - log(X)`` is T turned by about
half of X); played on B's own ``v`` it mixes again by B's. Here A''s change is taken as the
turn ``R_A' R_A^-1`` seen in A's body axes at each frame and played on B as the same turn in
B's body axes. Rotation vectors in degrees, shapes (frames, 3); yaw angles in radians.
"""

import numpy as np

from .. import quaternions
from ..frame_curves import gaussian_smooth
from ..motion import Motion, heading_of

TRAVEL_SMOOTHING = 0.25  # seconds: the travel direction's Gaussian smoothing (its sigma)


def travel_yaw(motion: Motion) -> np.ndarray:
    """Per frame the direction of travel (radians from the heading towards the left,
    (frames,), continuous) of ``motion`` in pose space, whose root's ``loc_x`` and ``loc_y``
    are its distance along and across the heading: its steps smoothed over
    :data:`TRAVEL_SMOOTHING` (the first and last held beyond the ends), so that the sway of
    the root inside a stride does not turn it (within the smoothing of the ends it lags a
    turning path, by 6 degrees at a turn of 30 degrees a second). Where the dog stands the
    direction it last travelled is kept (0 if it never moves)."""
    columns = [motion.index(f"{motion.root}.loc_{axis}") for axis in "xy"]
    step = gaussian_smooth(np.gradient(motion.values[:, columns], axis=0),
                           TRAVEL_SMOOTHING * motion.fps)
    speed = np.hypot(step[:, 0], step[:, 1])
    moving = speed > 1e-6 * max(float(speed.max(initial=0.0)), 1e-300)
    if not moving.any():
        return np.zeros(motion.frames)
    yaw = np.unwrap(heading_of(step[moving]))
    return np.interp(np.arange(motion.frames), np.flatnonzero(moving), yaw)


def _about_up(vectors, yaw):
    """Vectors (frames, 3) turned by ``yaw`` (frames,) radians about the up axis."""
    c, s = np.cos(yaw), np.sin(yaw)
    x, y, z = vectors.T
    return np.column_stack([c * x - s * y, s * x + c * y, z])


def _quaternions(vectors):
    return quaternions.from_rotation_vectors(np.radians(vectors))


def change_in_body_axes(healthy: np.ndarray, affected: np.ndarray, yaw: np.ndarray, /
                        ) -> np.ndarray:
    """The turn ``R_A' R_A^-1`` (degrees) in A's body axes, from A's and A''s root rotation
    vectors at the same frames (pose space about A's mean, (frames, 3) each) and A's
    direction of travel ``yaw`` at them (:func:`travel_yaw`)."""
    turn = quaternions.product(_quaternions(affected),
                               quaternions.inverse(_quaternions(healthy)))
    return _about_up(np.degrees(quaternions.rotation_vectors(turn)), -yaw)


def turned_in_body_axes(target: np.ndarray, change: np.ndarray, yaw: np.ndarray, /
                        ) -> np.ndarray:
    """B''s root rotation vectors (degrees, (frames, 3), pose space about B's mean): B's
    ``target`` turned by ``change`` (:func:`change_in_body_axes`, in B's body axes, B's
    direction of travel ``yaw``), each frame the equivalent vector nearest to
    ``target + change`` (no jump where the rotation passes half a turn)."""
    turn = _quaternions(_about_up(change, yaw))
    vectors = np.degrees(quaternions.rotation_vectors(
        quaternions.product(turn, _quaternions(target))))
    return _nearest_equivalent(vectors, target + change)


def _nearest_equivalent(vectors, near):
    """Of each rotation vector (degrees, (frames, 3)) and its equivalents a whole turn longer
    or shorter along its axis, the one nearest to ``near`` (frames, 3)."""
    angle = np.linalg.norm(vectors, axis=1, keepdims=True)
    axis = vectors / np.maximum(angle, 1e-12)
    candidates = axis[:, None, :] * (angle + 360.0 * np.arange(-2, 3))[:, :, None]
    best = np.argmin(np.sum((candidates - near[:, None, :]) ** 2, axis=2), axis=1)
    return candidates[np.arange(len(vectors)), best]
