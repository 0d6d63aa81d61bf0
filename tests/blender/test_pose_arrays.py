"""Joint positions by forward kinematics on the action's arrays against Blender's own
evaluation (stepping the scene), on BVH imports, a real dog capture and unusual rigs."""

import math

import bpy
import numpy as np
import pytest
from gait_analogy_extension.scene import animation, armature, files, pose_arrays
from mathutils import Matrix

from tests.conftest import ROOT, shared_path

SAMPLES = sorted((ROOT / "samples").glob("*.bvh"))
NAMES = ("b0", "b1", 'knee "left"', "b3")


def worst_gap_m(obj, start, end):
    """Largest distance (m) between the heads and tails by arrays and by stepping the scene."""
    assert pose_arrays.pose_matrices(obj, np.arange(start, end + 1)) is not None
    names, fast = armature.bone_matrices(obj, start, end)
    stepped_names, stepped = armature.scene_bone_matrices(obj, start, end)
    assert names == stepped_names
    lengths = np.array([obj.data.bones[n].length for n in names])[None, :, None]
    gaps = [fast[..., :3, 3] - stepped[..., :3, 3],
            fast[..., :3, 1] * lengths - stepped[..., :3, 1] * lengths]
    return max(float(np.linalg.norm(g, axis=-1).max()) for g in gaps)


@pytest.mark.parametrize("path", SAMPLES, ids=[p.stem for p in SAMPLES])
def test_sample_bvh_joints_match_blender(scene, path):
    obj = files.import_bvh(bpy.context, path)
    assert worst_gap_m(obj, *armature.frame_span(obj)) < 1e-5


def test_real_dog_capture_in_centimetres_matches_blender(scene):
    path = shared_path("dog-captures", "D1_008_KAN01_001.bvh")
    obj = files.import_bvh(bpy.context, path)
    start, _ = armature.frame_span(obj)
    assert worst_gap_m(obj, start, start + 400) < 1e-5


def chain(scene):
    """Four bones in a chain (two connected, one with quotes in its name), rotation modes
    quaternion, Euler XYZ, Euler ZXY and axis-angle, keyed with Bezier curves on location,
    rotation and scale, the object turned and scaled unevenly."""
    data = bpy.data.armatures.new("Rig")
    obj = bpy.data.objects.new("Rig", data)
    scene.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    bpy.ops.object.mode_set(mode="EDIT")
    heads = [(0, 0, 0), (0, 0.3, 0.1), (0.1, 0.6, 0.1), (0.1, 0.8, -0.2)]
    bones = []
    for k, head in enumerate(heads):
        bone = data.edit_bones.new(NAMES[k])
        bone.head = head
        bone.tail = heads[k + 1] if k + 1 < len(heads) else (0.2, 0.9, -0.4)
        bone.roll = 0.3 * k
        if bones:
            bone.parent = bones[-1]
            bone.use_connect = k in (1, 3)
        bones.append(bone)
    bpy.ops.object.mode_set(mode="OBJECT")
    obj.matrix_world = (Matrix.Translation((1.0, -2.0, 0.5)) @ Matrix.Rotation(0.7, 4, "Z")
                        @ Matrix.Diagonal((1.5, 0.8, 1.2, 1.0)))
    modes = ["QUATERNION", "XYZ", "ZXY", "AXIS_ANGLE"]
    paths = {"QUATERNION": "rotation_quaternion", "AXIS_ANGLE": "rotation_axis_angle"}
    for k, mode in enumerate(modes):
        pose_bone = obj.pose.bones[NAMES[k]]
        pose_bone.rotation_mode = mode
        for frame in range(1, 41, 6):
            t = frame / 10.0 + k
            pose_bone.location = (0.05 * math.sin(t), 0.02 * math.cos(2 * t), 0.01 * t)
            pose_bone.scale = (1 + 0.2 * math.sin(t), 1.0, 1 - 0.1 * math.cos(t))
            if mode == "QUATERNION":
                pose_bone.rotation_quaternion = (1.0, 0.3 * math.sin(t), 0.2, 0.4 * math.cos(t))
            elif mode == "AXIS_ANGLE":
                pose_bone.rotation_axis_angle = (math.sin(t), 0.2, 1.0, 0.5 * math.cos(t))
            else:
                pose_bone.rotation_euler = (0.8 * math.sin(t), 0.5 * math.cos(t), 0.3 * t)
            for path in ("location", "scale", paths.get(mode, "rotation_euler")):
                pose_bone.keyframe_insert(path, frame=frame)
    return obj


def test_rotation_modes_scale_and_object_transform_match_blender(scene):
    obj = chain(scene)
    assert worst_gap_m(obj, -5, 50) < 1e-5  # beyond the keys too


def test_joint_positions_of_a_turned_scaled_rig_match_blender(scene):
    # the joints are found from each bone's matrices and the object's, never stacked
    obj = chain(scene)
    names, heads, tails = armature.joint_positions(obj, -5, 50)
    stepped_names, stepped = armature.scene_bone_matrices(obj, -5, 50)
    assert names == stepped_names
    for fast, slow in zip((heads, tails), armature.heads_and_tails(obj, names, stepped),
                          strict=True):
        assert fast.shape == (56, 4, 3)
        assert float(np.linalg.norm(fast - slow, axis=-1).max()) < 1e-5


def test_motion_and_joints_sampled_once_are_those_read_apart(scene):
    """The motion and the joint positions of one armature sharing their sampled rotations
    (as the synthesis reads its inputs) are those each reads alone, on any frames; a range
    of other frames is sampled again, not taken from the first."""
    obj = chain(scene)
    sampled = {}
    motion = armature.read_motion(obj, 1, 40, sampled=sampled)
    names, heads, tails = armature.joint_positions(obj, 1, 40, sampled=sampled)
    assert len(sampled) == len(NAMES)
    assert np.array_equal(motion.values, armature.read_motion(obj, 1, 40).values)
    alone = armature.joint_positions(obj, 1, 40)
    assert names == alone[0]
    assert np.array_equal(heads, alone[1]) and np.array_equal(tails, alone[2])
    _, later, _ = armature.joint_positions(obj, 5, 30, sampled=sampled)
    assert np.array_equal(later, armature.joint_positions(obj, 5, 30)[1])
    assert len(sampled) == 2 * len(NAMES)


def test_live_constraints_are_evaluated_by_blender(scene):
    obj = chain(scene)
    target = bpy.data.objects.new("Target", None)
    scene.collection.objects.link(target)
    target.location = (1.5, -1.0, 0.0)
    ik = obj.pose.bones["b3"].constraints.new("IK")
    ik.target = target
    assert pose_arrays.pose_matrices(obj, np.arange(1, 11)) is None
    _, matrices = armature.bone_matrices(obj, 1, 10)
    _, stepped = armature.scene_bone_matrices(obj, 1, 10)
    np.testing.assert_allclose(matrices, stepped)
    ik.enabled = False  # as the footskate cleanup leaves its helpers once baked
    assert worst_gap_m(obj, 1, 10) < 1e-5


def test_bulk_curve_samples_equal_blender_evaluation(scene):
    obj = chain(scene)
    curves = list(animation.fcurves(obj.animation_data.action, obj))
    frames = np.concatenate([np.arange(-5.0, 50.0), np.linspace(-3.3, 47.9, 211)])
    curve = curves[0]
    kinds = ["LINEAR", "CONSTANT", "BEZIER", "LINEAR", "SINE", "BEZIER", "CONSTANT"]
    for point, kind in zip(curve.keyframe_points, kinds, strict=True):
        point.interpolation = kind
    curves[1].extrapolation = "LINEAR"
    for point in curves[2].keyframe_points:
        point.handle_left_type = point.handle_right_type = "AUTO_CLAMPED"
    curves[2].update()
    assert curves[3].keyframe_points[0].interpolation == "BEZIER"
    for fcurve in curves:
        expected = [fcurve.evaluate(f) for f in frames]
        np.testing.assert_allclose(animation.sample_curve(fcurve, frames), expected, atol=1e-6)
