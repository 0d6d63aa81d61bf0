"""The Gait sidebar panel, its lists of A, A', B, and registration."""

import bpy
import pytest
from gait_analogy_extension.gait_analogy import skeleton, synthetic
from gait_analogy_extension.properties import chosen
from gait_analogy_extension.scene import armature
from gait_analogy_extension.scene.keys import RESULT_KEY

import batch


def add_dog(scene, name, condition=None):
    breed = synthetic.breed("labrador")
    motion = synthetic.walk(breed, strides=2)
    if condition:
        motion = synthetic.apply_condition(motion, synthetic.condition(condition), breed)
    return armature.create_armature(bpy.context, scene.collection, name,
                                    skeleton.canine(breed.proportions), motion)


def test_the_panel_lives_in_the_gait_tab(scene):
    panel = bpy.types.VIEW3D_PT_gait_analogy
    assert (panel.bl_space_type, panel.bl_region_type, panel.bl_category) == (
        "VIEW_3D", "UI", "Gait")


def test_roles_are_filled_from_the_selection_and_synthesis_runs_from_them(scene):
    dogs = {name: add_dog(scene, name, cond) for name, cond in
            (("Lab", None), ("Lab HD", "hip_dysplasia"), ("Other Lab", None))}
    with pytest.raises(RuntimeError, match="poll"):
        bpy.ops.gait.role_add(role="healthy")  # nothing selected: the button is grey
    for role, name in (("healthy", "Lab"), ("affected", "Lab HD"), ("target", "Other Lab")):
        for obj in scene.objects:
            obj.select_set(obj == dogs[name])
        assert bpy.ops.gait.role_add(role=role) == {"FINISHED"}
    settings = scene.gait_analogy
    assert [chosen(settings, r) for r in ("healthy", "affected", "target")] == [
        ["Lab"], ["Lab HD"], ["Other Lab"]]
    assert settings.healthy[0].gait.startswith("lateral-sequence walk, 2.0 strides"), (
        settings.healthy[0].gait)
    bpy.ops.gait.synthesize(healthy="Lab", affected="Lab HD", target="Other Lab")
    assert [o.name for o in bpy.data.objects if RESULT_KEY in o] == ["Other Lab as Lab HD"]
    bpy.ops.gait.role_remove(role="target", index=0)
    assert chosen(settings, "target") == []


def test_unregister_leaves_nothing_behind_and_register_again_works(scene):
    module = batch.load_extension()
    module.unregister()
    try:
        assert not hasattr(bpy.types.Scene, "gait_analogy")
        assert not hasattr(bpy.types, "GAIT_OT_synthesize")
    finally:
        module.register()
    assert hasattr(bpy.types, "GAIT_OT_synthesize")
