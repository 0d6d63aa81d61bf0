"""Footplant detection and the cleanup's core helpers on synthetic dogs with known plants."""

import numpy as np
import pytest

from gait_analogy import skeleton as sk
from gait_analogy.errors import GaitAnalogyError
from gait_analogy.gait import footfalls as ff
from gait_analogy.gait import footplant as fp
from tools.made_up_dogs import synthetic as sy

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


def plants_found(tips):
    """Plants per paw bone from the one contact detector, on tips {paw bone: (frames, 3)}."""
    stacked = np.stack([tips[paw] for paw in sk.PAWS], axis=1)
    footfalls = ff.find_footfalls(stacked, FPS)
    return {paw: fp.plants_of(footfalls.stances(label), tips[paw])
            for paw, label in zip(sk.PAWS, ff.PAW_LABELS, strict=True)}


def test_plants_of_the_synthetic_walk_are_its_stance_phases():
    motion = sy.walk(DOG, strides=3, fps=FPS)
    tips = paw_tips(motion)
    for paw, plants in plants_found(tips).items():
        assert_matches(plants, true_stances(motion.frames, LIMBS[paw]), tolerance=1)
        for plant in plants:  # the synthetic paw stands still: the target is where it stands
            np.testing.assert_allclose(plant.target, tips[paw][plant.start + 3], atol=0.003)


def test_detection_survives_marker_noise():
    motion = sy.add_noise(sy.walk(DOG, strides=3, fps=FPS), degrees=0.3, metres=0.002)
    rng = np.random.default_rng(7)
    tips = {paw: tip + rng.normal(scale=0.003, size=(motion.frames, 3))
            for paw, tip in paw_tips(motion).items() if paw in LIMBS}
    for paw, plants in plants_found(tips).items():
        assert_matches(plants, true_stances(motion.frames, LIMBS[paw]), tolerance=3)


def test_plants_do_not_depend_on_the_unit_of_length():
    tips = {paw: tip for paw, tip in paw_tips(sy.walk(DOG, strides=2, fps=FPS)).items()
            if paw in LIMBS}
    metres = plants_found(tips)
    centimetres = plants_found({paw: tip * 100 for paw, tip in tips.items()})
    for paw in LIMBS:
        assert [(p.start, p.stop) for p in metres[paw]] == [
            (p.start, p.stop) for p in centimetres[paw]]
        for m, cm in zip(metres[paw], centimetres[paw], strict=True):
            np.testing.assert_allclose(cm.target, 100 * m.target, rtol=1e-9)


def test_a_plant_target_leaves_out_frames_without_data():
    tip = np.zeros((40, 3))
    tip[:, 0] = 0.3
    tip[10:14] = np.nan
    plants = fp.plants_of([(0, 20), (25, 30)], tip)
    assert [(p.start, p.stop) for p in plants] == [(0, 20), (25, 30)]
    np.testing.assert_allclose(plants[0].target, [0.3, 0.0, 0.0])
    tip[25:30] = np.nan
    assert len(fp.plants_of([(0, 20), (25, 30)], tip)) == 1  # a stance without data


def test_plants_read_as_frame_ranges():
    plants = (fp.Plant(0, 38, np.zeros(3)), fp.Plant(61, 98, np.zeros(3)))
    assert fp.frame_ranges(plants, first=1) == "1-38, 62-98"
    assert fp.frame_ranges(()) == "none"


def test_bad_input_names_the_problem():
    with pytest.raises(GaitAnalogyError, match=r"\(frames, 3\)"):
        fp.plants_of([(0, 5)], np.zeros((10, 2)))


def test_influence_blends_in_and_out_without_overlap():
    plants = (fp.Plant(10, 30, np.zeros(3)), fp.Plant(34, 60, np.zeros(3)))
    w = fp.influence(plants, 80, blend=4)
    assert (w[0, 10:30] == 1).all() and (w[1, 34:60] == 1).all()
    assert (w[0, :6] == 0).all() and (w[1, 64:] == 0).all()
    assert 0 < w[1, 62] < w[1, 61] < 1 and 0 < w[0, 7] < w[0, 8] < 1
    assert w.sum(axis=0).max() <= 1.0  # the two-frame gap is shared, not overlapped
    assert np.abs(np.diff(w, axis=1)).max() <= 0.75


def test_close_plants_pass_the_hold_across_the_gap():
    plants = (fp.Plant(10, 30, np.zeros(3)), fp.Plant(34, 60, np.zeros(3)))
    w = fp.influence(plants, 80, blend=[(4, 4), (4, 4)])
    assert w[:, 30:34].sum(axis=0) == pytest.approx(1.0)  # held all through the 4-frame gap
    assert 1 > w[0, 30] > w[0, 31] > w[0, 32] > w[0, 33] > 0
    far = (fp.Plant(10, 30, np.zeros(3)), fp.Plant(50, 60, np.zeros(3)))
    w = fp.influence(far, 80, blend=[(4, 12), (4, 4)])  # a long fall, then its own rise
    assert (w[0, 30:42] > 0).all() and (w[0, 42:] == 0).all()
    assert (w[1, 46:50] > 0).all() and (w[1, :46] == 0).all()


def test_longer_release_where_the_paw_is_held_far_from_its_path():
    tip = np.zeros((40, 3))
    tip[20:, 0] = np.arange(20) * 0.02  # leaves its plant at 1.2 m/s
    plants = (fp.Plant(0, 25, np.zeros(3)),)  # held 8 cm behind at its last frame
    ramps = fp.release_frames(tip, plants, blend=6, frames_per_metre=100)
    assert ramps.tolist() == [[6, 8]]  # 8 cm at 1 cm a frame


def test_a_hold_eases_out_with_the_offset_it_had():
    """A paw that leaves fast: the held path keeps its speed, shifted back by the offset at
    the plant's last frame, and comes back onto it as the hold eases out."""
    tip = np.zeros((60, 3))
    tip[:, 0] = np.where(np.arange(60) < 30, 0.001 * np.arange(60), 0.03 + 0.03 * (
        np.arange(60) - 30))
    tip[:, 2] = 0.01
    plants = (fp.Plant(5, 31, np.array([0.0, 0.0, 0.0])),)
    w = fp.influence(plants, 60, 6)
    held = fp.held_path(tip, plants, w)
    assert np.isnan(held[45:]).all() and np.isfinite(held[:37]).all()
    np.testing.assert_allclose(held[5:31, :2], 0.0)
    np.testing.assert_allclose(held[:, 2][np.isfinite(held[:, 2])], 0.01)  # its own height
    speed = np.abs(np.diff(held[30:37, 0]))
    assert speed.max() <= 0.03 + 0.03 / 2  # its own 3 cm a frame, plus at most 1.5 cm
    assert (np.diff(held[30:37, 0]) > 0).all()  # never held back


def test_plants_are_cut_where_the_leg_cannot_reach():
    tip = np.zeros((30, 3))
    hip = np.zeros((30, 3))
    hip[:, 2] = 0.5
    hip[:, 0] = np.linspace(-0.2, 0.4, 30)  # walks on over its planted paw
    plants = fp.plants_of([(0, 30)], tip)
    (cut,) = fp.within_reach(plants, tip, hip, reach=0.55)
    reach_end = np.flatnonzero(np.hypot(hip[:, 0], 0.5) <= 0.55)[-1]
    assert cut.start == 0 and cut.stop == reach_end + 1
    assert fp.within_reach(plants, tip, hip + [0.0, 0.0, 1.0], reach=0.55) == ()


def stretch(distance, reach):
    """The knee angle (degrees) of a leg of two equal parts spanning ``reach`` at ``distance``."""
    return np.degrees(2 * np.arcsin(np.clip(distance / reach, 0.0, 1.0)))


def test_a_held_leg_bends_no_faster_than_the_animated_one():
    """The hip walks on at 0.66 m/s from over a paw held at the origin until the leg, 0.55 m long,
    is nearly straight; animated, the paw slides along under the hip and the knee turns at
    most a few degrees a frame. Held, its knee would turn three times as fast near full
    stretch: it turns no faster than the animated one, the paw raised (never slid) where
    needed, and where the held leg turns slowly (its first frames) the paw is held exactly."""
    frames = 31
    hip = np.zeros((frames, 3))
    hip[:, 0] = np.linspace(0.0, 0.33, frames)  # 1.1 cm a frame, from right over the paw
    hip[:, 2] = 0.42
    animated = hip - [0.0, 0.0, 0.42]
    animated[:, 2] = 0.0
    animated[:, 0] -= 0.08 * np.sin(np.linspace(0.0, np.pi, frames))  # bends at most 4 deg/frame
    path = np.zeros((frames, 3))
    weight = np.ones(frames)
    held = fp.paced_stretch(hip, path, animated, weight, reach=0.55)
    fastest = np.abs(np.diff(stretch(np.linalg.norm(animated - hip, axis=1), 0.55))).max()
    wanted = stretch(np.linalg.norm(path - hip, axis=1), 0.55)
    got = stretch(np.linalg.norm(held - hip, axis=1), 0.55)
    assert np.abs(np.diff(wanted)).max() > 3 * fastest  # held as it is, the knee would pop
    assert np.abs(np.diff(got)).max() <= fastest + 1e-9
    np.testing.assert_allclose(held[:, :2], 0.0, atol=1e-12)  # raised, not slid
    assert held[:, 2].max() > 0.01 and (held[:, 2] >= -1e-12).all()
    slow = np.flatnonzero(np.abs(np.diff(wanted)) < 0.5 * fastest)
    np.testing.assert_allclose(held[: slow[0] + 1], path[: slow[0] + 1], atol=1e-12)
    # not held (no influence): the path is left as it is
    np.testing.assert_allclose(fp.paced_stretch(hip, path, animated, 0 * weight, 0.55), path)
    # a lower pace holds the leg's turning lower still
    slower = fp.paced_stretch(hip, path, animated, weight, 0.55, pace=0.5)
    assert np.abs(np.diff(stretch(np.linalg.norm(slower - hip, axis=1), 0.55))).max() <= (
        0.5 * fastest + 1e-9)


def test_the_knee_and_the_elbow_in_ik_chains_with_and_without_a_scapula():
    made_up = fp.ik_chains(SKELETON.joints, SKELETON.parents, list(sk.PAWS))
    labels = dict(zip(ff.PAW_LABELS, sk.PAWS, strict=True))
    middle = fp.knee_or_elbow({label: made_up[paw] for label, paw in labels.items()})
    assert {made_up[labels[label]][at] for label, at in middle.items()} == {
        "shin_L", "forearm_L", "shin_R", "forearm_R"}
    real = {"LH": ("LeftUpLeg", "LeftLeg", "LeftFoot"),
            "LF": ("LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand"),
            "RH": ("RightUpLeg", "RightLeg", "RightFoot"),
            "RF": ("RightShoulder", "RightArm", "RightForeArm", "RightHand")}
    assert {real[label][at] for label, at in fp.knee_or_elbow(real).items()} == {
        "LeftLeg", "LeftForeArm", "RightLeg", "RightForeArm"}


def test_sliding_speed_in_plants():
    tip = np.zeros((61, 3))
    tip[:, 0] = 0.1 * np.arange(61) / FPS  # slides 10 cm/s
    tip[40:, 0] += np.arange(21) * 0.05
    plants = (fp.Plant(0, 40, np.zeros(3)),)
    assert fp.sliding_speed(tip, FPS, plants) == pytest.approx(0.1)


def test_sliding_without_a_contact_detector():
    """Frames in the lowest 10 % of the height range: a planted paw that slides 12 cm/s, then
    lifts 20 cm and swings at 2 m/s."""
    frame = np.arange(120)
    tip = np.zeros((120, 3))
    tip[:, 0] = np.where(frame < 60, 0.12 * frame / FPS, 0.12 + 2.0 * (frame - 60) / FPS)
    tip[:, 2] = np.where(frame < 60, 0.0, 0.2)
    assert fp.low_sliding(tip, FPS) == pytest.approx(0.12)
    assert fp.low_sliding(tip * 100, FPS) == pytest.approx(12.0)  # any unit


def test_ik_chains_of_any_armature():
    chains = fp.ik_chains(SKELETON.joints, SKELETON.parents, list(sk.PAWS))
    assert chains["rear_paw_L"] == ("thigh_L", "shin_L", "hock_L", "rear_paw_L")
    assert chains["front_paw_R"] == ("upper_arm_R", "forearm_R", "metacarpus_R", "front_paw_R")
    short = fp.ik_chains(SKELETON.joints, SKELETON.parents, ["hock_L"], bones=4)
    assert short == {"hock_L": ("thigh_L", "shin_L", "hock_L")}  # stops under the pelvis
    with pytest.raises(GaitAnalogyError, match="no bone named 'paw_X'"):
        fp.ik_chains(SKELETON.joints, SKELETON.parents, ["paw_X"])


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
