"""Footplant detection and the cleanup's core helpers on synthetic dogs with known plants."""

import numpy as np
import pytest

from gait_analogy import footplant as fp
from gait_analogy import skeleton as sk
from gait_analogy import synthetic as sy
from gait_analogy.errors import GaitAnalogyError

FPS = 60.0
DOG = sy.breed("labrador")
SKELETON = sk.canine(DOG.proportions)
LEG = 0.52  # hip to paw tip of the Labrador (m)


def paw_tips(motion):
    positions, rotations = sk.forward_kinematics(SKELETON, motion)
    return sk.end_positions(SKELETON, positions, rotations)


def true_stances(frames, limb):
    """The frame ranges in which the synthetic walk plants ``limb`` (from its phase plan)."""
    phase = np.mod(DOG.stride_frequency * np.arange(frames) / FPS - sy.LATERAL_WALK[limb], 1.0)
    stance = (phase < DOG.duty_factor).astype(int)
    edges = np.flatnonzero(np.diff(np.concatenate([[0], stance, [0]])))
    return list(zip(edges[::2], edges[1::2], strict=True))


LIMBS = {"rear_paw_L": "rear_L", "front_paw_L": "front_L", "rear_paw_R": "rear_R",
         "front_paw_R": "front_R"}


def assert_matches(plants, truth, tolerance):
    truth = [(a, b) for a, b in truth if b - a >= 5]
    assert len(plants) == len(truth), ([(p.start, p.stop) for p in plants], truth)
    for plant, (a, b) in zip(plants, truth, strict=True):
        assert abs(plant.start - a) <= tolerance and abs(plant.stop - b) <= tolerance, (
            (plant.start, plant.stop), (a, b))


def test_plants_of_the_synthetic_walk_are_its_stance_phases():
    motion = sy.walk(DOG, strides=3, fps=FPS)
    tips = paw_tips(motion)
    for paw, limb in LIMBS.items():
        plants = fp.detect_plants(tips[paw], FPS, leg_length=LEG)
        assert_matches(plants, true_stances(motion.frames, limb), tolerance=1)
        for plant in plants:  # the synthetic paw stands still: the target is where it stands
            np.testing.assert_allclose(plant.target, tips[paw][plant.start + 3], atol=0.003)


def test_detection_survives_marker_noise():
    motion = sy.add_noise(sy.walk(DOG, strides=3, fps=FPS), degrees=0.3, metres=0.002)
    rng = np.random.default_rng(7)
    for paw, limb in LIMBS.items():
        tip = paw_tips(motion)[paw] + rng.normal(scale=0.003, size=(motion.frames, 3))
        plants = fp.detect_plants(tip, FPS, leg_length=LEG)
        assert_matches(plants, true_stances(motion.frames, limb), tolerance=3)


def test_thresholds_follow_the_dog_size():
    motion = sy.walk(DOG, strides=2, fps=FPS)
    tip = paw_tips(motion)["rear_paw_L"]
    small = fp.detect_plants(tip, FPS, leg_length=LEG)
    big = fp.detect_plants(tip * 2.5, FPS, leg_length=LEG * 2.5)
    assert [(p.start, p.stop) for p in small] == [(p.start, p.stop) for p in big]
    # judged against a dog a quarter the size, lift-off and touch-down read as swing sooner
    strict = fp.detect_plants(tip, FPS, leg_length=LEG / 4)
    assert sum(p.frames for p in strict) < sum(p.frames for p in small) - 4


def stepping_tip(noise=0.0, seed=0):
    """A paw planted on frames 10-49 at x = 0.1 m and 90-139 at x = 0.6 m, in the air between."""
    frame = np.arange(160)
    tip = np.zeros((160, 3))
    tip[:, 0] = np.interp(frame, [0, 10, 50, 90, 140, 159], [-0.2, 0.1, 0.1, 0.6, 0.6, 0.9])
    tip[:, 2] = np.interp(frame, [0, 10, 50, 70, 90, 140, 159], [0.08, 0, 0, 0.08, 0, 0, 0.1])
    return tip + np.random.default_rng(seed).normal(scale=noise, size=tip.shape)


def test_known_plants_with_noise_and_a_gap():
    for noise in (0.0, 0.002):
        plants = fp.detect_plants(stepping_tip(noise), FPS, leg_length=0.5)
        got = [(p.start, p.stop) for p in plants]
        assert len(got) == 2, got
        assert abs(got[0][0] - 10) <= 2 and abs(got[0][1] - 50) <= 3, got
        assert abs(got[1][0] - 90) <= 3 and abs(got[1][1] - 140) <= 2, got
        np.testing.assert_allclose(plants[0].target[:2], [0.1, 0.0], atol=0.002)
        np.testing.assert_allclose(plants[1].target[:2], [0.6, 0.0], atol=0.002)
    tip = stepping_tip()
    tip[100:104] = np.nan  # a gap in the capture splits the plant, it does not bridge it
    got = [(p.start, p.stop) for p in fp.detect_plants(tip, FPS, leg_length=0.5)]
    assert len(got) == 3 and got[1][1] <= 100 and got[2][0] >= 104, got
    tip[:3] = tip[-2:] = tip[::23] = np.nan  # gaps at both ends and everywhere
    got = [(p.start, p.stop) for p in fp.detect_plants(tip, FPS, leg_length=0.5)]
    assert got and all(np.isfinite(tip[a:b]).all() for a, b in got), got
    for frames in (1, 2, 4):  # too short for a plant, not an error
        assert fp.detect_plants(np.zeros((frames, 3)), FPS, leg_length=0.5) == ()


def test_hysteresis_and_minimum_duration():
    rng = np.random.default_rng(3)
    frames = 240
    tip = np.zeros((frames, 3))
    # a paw resting right at the entry height threshold, with 4 mm of noise
    tip[:, 2] = 0.06 * 0.5 + rng.normal(scale=0.004, size=frames)
    one = fp.detect_plants(tip, FPS, leg_length=0.5, ground=0.0)
    broken = fp.detect_plants(tip, FPS, leg_length=0.5, ground=0.0, exit_factor=1.0,
                              min_duration=0)
    assert len(one) == 1 and one[0].frames > 200
    assert len(broken) > 10
    # a touch of 3 frames (50 ms) is shorter than the 80 ms minimum
    touch = np.zeros((60, 3))
    touch[:, 2] = 0.1
    touch[[0, 59], 2] = 0.0
    touch[30:33, 2] = 0.0
    assert all(p.start != 30 for p in fp.detect_plants(touch, FPS, leg_length=0.5))


def test_plants_read_as_frame_ranges():
    plants = (fp.Plant(0, 38, np.zeros(3)), fp.Plant(61, 98, np.zeros(3)))
    assert fp.frame_ranges(plants, first=1) == "1-38, 62-98"
    assert fp.frame_ranges(()) == "none"


def test_bad_input_names_the_problem():
    with pytest.raises(GaitAnalogyError, match=r"\(frames, 3\)"):
        fp.detect_plants(np.zeros((10, 2)), FPS, leg_length=0.5)
    with pytest.raises(GaitAnalogyError, match="leg length"):
        fp.detect_plants(np.zeros((10, 3)), FPS, leg_length=0)
    assert fp.detect_plants(np.full((10, 3), np.nan), FPS, leg_length=0.5) == ()


def test_influence_blends_in_and_out_without_overlap():
    plants = (fp.Plant(10, 30, np.zeros(3)), fp.Plant(34, 60, np.zeros(3)))
    w = fp.influence(plants, 80, blend=4)
    assert (w[0, 10:30] == 1).all() and (w[1, 34:60] == 1).all()
    assert (w[0, :6] == 0).all() and (w[1, 64:] == 0).all()
    assert 0 < w[1, 62] < w[1, 61] < 1 and 0 < w[0, 7] < w[0, 8] < 1
    assert w.sum(axis=0).max() <= 1.0  # the two-frame gap is shared, not overlapped
    assert np.abs(np.diff(w, axis=1)).max() <= 0.75


def test_sliding_speed_in_plants():
    tip = np.zeros((61, 3))
    tip[:, 0] = 0.1 * np.arange(61) / FPS  # slides 10 cm/s
    tip[40:, 0] += np.arange(21) * 0.05
    plants = (fp.Plant(0, 40, np.zeros(3)),)
    assert fp.sliding_speed(tip, FPS, plants) == pytest.approx(0.1)


def canine_rest():
    rest = SKELETON.rest_positions()
    tails = rest.copy()
    children = {p: j for j, p in enumerate(SKELETON.parents) if p >= 0}
    for j, joint in enumerate(SKELETON.joints):
        if joint in SKELETON.end_sites:
            tails[j] = rest[j] + SKELETON.end_sites[joint]
        elif j in children:
            tails[j] = rest[children[j]]
    return rest, tails


def test_limb_chains_by_name_by_lowest_leaves_and_explicit():
    heads, tails = canine_rest()
    named = fp.limb_chains(SKELETON.joints, SKELETON.parents, heads, tails)
    assert named["rear_paw_L"] == ("thigh_L", "shin_L", "hock_L", "rear_paw_L")
    assert named["front_paw_R"] == ("upper_arm_R", "forearm_R", "metacarpus_R", "front_paw_R")
    renamed = [f"bone{j}" for j in range(len(SKELETON.joints))]
    found = fp.limb_chains(renamed, SKELETON.parents, heads, tails)
    as_names = {SKELETON.joints[renamed.index(p)]: tuple(SKELETON.joints[renamed.index(b)]
                                                         for b in c) for p, c in found.items()}
    assert as_names == named
    short = fp.limb_chains(SKELETON.joints, SKELETON.parents, heads, tails,
                           paws=["hock_L"], bones=4)
    assert short == {"hock_L": ("thigh_L", "shin_L", "hock_L")}  # stops under the pelvis
    with pytest.raises(GaitAnalogyError, match="no bone named 'paw_X'"):
        fp.limb_chains(SKELETON.joints, SKELETON.parents, heads, tails, paws=["paw_X"])


def test_knees_bend_forward_and_elbows_backward():
    motion = sy.walk(DOG, strides=1, fps=FPS)
    positions, rotations = sk.forward_kinematics(SKELETON, motion)
    tips = sk.end_positions(SKELETON, positions, rotations)
    for top, middle, paw, sign in (("thigh_L", "shin_L", "rear_paw_L", 1),
                                   ("upper_arm_R", "forearm_R", "front_paw_R", -1)):
        bend = fp.bend_directions(positions[:, SKELETON.index(top)],
                                  positions[:, SKELETON.index(middle)], tips[paw])
        np.testing.assert_allclose(np.linalg.norm(bend, axis=1), 1.0)
        assert (sign * bend[:, 0] > 0.5).all()


def test_pole_angles_turn_the_top_bone_onto_the_pole():
    # a bone hanging straight down, X axis forward (+x), Z axis to the left (+y)
    root, tip = np.zeros((4, 3)), np.tile([0.0, 0.0, -1.0], (4, 1))
    x_axis, z_axis = np.tile([1.0, 0.0, 0.0], (4, 1)), np.tile([0.0, 1.0, 0.0], (4, 1))
    poles = np.array([[1.0, 0.0, -0.5], [0.0, 2.0, -0.2], [-1.0, 0.0, 0.3], [1.0, -1.0, -0.5]])
    angles = np.degrees(fp.pole_angles(x_axis, z_axis, root, tip, poles))
    np.testing.assert_allclose(angles, [0.0, 90.0, 180.0, -45.0], atol=1e-9)


def test_root_drop_brings_targets_into_reach():
    frames = 60
    roots = np.zeros((1, frames, 3))
    roots[0, :, 2] = 0.5
    targets = np.full((1, frames, 3), np.nan)
    targets[0, 20:40] = [0.3, 0.0, 0.0]  # 0.583 m away; the chain reaches 0.5 m
    weights = np.zeros((1, frames))
    weights[0, 20:40] = 1.0
    drop = fp.root_drop(roots, targets, weights, np.array([0.5]), blend=5)
    lowered = roots[0, 20:40, 2] - drop[20:40]
    assert np.hypot(0.3, lowered).max() <= 0.5 + 1e-9
    assert drop[:10].max() == 0 and drop[50:].max() == 0 and drop[30] == pytest.approx(0.1)
    assert np.abs(np.diff(drop)).max() <= 0.1 / 5 + 1e-9  # eased over the blend
    near = fp.root_drop(roots, targets, weights, np.array([0.7]), blend=5)
    assert not near.any()
