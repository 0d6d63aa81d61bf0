"""Armatures to and from core motions, and BVH through Blender's own importer and exporter."""

import bpy
import numpy as np
from gait_analogy_extension.gait_analogy import skeleton
from gait_analogy_extension.scene import armature, files

from tools.made_up_dogs import synthetic


def lab():
    dog = synthetic.breed("labrador")
    return skeleton.canine(dog.proportions), synthetic.walk(dog, strides=2)


def test_an_armature_plays_the_motion_it_was_built_from(scene):
    skel, motion = lab()
    obj = armature.create_armature(bpy.context, scene.collection, "Lab", skel, motion)
    names, heads, _ = armature.joint_positions(obj, 1, motion.frames)
    positions, _ = skeleton.forward_kinematics(skel, motion)
    expected = positions[:, [skel.index(n) for n in names]]
    assert np.abs(heads - expected).max() < 1e-5
    back = armature.read_motion(obj)
    order = [back.index(n) for n in motion.dof_names]
    assert np.abs(back.values[:, order] - motion.values).max() < 0.5  # degrees, metres


def test_bvh_round_trip_keeps_names_hierarchy_rate_and_motion(scene, tmp_path):
    skel, motion = lab()
    obj = armature.create_armature(bpy.context, scene.collection, "Lab", skel, motion)
    path = files.export_bvh(bpy.context, obj, tmp_path / "lab.bvh", 60.0, motion.frames)
    text = path.read_text()
    assert "ROOT pelvis" in text and "Frame Time: 0.016667" in text
    imported = files.import_bvh(bpy.context, path)
    assert [b.name for b in imported.data.bones] == [b.name for b in obj.data.bones]
    assert all((b.parent and b.parent.name) == (obj.data.bones[b.name].parent and
                                                 obj.data.bones[b.name].parent.name)
               for b in imported.data.bones)
    assert imported[armature.FPS_KEY] == 60.0
    _, original, _ = armature.joint_positions(obj, 1, motion.frames)
    _, again, _ = armature.joint_positions(imported, 1, motion.frames)
    assert np.abs(original - again).max() * 100 < 0.01  # cm


def test_a_file_that_is_not_bvh_is_refused_by_name(scene, tmp_path):
    bad = tmp_path / "notes.bvh"
    bad.write_text("HIERARCHY\nthis is not a skeleton\n")
    try:
        files.import_bvh(bpy.context, bad)
    except ValueError as error:
        assert "notes.bvh" in str(error)
    else:
        raise AssertionError("a broken BVH file was accepted")


def test_the_export_operator_writes_the_active_armature(scene, tmp_path):
    import bpy

    skel, motion = lab()
    obj = armature.create_armature(bpy.context, scene.collection, "Lab", skel, motion)
    bpy.context.view_layer.objects.active = obj
    path = tmp_path / "out.bvh"
    assert bpy.ops.gait.export_bvh(filepath=str(path)) == {"FINISHED"}
    assert f"Frames: {motion.frames}" in path.read_text()
    bpy.context.view_layer.objects.active = None
    assert not bpy.ops.gait.export_bvh.poll()


def test_an_export_keeps_what_constraints_on_other_objects_add(scene, tmp_path):
    """The exporter steps a scene of its own; a Copy Location onto an animated empty of the
    user's scene still moves the exported root (by the empty's 30 cm along X)."""
    import bpy

    skel, motion = lab()
    obj = armature.create_armature(bpy.context, scene.collection, "Lab", skel, motion)
    empty = bpy.data.objects.new("lead", None)
    scene.collection.objects.link(empty)
    for frame, x in ((1, 0.0), (motion.frames, 0.3)):
        empty.location = (x, 0.0, 0.0)
        empty.keyframe_insert("location", frame=frame)
    plain = _root_positions(
        files.export_bvh(bpy.context, obj, tmp_path / "plain.bvh", 60.0, motion.frames))
    follow = obj.pose.bones[skel.root].constraints.new("COPY_LOCATION")
    follow.target, follow.use_offset = empty, True
    led = _root_positions(
        files.export_bvh(bpy.context, obj, tmp_path / "led.bvh", 60.0, motion.frames))
    moved = led - plain  # BVH is Y-up: Blender's X stays X
    assert np.abs(moved[0]).max() < 1e-4
    assert abs(moved[-1, 0] - 0.3) < 1e-4 and np.abs(moved[-1, 1:]).max() < 1e-4
    assert len(bpy.data.scenes) == 1


def _root_positions(path):
    """(frames, 3) root positions of a BVH file written by the exporter."""
    lines = path.read_text().split("MOTION")[1].strip().splitlines()[2:]
    return np.array([[float(v) for v in line.split()[:3]] for line in lines])
