"""An operator that fails half-way leaves the file as it was: nothing half-made stays behind.

The failures are made where Blender 4.5 once failed (a keyframe call of Blender's API raising
in the middle of an import or a synthesis) and where the analogy refuses an input after a
first B' was already made.
"""

from pathlib import Path

import bpy
import numpy as np
import pytest
from gait_analogy_extension.gait_analogy import GaitAnalogyError, skeleton
from gait_analogy_extension.scene import animation, armature, synthesis

from tests.blender.roles import armatures
from tools.made_up_dogs import synthetic

SAMPLES = Path(__file__).resolve().parents[2] / "samples"
KINDS = ("objects", "armatures", "actions", "collections")


def file_state(scene):
    """What a failed operator must leave unchanged: the datablocks, keys and timing."""
    keys = {}
    for obj in scene.objects:
        action = obj.animation_data.action if obj.animation_data else None
        for fcurve in animation.fcurves(action, obj) if action is not None else ():
            co = np.empty(2 * len(fcurve.keyframe_points))
            fcurve.keyframe_points.foreach_get("co", co)
            keys[(obj.name, fcurve.data_path, fcurve.array_index)] = co.tolist()
    return {
        "datablocks": {kind: sorted(block.name for block in getattr(bpy.data, kind))
                       for kind in KINDS},
        "markers": sorted((m.name, m.frame) for m in scene.timeline_markers),
        "timing": (scene.render.fps, scene.render.fps_base, scene.frame_start,
                   scene.frame_end),
        "keys": keys,
    }


def fail_on_call(monkeypatch, module, name, call, error):
    """Make ``module.name`` raise ``error`` on its ``call``-th call (from 1)."""
    original = getattr(module, name)
    calls = []

    def failing(*args, **kwargs):
        calls.append(1)
        if len(calls) == call:
            raise error
        return original(*args, **kwargs)

    monkeypatch.setattr(module, name, failing)
    return calls


def dog(scene, name, condition=None, breed_name="labrador"):
    breed = synthetic.breed(breed_name)
    motion = synthetic.walk(breed, strides=2)
    if condition:
        motion = synthetic.apply_condition(motion, synthetic.condition(condition), breed)
    return armature.create_armature(bpy.context, scene.collection, name,
                                    skeleton.canine(breed.proportions), motion)


@pytest.fixture
def dogs(scene):
    """A healthy Labrador, one with hip dysplasia and two German Shepherds, at 24 fps, frames
    10 to 90 (not what a C3D import or a synthesis would set)."""
    made = [dog(scene, "Lab"), dog(scene, "Lab HD", "hip_dysplasia"),
            dog(scene, "GSD", breed_name="german_shepherd"),
            dog(scene, "GSD 2", breed_name="german_shepherd")]
    scene.render.fps, scene.frame_start, scene.frame_end = 24, 10, 90
    return made


def test_a_c3d_import_failing_half_way_leaves_no_empty_and_keeps_the_frame_rate(
        scene, dogs, monkeypatch):
    before = file_state(scene)
    # The 40th F-curve of sampled points (the default): some of the 63 markers' empties are
    # already made and keyed.
    calls = fail_on_call(monkeypatch, animation, "write_samples", 40,
                         RuntimeError("the animation API refused a keyframe"))
    with pytest.raises(RuntimeError, match="refused a keyframe"):
        bpy.ops.gait.import_c3d(filepath=str(SAMPLES / "labrador_healthy.c3d"),
                                frame_rate="SET")
    assert len(calls) == 40
    assert file_state(scene) == before  # no collection, empty or action; 24 fps, 10-90


def test_a_synthesis_failing_after_a_first_result_leaves_no_armature(scene, dogs, monkeypatch):
    before = file_state(scene)
    # Two targets: the second B' is refused once the first is in the scene.
    calls = fail_on_call(monkeypatch, synthesis, "_write_result", 2,
                         GaitAnalogyError("GSD 2: refused for the test"))
    with pytest.raises(RuntimeError, match="GSD 2: refused for the test"):
        bpy.ops.gait.synthesize(**armatures("Lab", "Lab HD", ["GSD", "GSD 2"]))
    assert len(calls) == 2
    assert file_state(scene) == before  # the first B', its bones and action are gone too


def test_a_synthesis_whose_keyframes_fail_leaves_no_armature(scene, dogs, monkeypatch):
    before = file_state(scene)
    fail_on_call(monkeypatch, animation, "write_curve", 5, RuntimeError("no channelbag"))
    with pytest.raises(RuntimeError, match="no channelbag"):
        bpy.ops.gait.synthesize(**armatures("Lab", "Lab HD", "GSD"))
    assert file_state(scene) == before


def test_building_an_armature_failing_half_way_leaves_the_markers_alone(scene, monkeypatch):
    assert bpy.ops.gait.import_c3d(filepath=str(SAMPLES / "labrador_healthy.c3d"),
                                   frame_rate="SET") == {"FINISHED"}
    collection = bpy.data.collections["labrador_healthy"]
    bpy.context.view_layer.active_layer_collection = (
        bpy.context.view_layer.layer_collection.children[collection.name])
    before = file_state(scene)
    fail_on_call(monkeypatch, animation, "write_curve", 3, RuntimeError("no channelbag"))
    with pytest.raises(RuntimeError, match="no channelbag"):
        bpy.ops.gait.build_armature()
    assert file_state(scene) == before
    monkeypatch.undo()
    assert bpy.ops.gait.build_armature() == {"FINISHED"}  # and it works once the API does
    assert len(bpy.data.armatures) == 1


def test_a_refused_synthesis_is_reported_and_adds_nothing(scene, dogs):
    dogs[2].data.bones["head"].name = "skull"
    before = file_state(scene)
    with pytest.raises(RuntimeError, match="do not share their bones"):
        bpy.ops.gait.synthesize(**armatures("Lab", "Lab HD", "GSD"))
    assert file_state(scene) == before


def test_importing_bvh_files_of_which_one_is_bad_leaves_none_behind(scene, dogs, tmp_path):
    (tmp_path / "lab.bvh").write_bytes((SAMPLES / "labrador_healthy.bvh").read_bytes())
    (tmp_path / "notes.bvh").write_text("HIERARCHY\nnot a skeleton\n")
    before = file_state(scene)
    with pytest.raises(RuntimeError, match="notes.bvh"):
        bpy.ops.gait.import_bvh(directory=str(tmp_path),
                                files=[{"name": "lab.bvh"}, {"name": "notes.bvh"}])
    assert file_state(scene) == before  # the good file's armature is not left alone either
