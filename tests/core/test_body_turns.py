"""The root's change carried as a turn in the body's axes of travel
(gait_analogy.analogy.body_turns)."""

import numpy as np
from scipy.spatial.transform import Rotation

from gait_analogy.analogy import body_turns

FRAMES = 240
PHASE = 3 * np.arange(FRAMES) / FRAMES  # three strides


def root(yaw, roll_deg, pitch_deg):
    """Root rotations facing ``yaw`` (radians), rolled and pitched in the body's axes."""
    return Rotation.from_rotvec(np.outer(yaw, [0.0, 0.0, 1.0])) * Rotation.from_euler(
        "yx", np.radians(np.column_stack([pitch_deg, roll_deg])))


def vectors(rotations, mean):
    """Pose space: the root's deviation from the subject's mean, rotation vectors in degrees."""
    return np.degrees((rotations * mean.inv()).as_rotvec())


def condition(yaw):
    """The trunk pitched 3 degrees nose-down about the body's left axis and rolled 3 degrees
    with the stride about its forward axis, as turns about the axes of travel ``yaw``."""
    body = Rotation.from_rotvec(np.radians(np.column_stack(
        [3 * np.sin(2 * np.pi * PHASE), np.full(FRAMES, 3.0), np.zeros(FRAMES)])))
    facing = Rotation.from_rotvec(np.outer(yaw, [0.0, 0.0, 1.0]))
    return facing * body * facing.inv()


def test_a_turning_dogs_trunk_pitch_and_roll_reach_b_in_bs_own_axes():
    """A curves 40 degrees either side of its heading while it walks (its root rolling 6 and
    pitching 4 degrees with the stride); the condition pitches its trunk 3 degrees and rolls
    it 3 degrees with the stride. B walks straight, 25 degrees off its heading. B' gets the
    same pitch and roll about B's own axes within 0.001 degree, where the change of A's pose
    space vectors added to B's is off by more than 0.5 degree."""
    a_yaw = np.radians(40) * np.sin(2 * np.pi * PHASE / 3)
    stride = 2 * np.pi * PHASE
    a = root(a_yaw, 6 * np.sin(stride + 1), 4 * np.cos(2 * stride))
    a2 = condition(a_yaw) * a
    a_mean = a.mean()
    change = body_turns.change_in_body_axes(vectors(a, a_mean), vectors(a2, a_mean), a_yaw)

    b_yaw = np.full(FRAMES, np.radians(25))
    b = root(b_yaw + 0.05 * np.sin(stride), 2 * np.sin(stride), np.full(FRAMES, 1.0))
    b_mean = b.mean()
    made = body_turns.turned_in_body_axes(vectors(b, b_mean), change, b_yaw)
    truth = vectors(condition(b_yaw) * b, b_mean)
    assert np.max(np.abs(made - truth)) < 1e-3
    as_vectors = vectors(b, b_mean) + vectors(a2, a_mean) - vectors(a, a_mean)
    assert np.sqrt(np.mean(np.sum((as_vectors - truth) ** 2, axis=1))) > 0.5


def test_the_direction_of_travel_follows_the_path_not_the_sway(labrador):
    """A root that walks a quarter circle over the walk (in pose space: its distance along and
    across the heading), swaying 2 cm across its path with every stride: the direction of
    travel is the path's tangent within 1.5 degrees half a second or more from the ends (the
    root's steps as they are turn more than 4 degrees off it), within 6.5 at the ends (where
    it lags the turn, 90 degrees in 3 seconds), and a root that never moves keeps the
    heading."""
    frames = np.arange(labrador.frames)
    turn = 0.5 * np.pi * frames / frames[-1]
    radius = 3.0
    sway = 0.02 * np.sin(2 * np.pi * 3 * frames / labrador.frames)
    values = labrador.values.copy()
    x, y = (labrador.index(f"{labrador.root}.loc_{axis}") for axis in "xy")
    values[:, x] = (radius + sway) * np.sin(turn)
    values[:, y] = radius - (radius + sway) * np.cos(turn)
    yaw = body_turns.travel_yaw(labrador.with_values(values))
    inside = slice(int(labrador.fps / 2), -int(labrador.fps / 2))
    assert np.max(np.abs(np.degrees(yaw - turn)[inside])) < 1.5
    assert np.max(np.abs(np.degrees(yaw - turn))) < 6.5
    steps = np.gradient(values[:, [x, y]], axis=0)
    assert np.max(np.abs(np.degrees(np.arctan2(steps[:, 1], steps[:, 0]) - turn))) > 4
    values[:, [x, y]] = 0.0
    np.testing.assert_array_equal(body_turns.travel_yaw(labrador.with_values(values)), 0.0)
