"""Scene functions leave the user's scene settings as they were: frame rate, current frame,
selection, active object and mode, after an export or import and after one that fails."""

import bpy
import pytest
from gait_analogy_extension.gait_analogy import GaitAnalogyError, skeleton
from gait_analogy_extension.scene import armature, captures, files, footskate

from tests.e2e.conftest import SAMPLES
from tools.made_up_dogs import synthetic


def settings(context):
    """What the user set in the scene and would notice changed."""
    scene = context.scene
    return {"fps": (scene.render.fps, scene.render.fps_base), "frame": scene.frame_current,
            "range": (scene.frame_start, scene.frame_end), "mode": context.mode,
            "active": context.view_layer.objects.active,
            "selected": {obj.name for obj in context.view_layer.objects if obj.select_get()}}


@pytest.fixture
def users_scene(scene):
    """A scene at 25 fps on frame 7, with an armature and an empty of the user's, the empty
    active and both selected."""
    breed = synthetic.breed("labrador")
    obj = armature.create_armature(bpy.context, scene.collection, "Lab",
                                   skeleton.canine(breed.proportions),
                                   synthetic.walk(breed, strides=1))
    empty = bpy.data.objects.new("Marker", None)
    scene.collection.objects.link(empty)
    scene.render.fps, scene.render.fps_base = 25, 1.0
    scene.frame_set(7)
    obj.select_set(True)
    empty.select_set(True)
    bpy.context.view_layer.objects.active = empty
    return obj


def test_exporting_a_bvh_leaves_the_scene_as_it_was(users_scene, tmp_path):
    before = settings(bpy.context)
    path = files.export_bvh(bpy.context, users_scene, tmp_path / "lab.bvh", 60.0, 20)
    assert "Frame Time: 0.016667" in path.read_text()  # the file's rate, not the scene's
    assert settings(bpy.context) == before
    assert before["fps"] == (25, 1.0) and before["frame"] == 7


def test_a_failed_bvh_export_leaves_the_scene_as_it_was(users_scene, tmp_path):
    blocker = tmp_path / "not a folder"
    blocker.write_text("a file where the export's folder would be")
    before = settings(bpy.context)
    with pytest.raises((OSError, RuntimeError)):
        files.export_bvh(bpy.context, users_scene, blocker / "lab.bvh", 60.0, 20)
    assert settings(bpy.context) == before
    assert len(bpy.data.scenes) == 1 and {o.name for o in bpy.data.objects} == {"Lab", "Marker"}


def test_importing_a_bvh_keeps_the_scene_rate_range_and_frame(users_scene):
    before = settings(bpy.context)
    obj = files.import_bvh(bpy.context, SAMPLES / "labrador_healthy.bvh")
    after = settings(bpy.context)
    assert obj[armature.FPS_KEY] != 25  # the file's own rate is kept on the object
    for kept in ("fps", "frame", "range", "mode"):
        assert after[kept] == before[kept]
    assert after["active"] == obj  # as Blender's importer leaves a new armature


def test_a_failed_import_leaves_the_scene_as_it_was(users_scene, tmp_path):
    bad = tmp_path / "bad.bvh"
    bad.write_text("HIERARCHY\nROOT pelvis\n{\n")
    before = settings(bpy.context)
    with pytest.raises(GaitAnalogyError, match="bad.bvh"):
        captures.import_motion_file(bpy.context, bad, report=print)
    assert settings(bpy.context) == before


def test_building_an_armature_keeps_the_users_mode_and_active_object(users_scene):
    bpy.context.view_layer.objects.active = users_scene
    bpy.ops.object.mode_set(mode="POSE")
    before = settings(bpy.context)
    obj, _ = captures.import_motion_file(bpy.context, SAMPLES / "labrador_healthy.c3d",
                                         report=lambda _line: None)
    assert obj.type == "ARMATURE" and len(obj.data.bones) > 10
    assert settings(bpy.context) == before
    assert before["mode"] == "POSE" and before["active"] == users_scene


def test_the_footskate_cleanup_keeps_the_scene_frame_rate_and_selection(users_scene):
    breed = synthetic.breed("labrador")
    motion = synthetic.walk(breed, strides=3, fps=60)
    dog = armature.create_armature(bpy.context, bpy.context.scene.collection, "Lab walking",
                                   skeleton.canine(breed.proportions), motion)
    dog[armature.FPS_KEY] = motion.fps
    before = settings(bpy.context)
    result = footskate.clean_footskate(bpy.context, dog)
    assert len(result.plants) == 4 and all(len(p) >= 2 for p in result.plants.values())
    assert settings(bpy.context) == before
