"""Gait figures against the synthetic dogs' known speed, stride frequency and duty factor."""

from dataclasses import replace

import numpy as np
import pytest

from gait_analogy import skeleton as sk
from gait_analogy.gait import footfalls as ff
from gait_analogy.gait import metrics
from gait_analogy.gait import paws as pw
from gait_analogy.motion import Motion
from tools.made_up_dogs import synthetic as sy


def figures_of(dog, motion, **kwargs):
    tips = ff.paw_tips(sk.canine(dog.proportions), motion)
    root = np.stack([motion.curve(f"pelvis.loc_{a}") for a in "xyz"], axis=1)
    return metrics.gait_figures(tips, motion.fps, body=root, **kwargs)


@pytest.mark.parametrize("name", sorted(sy.BREEDS))
def test_figures_of_each_breed(name):
    dog = sy.breed(name)
    motion = sy.add_noise(sy.walk(dog, strides=3.5, fps=100, phase=0.35), degrees=0.3, metres=0)
    figures = figures_of(dog, motion)
    assert figures["speed_m_s"] == pytest.approx(dog.speed, rel=0.02)
    assert figures["stride_length_m"] == pytest.approx(dog.speed / dog.stride_frequency, rel=0.02)
    assert figures["stride_period_s"] == pytest.approx(1 / dog.stride_frequency, rel=0.02)
    assert figures["cadence_strides_per_min"] == pytest.approx(60 * dog.stride_frequency,
                                                               rel=0.02)
    assert figures["pattern"].startswith("lateral-sequence walk (LH LF RH RF")
    for label, paw in figures["paws"].items():
        assert paw["strides"] >= 2, label
        assert paw["stance_duty_factor"] == pytest.approx(dog.duty_factor, abs=0.03), label
        assert paw["swing_duty_factor"] == pytest.approx(1 - paw["stance_duty_factor"])
        assert paw["stride_length_m"] == pytest.approx(dog.stride_length, rel=0.02), label


def test_speed_from_the_paws_alone_and_a_trot():
    dog = replace(sy.breed("german_shepherd"), speed=1.6, stride_frequency=1.5, duty_factor=0.4)
    motion = sy.walk(dog, strides=4, fps=100, footfall="trot")
    tips = ff.paw_tips(sk.canine(dog.proportions), motion)
    figures = metrics.gait_figures(tips, motion.fps)
    assert figures["speed_m_s"] == pytest.approx(1.6, rel=0.02)
    assert figures["cadence_strides_per_min"] == pytest.approx(90, rel=0.02)
    assert figures["pattern"].startswith("trot")
    duty = [paw["stance_duty_factor"] for paw in figures["paws"].values()]
    assert np.allclose(duty, 0.4, atol=0.03)


def test_slower_shorter_strides_of_muscular_dystrophy():
    dog = sy.breed("labrador")
    cond = sy.condition("muscular_dystrophy")
    affected = sy.apply_condition(sy.walk(dog, strides=3), cond)
    figures = figures_of(dog, affected)
    offset = next(c.offset for c in cond.changes if c.pattern == "pelvis.loc_x")
    speed = dog.speed + offset  # the condition's speed, kept while the motion is stretched
    period = cond.duration_scale / dog.stride_frequency
    assert figures["speed_m_s"] == pytest.approx(speed, rel=0.03)
    assert figures["stride_period_s"] == pytest.approx(period, rel=0.03)
    assert figures["stride_length_m"] == pytest.approx(speed * period, rel=0.03)


def test_a_motion_shorter_than_a_stride_gives_no_stride_figures():
    dog = sy.breed("labrador")
    figures = figures_of(dog, sy.walk(dog, strides=0.8, phase=0.1))
    assert figures["stride_length_m"] is None
    assert figures["cadence_strides_per_min"] is None
    assert figures["pattern"] is None
    assert figures["paws"]["LH"]["stance_duty_factor"] is None
    assert figures["speed_m_s"] == pytest.approx(dog.speed, rel=0.1)


def test_range_of_motion_of_the_major_joints_under_hip_dysplasia():
    dog = sy.breed("labrador")
    healthy = sy.walk(dog, strides=3)
    affected = sy.apply_condition(healthy, sy.condition("hip_dysplasia"))
    dofs = metrics.canine_rom_dofs()
    assert dofs["stifle_R"] == "shin_R.rot_y" and dofs["carpus_L"] == "metacarpus_L.rot_y"
    a, a2 = metrics.range_of_motion(healthy, dofs), metrics.range_of_motion(affected, dofs)
    assert len(a) == 12
    assert a["hip_L"]["range_deg"] > 30  # a walking dog's hip swings tens of degrees
    assert a2["hip_L"]["range_deg"] == pytest.approx(0.6 * a["hip_L"]["range_deg"], rel=0.02)
    assert a2["elbow_R"]["range_deg"] == pytest.approx(a["elbow_R"]["range_deg"], rel=0.02)


def test_limb_joints_of_any_skeleton_use_their_widest_dof():
    skeleton = sk.canine()
    motion = sy.walk(sy.breed("labrador"), strides=2)
    paws = {label: skeleton.index(j) for label, j in zip(pw.PAW_LABELS, sk.PAWS, strict=True)}
    dofs = metrics.limb_rom_dofs(motion, skeleton.joints, pw.limb_chains(skeleton.parents, paws))
    assert dofs["LH thigh_L"] == "thigh_L.rot_y"
    assert dofs["RF forearm_R"] == "forearm_R.rot_y"
    assert len(dofs) == 18  # 4 joints a hind limb, 5 a fore limb
    rom = metrics.range_of_motion(motion, dofs)
    assert all(entry["range_deg"] >= 0 for entry in rom.values())


def test_major_joints_of_the_canine_skeleton_and_of_any_other():
    skeleton = sk.canine()
    motion = sy.walk(sy.breed("labrador"), strides=2)
    paws = {label: skeleton.index(j) for label, j in zip(pw.PAW_LABELS, sk.PAWS, strict=True)}
    dofs = metrics.major_joint_dofs(motion, skeleton.joints, skeleton.parents, paws)
    assert dofs == metrics.canine_rom_dofs()
    renamed = Motion(motion.values, [n.replace("thigh", "femur") for n in motion.dof_names],
                     motion.fps)
    joints = [j.replace("thigh", "femur") for j in skeleton.joints]
    dofs = metrics.major_joint_dofs(renamed, joints, skeleton.parents, paws)
    assert dofs["LH femur_L"] == "femur_L.rot_y" and len(dofs) == 18
