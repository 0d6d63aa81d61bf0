"""A marker stuck a few millimetres elsewhere on another day: the rebuilt segments keep their
twist about the long axis, which their hinge sets (``joint_centres.hinge_twist``)."""

import numpy as np
import pytest

from gait_analogy import skeleton as sk
from gait_analogy.capture import skeleton_from_markers as mm
from tools.made_up_dogs import synthetic as sy
from tools.made_up_dogs import synthetic_markers as sm

FPS = 100.0


def world_rotations(rebuilt):
    _, rotations = sk.forward_kinematics(rebuilt.skeleton, rebuilt.motion)
    return rotations


@pytest.mark.parametrize("marker, joint", [("L_MFEM", "thigh_L"), ("L_TIBCR", "shin_L"),
                                           ("R_MHUM", "upper_arm_R"), ("R_MRAD", "forearm_R")])
def test_an_orienting_marker_stuck_4_mm_elsewhere_turns_its_segment_under_a_degree(
        marker, joint):
    dog = sy.breed("labrador")
    motion = sy.walk(dog, strides=3, fps=FPS)
    measurements = sm.measurements_of(dog)
    labels, positions = sm.place_markers(dog.proportions, motion, measurements,
                                         wobble_mm=0.0, noise_mm=0.0, gaps=0)
    skeleton = sk.canine(dog.proportions)
    _, rotations = sk.forward_kinematics(skeleton, motion)
    moved = positions.copy()
    # 4 mm round the bone: forward for a lateral marker, sideways for the cranial one
    along = np.array([0.0, 0.004, 0.0]) if marker.endswith("TIBCR") else \
        np.array([0.004, 0.0, 0.0])
    moved[:, labels.index(marker)] += rotations[skeleton.index(joint)].apply(along)
    first, second = (world_rotations(mm.rebuild(labels, p, FPS, measurements=measurements))
                     for p in (positions, moved))
    j = skeleton.index(joint)
    turned = np.degrees(np.median((first[j].inv() * second[j]).magnitude()))
    assert turned < 1.0, f"{joint} turned {turned:.1f} degrees"
