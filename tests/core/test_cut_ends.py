"""The ends of a cut of one dog's motion at the poses of another motion of the same dog, to a
part of a frame, and cuts between frames."""

import numpy as np
import pytest

from gait_analogy.analogy import cut_ends
from gait_analogy.motion import Motion
from tools.made_up_dogs import synthetic as sy

LAB = sy.breed("labrador")
FPS = 60.0


@pytest.mark.parametrize("off", [-8, -3, 4, 8])
def test_an_end_moves_to_the_same_dogs_pose(off):
    """An affected walk of the same dog from another phase: an end placed a few frames off
    comes back to within half a frame of where the affected dog is in the pose the healthy
    walk starts in (its left hind touchdown), whatever the condition does to the hips."""
    condition = sy.condition("hip_dysplasia")
    healthy = sy.walk(LAB, strides=3, fps=FPS, phase=0.0)
    affected = sy.apply_condition(sy.walk(LAB, strides=3, fps=FPS, phase=0.3), condition, LAB)
    period = int(round(FPS / LAB.stride_frequency * condition.duration_scale))
    at = 0.7 * period
    found = cut_ends.matching_frame(affected, int(round(at)) + off, healthy, 0, period)
    assert abs(found - at) <= 0.5, (found, at)


def test_a_cut_between_frames_keeps_its_ends_and_rotations_continuous():
    """From frame 2.5 to 10.5: 9 frames, a location ramp sampled at those times, a rotation
    that crosses 180 degrees unwrapped (no jump of 360)."""
    frames = np.arange(20, dtype=np.float64)
    rotation = (170.0 + 2.0 * frames + 180.0) % 360.0 - 180.0
    motion = Motion(np.stack([0.01 * frames, rotation], axis=1),
                    ("pelvis.loc_x", "spine.rot_z"), fps=FPS)
    cut = cut_ends.cut_between(motion, 2.5, 10.5)
    assert cut.frames == 9
    np.testing.assert_allclose(cut.curve("pelvis.loc_x"), 0.01 * np.linspace(2.5, 10.5, 9))
    np.testing.assert_allclose(np.diff(cut.curve("spine.rot_z")), 2.0, atol=1e-6)
