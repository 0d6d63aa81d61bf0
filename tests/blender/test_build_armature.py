"""Build armature: a marker collection in, a 23-bone armature with its baked action out."""

from pathlib import Path

import bpy
import numpy as np
import pytest
from gait_analogy_extension.gait_analogy import skeleton
from gait_analogy_extension.gait_analogy.capture import skeleton_from_markers
from gait_analogy_extension.scene import animation, armature, keys

from tools.made_up_dogs import synthetic
from tools.made_up_dogs import synthetic_markers as sm

FPS = 50


def marker_collection(scene, name, labels, positions, first_frame=1):
    """One empty per marker keyed on the frames it is seen (NaN: no key), as the C3D
    importer makes them."""
    collection = bpy.data.collections.new(name)
    scene.collection.children.link(collection)
    frames = first_frame + np.arange(len(positions), dtype=np.float64)
    for i, label in enumerate(labels):
        empty = bpy.data.objects.new(label, None)
        collection.objects.link(empty)
        action = animation.new_action(empty, f"{name}: {label}")
        for axis in range(3):
            animation.write_curve(action, empty, "location", axis, frames,
                                  positions[:, i, axis])
    return collection


def keys_of(collection):
    out = {}
    for obj in collection.objects:
        for fcurve in animation.fcurves(obj.animation_data.action, obj):
            co = np.empty(2 * len(fcurve.keyframe_points))
            fcurve.keyframe_points.foreach_get("co", co)
            out[(obj.name, fcurve.array_index)] = co
    return out


@pytest.fixture
def labrador_markers(scene):
    scene.render.fps = FPS
    dog = synthetic.breed("labrador")
    motion = synthetic.walk(dog, strides=2, fps=FPS)
    labels, positions = sm.place_markers(dog.proportions, motion, sm.measurements_of(dog),
                                         seed=2)
    positions[30:35, list(labels).index("L_LEPIF")] = np.nan  # 0.1 s: filled
    collection = marker_collection(scene, "rex", labels, positions, first_frame=11)
    return dog, motion, collection


def test_build_armature_bakes_the_dog_and_leaves_the_markers(scene, labrador_markers):
    dog, motion, collection = labrador_markers
    before = keys_of(collection)
    assert sum(len(k) for (name, _), k in before.items() if name == "L_LEPIF") == 3 * 2 * 95
    bpy.context.view_layer.active_layer_collection = \
        bpy.context.view_layer.layer_collection.children["rex"]
    assert bpy.ops.gait.build_armature.poll()
    assert bpy.ops.gait.build_armature() == {"FINISHED"}

    obj = bpy.data.objects["rex skeleton"]
    truth = skeleton.canine(dog.proportions)
    parents = {b.name: b.parent.name if b.parent else None for b in obj.data.bones}
    assert parents == {joint: truth.joints[p] if p >= 0 else None
                       for joint, p in zip(truth.joints, truth.parents, strict=True)}
    action = obj.animation_data.action
    assert tuple(action.frame_range) == (11.0, 10.0 + motion.frames)

    names, heads, _ = armature.joint_positions(obj, 11, 10 + motion.frames)
    expected, _ = skeleton.forward_kinematics(truth, motion)
    expected = expected[:, [truth.index(name) for name in names]]
    error = np.linalg.norm(heads - expected, axis=2)
    assert np.sqrt(np.mean(error**2)) < 0.006, f"{1000 * np.sqrt(np.mean(error**2)):.1f} mm"

    back = armature.read_motion(obj)
    thigh = back.curve("thigh_L.rot_y") - motion.curve("thigh_L.rot_y")
    assert np.sqrt(np.mean(thigh**2)) < 2.0
    assert keys_of(collection).keys() == before.keys()
    assert all(np.array_equal(keys_of(collection)[k], v) for k, v in before.items())
    assert "rex skeleton" not in collection.objects


def test_measurements_come_from_the_json_beside_the_imported_file(scene, tmp_path):
    scene.render.fps = 100
    path = tmp_path / "lab.c3d"
    sm.write_sample(path, "labrador", strides=1.5, seed=7)
    reference, _, _ = skeleton_from_markers.motion_from_c3d(path)
    labels, positions, _, _, _ = skeleton_from_markers.read_markers(path)
    collection = marker_collection(scene, "lab", labels, positions)
    for obj in collection.objects:
        obj[keys.SOURCE_KEY] = str(path)
    assert bpy.ops.gait.build_armature(collection="lab") == {"FINISHED"}
    bones = bpy.data.objects["lab skeleton"].data.bones
    rest = reference.rest_positions()
    heads = np.array([bones[joint].head_local for joint in reference.joints])
    assert np.abs(heads - rest).max() < 1e-5  # m: the same measurements (estimates differ)


def test_a_collection_without_the_protocol_is_refused(scene):
    rng = np.random.default_rng(0)
    labels = ["LASI", "RASI", "LKNE", "RKNE"]
    collection = marker_collection(scene, "human", labels, rng.normal(size=(20, 4, 3)))
    with pytest.raises(RuntimeError, match="none of the canine protocol's markers"):
        bpy.ops.gait.build_armature(collection=collection.name)
    assert not [o for o in bpy.data.objects if o.type == "ARMATURE"]


def test_poll_wants_a_marker_collection_and_the_active_one_is_read(scene):
    assert not bpy.ops.gait.build_armature.poll()
    marker_collection(scene, "rex", ["L_GRTRO"], np.zeros((5, 1, 3)))
    assert bpy.ops.gait.build_armature.poll()
    bpy.context.view_layer.active_layer_collection = bpy.context.view_layer.layer_collection
    with pytest.raises(RuntimeError, match="holds no marker empties"):
        bpy.ops.gait.build_armature()


@pytest.mark.parametrize("frame_rate, scene_fps, keys", [
    ("SET", 24, "CAPTURE"), ("KEEP", 50, "CAPTURE"), ("SET", 24, "SAMPLES"),
    ("KEEP", 50, "SCENE")])
def test_a_bundled_capture_imported_then_built(scene, frame_rate, scene_fps, keys):
    scene.render.fps = scene_fps
    path = Path(__file__).resolve().parents[2] / "samples" / "labrador_hip_dysplasia.c3d"
    assert bpy.ops.gait.import_c3d(filepath=str(path), frame_rate=frame_rate,
                                   keys=keys) == {"FINISHED"}
    layers = bpy.context.view_layer.layer_collection.children
    bpy.context.view_layer.active_layer_collection = layers["labrador_hip_dysplasia"]
    assert bpy.ops.gait.build_armature() == {"FINISHED"}
    obj = bpy.data.objects["labrador_hip_dysplasia skeleton"]
    fps = scene.render.fps / scene.render.fps_base
    assert fps == (100.0 if frame_rate == "SET" else 50.0)
    motion = armature.read_motion(obj)
    dog = synthetic.breed("labrador")
    truth = synthetic.apply_condition(synthetic.walk(dog, strides=3, fps=fps),
                                      synthetic.condition("hip_dysplasia"), dog)
    assert abs(motion.frames - truth.frames) <= 1
    frames = min(motion.frames, truth.frames)
    error = motion.curve("thigh_L.rot_y")[:frames] - truth.curve("thigh_L.rot_y")[:frames]
    assert np.sqrt(np.mean(error**2)) < 2.0, f"{np.sqrt(np.mean(error**2)):.2f} deg"


def test_gaps_of_sampled_markers_are_gaps(scene, tmp_path):
    """Sampled points run across a gap; the keyed visibility marks it, and it stays a gap."""
    from gait_analogy_extension.gait_analogy.capture import c3d_file
    from gait_analogy_extension.scene import marker_collection

    positions = np.random.default_rng(3).uniform(0, 1, (100, 2, 3))
    positions[40:60, 1] = np.nan
    c3d_file.write_c3d(tmp_path / "gap.c3d", ["L_GRTRO", "R_GRTRO"], positions, 50.0)
    scene.render.fps = 50
    bpy.ops.gait.import_c3d(filepath=str(tmp_path / "gap.c3d"), keys="SAMPLES")
    collection = bpy.data.collections["gap"]
    labels, read, first, _ = marker_collection.read_marker_collection(
        collection.name, list(collection.objects))
    assert labels == ["L_GRTRO", "R_GRTRO"] and first == 1
    assert np.isnan(read[40:60, 1]).all() and np.isfinite(read[:40, 1]).all()
    np.testing.assert_allclose(read[60:, 1], positions[60:, 1], atol=1e-6)
    np.testing.assert_allclose(read[:, 0], positions[:, 0], atol=1e-6)
