"""Footfalls and strides of marker captures with another lab's soft-tissue movement.

The made-up dogs walk five strides from the left hind touchdown at 100 Hz; their appendix-B
markers are placed once without any soft-tissue movement or noise (the clean capture) and once
as another lab's capture: 1 cm of wobble on bony landmarks and 2 cm on muscle bellies, 2 mm
noise and eight gaps. Both are rebuilt into skeletons; the gait analysis of the second must
find what it finds on the first.
"""

import numpy as np
import pytest

from gait_analogy import skeleton as sk
from gait_analogy.capture import skeleton_from_markers as mm
from gait_analogy.gait import strides as st
from gait_analogy.gait.paws import PAW_LABELS
from tools.made_up_dogs import synthetic as sy
from tools.made_up_dogs import synthetic_markers as sm

FPS = 100.0
SOFT_TISSUE = {"wobble_mm": 10.0, "noise_mm": 2.0, "gaps": 8}
CLEAN = {"wobble_mm": 0.0, "noise_mm": 0.0, "gaps": 0}


def rebuilt_gait(breed_name, seed, placement):
    """The gait analysis of the made-up dog's five strides as a rebuilt marker capture."""
    dog = sy.breed(breed_name)
    motion = sy.walk(dog, strides=5, fps=FPS)
    labels, positions = sm.place_markers(dog.proportions, motion, sm.measurements_of(dog),
                                         seed=seed, **placement)
    rebuilt = mm.rebuild(labels, positions, FPS, measurements=sm.measurements_of(dog))
    skeleton = rebuilt.skeleton
    heads, rotations = sk.forward_kinematics(skeleton, rebuilt.motion)
    tails = heads.copy()
    for joint, tip in sk.end_positions(skeleton, heads, rotations).items():
        tails[:, skeleton.index(joint)] = tip
    return st.analyse(skeleton.joints, skeleton.parents, heads, tails, FPS)


@pytest.mark.parametrize("breed_name, seed", [("labrador", 0), ("labrador", 1),
                                              ("german_shepherd", 2)])
def test_soft_tissue_movement_leaves_the_footfalls_and_strides_of_the_clean_capture(
        breed_name, seed):
    clean = rebuilt_gait(breed_name, seed, CLEAN)
    soft = rebuilt_gait(breed_name, seed, SOFT_TISSUE)
    for paw in PAW_LABELS:
        for events in ("touchdowns", "liftoffs"):
            found = getattr(soft.footfalls, events)(paw)
            truth = getattr(clean.footfalls, events)(paw)
            assert found.size == truth.size, (paw, events, found, truth)
            assert np.abs(found - truth).max() <= 3, (paw, events, found, truth)
        assert soft.pattern.duty_factors[paw] == pytest.approx(
            clean.pattern.duty_factors[paw], abs=0.05)
        assert soft.pattern.lags[paw] == pytest.approx(clean.pattern.lags[paw], abs=0.05)
    assert soft.pattern.name == clean.pattern.name == "lateral-sequence walk"
    assert [s.strides for s in soft.stretches] == [s.strides for s in clean.stretches]
    assert soft.used == clean.used == (0, soft.footfalls.frames)  # the whole capture
    # the touchdown on the first frame cannot be seen: 3 whole strides, 5 in all
    assert "through all 3 strides between left hind touchdowns" in soft.why
    assert "5.0 strides in all" in soft.why
