"""Baking what Blender evaluates into the action: nothing changes where no constraint acts,
whatever the bones' rotation modes, and a constraint's effect is keyed on the frames asked for
only."""

from pathlib import Path

import bpy
import numpy as np
from gait_analogy_extension.gait_analogy import skeleton
from gait_analogy_extension.scene import animation, armature, files, visual_bake

import batch
from tools.made_up_dogs import synthetic

SAMPLES = Path(batch.ROOT) / "samples"


def rotation_keys(obj):
    """{(data path, index): values} of the rotation curves of ``obj``'s action."""
    keys = {}
    for fcurve in animation.fcurves(obj.animation_data.action, obj):
        if "rotation" in fcurve.data_path:
            co = np.empty(2 * len(fcurve.keyframe_points))
            fcurve.keyframe_points.foreach_get("co", co)
            keys[(fcurve.data_path, fcurve.array_index)] = co[1::2]
    return keys


def bake_every_bone(obj, frames=None):
    first, last = armature.frame_span(obj)
    frames = np.arange(first, last + 1) if frames is None else frames
    visual_bake.bake_rotations(obj, obj.animation_data.action,
                               [pose_bone.name for pose_bone in obj.pose.bones], frames,
                               (first, last))


def test_without_constraints_the_keys_stay_as_they_were(scene):
    dog = synthetic.breed("labrador")
    keyed = armature.create_armature(bpy.context, scene.collection, "Quaternions",
                                     skeleton.canine(dog.proportions),
                                     synthetic.walk(dog, strides=1, fps=60))
    imported = files.import_bvh(bpy.context, SAMPLES / "german_shepherd_healthy.bvh")  # Euler bones
    for obj, modes in ((keyed, {"QUATERNION"}), (imported, {"XYZ", "ZXY", "ZYX", "YXZ"})):
        assert {pose_bone.rotation_mode for pose_bone in obj.pose.bones} <= modes
        before = rotation_keys(obj)
        bake_every_bone(obj)
        after = rotation_keys(obj)
        assert after.keys() == before.keys()
        largest = max(np.abs(after[k] - before[k]).max() for k in before)
        print(f"\n{obj.name}: largest change of a rotation channel {largest:.2e}")
        assert largest < 1e-4  # radians or quaternion components: float32 keys, nothing else
    assert scene.frame_current == 1 and len(bpy.data.scenes) == 1


def test_a_constraint_is_baked_on_the_frames_asked_for(scene):
    dog = synthetic.breed("labrador")
    obj = armature.create_armature(bpy.context, scene.collection, "Lab",
                                   skeleton.canine(dog.proportions),
                                   synthetic.walk(dog, strides=1, fps=60))
    before = rotation_keys(obj)
    pose_bone = obj.pose.bones["shin_L"]
    limit = pose_bone.constraints.new("LIMIT_ROTATION")  # the stifle held at its rest pose
    limit.use_limit_x = limit.use_limit_y = limit.use_limit_z = True
    limit.owner_space = "LOCAL"  # limits of 0: the rest pose relative to its parent
    bake_every_bone(obj, frames=np.arange(10, 20))
    pose_bone.constraints.remove(limit)
    after = rotation_keys(obj)
    path = pose_bone.path_from_id("rotation_quaternion")
    w = after[(path, 0)]
    assert np.allclose(np.abs(w[9:19]), 1.0, atol=1e-5)  # frames 10-19: no rotation at all
    assert not np.allclose(np.abs(before[(path, 0)][9:19]), 1.0, atol=1e-3)
    unchanged = np.ones(len(w), dtype=bool)
    unchanged[9:19] = False
    assert all(np.abs(after[k] - before[k])[unchanged].max() < 1e-6 for k in before)


def test_rotations_read_from_float32_and_sheared_matrices():
    """Pose matrices as Blender gives them (float32) turn into their rotation to within a
    thousandth of a degree; a sheared one (a bone under a parent scaled unevenly) into the
    rotation nearest to it, as before, not into a distorted one."""
    from scipy.spatial.transform import Rotation

    turns = Rotation.from_euler("xyz", np.random.default_rng(3).uniform(-3, 3, (500, 3)))
    stored = turns.as_matrix().astype(np.float32).astype(np.float64)
    shear = np.array([[1.0, 0.3, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    sheared = turns.as_matrix() @ shear
    sheared /= np.linalg.norm(sheared, axis=1, keepdims=True)  # unit columns, as baked
    read = Rotation.from_quat(visual_bake._quaternions(np.concatenate([stored, sheared])))
    nearest = Rotation.from_matrix(sheared)  # scipy orthogonalizes it (SVD)
    off = (read * Rotation.concatenate([turns, nearest]).inv()).magnitude()
    assert np.degrees(off).max() < 1e-3
