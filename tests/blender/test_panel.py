"""The Gait sidebar panel, its lists of A, A', B, and registration."""

import bpy
import numpy as np
import pytest
from gait_analogy_extension.gait_analogy import skeleton
from gait_analogy_extension.properties import ROLES, SETTINGS, GaitSettings, chosen
from gait_analogy_extension.scene import armature
from gait_analogy_extension.scene.keys import RESULT_KEY

import batch
from tests.blender.roles import armatures
from tools.made_up_dogs import synthetic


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
    bpy.ops.gait.synthesize(**armatures("Lab", "Lab HD", "Other Lab"))
    assert [o.name for o in bpy.data.objects if RESULT_KEY in o] == ["Other Lab as Lab HD"]
    bpy.ops.gait.role_remove(role="target", index=0)
    assert chosen(settings, "target") == []


def test_the_panel_and_the_operator_declare_each_setting_once_alike(scene):
    panel = GaitSettings.bl_rna.properties
    operator = bpy.ops.gait.synthesize.get_rna_type().properties
    for name in SETTINGS:
        a, b = panel[name], operator[name]
        assert a.description and (a.name, a.description, a.type) == (b.name, b.description, b.type)
        for limit in ("default", "default_array", "hard_min", "hard_max"):
            assert list(np.ravel(getattr(a, limit, None))) == list(
                np.ravel(getattr(b, limit, None))), (name, limit)
    assert operator["healthy"].type == "COLLECTION"  # names as items, never one joined string


def test_the_panel_runs_the_synthesis_of_armatures_named_with_commas_on_its_settings(scene):
    dogs = {name: add_dog(scene, name, cond) for name, cond in
            (("Dog, left", None), ("Dog, left, HD", "hip_dysplasia"), ("Lab, other", None))}
    for role, name in zip(ROLES, dogs, strict=True):
        for obj in scene.objects:
            obj.select_set(obj == dogs[name])
        bpy.ops.gait.role_add(role=role)
    settings = scene.gait_analogy
    stride = round(60 / synthetic.breed("labrador").stride_frequency)
    # read from the panel, not from the operator's own properties
    settings.healthy_range, settings.affected_range = (1, stride), (1, round(1.1 * stride))
    settings.target_range = (1, stride)
    before = {name: obj.animation_data.action.name for name, obj in dogs.items()}
    assert bpy.ops.gait.synthesize(from_panel=True, target_range=(0, 0)) == {"FINISHED"}
    (b_prime,) = [o for o in bpy.data.objects if RESULT_KEY in o]
    assert b_prime.name == "Lab, other as Dog, left, HD"
    frames = armature.read_motion(b_prime).frames
    assert abs(frames / stride - 1.10) < 0.05, f"one stride of B, 10 % slower: {frames} frames"
    assert {name: obj.animation_data.action.name for name, obj in dogs.items()} == before


def test_unregister_leaves_nothing_behind_and_register_again_works(scene):
    module = batch.load_extension()
    module.unregister()
    try:
        assert not hasattr(bpy.types.Scene, "gait_analogy")
        assert not hasattr(bpy.types, "GAIT_OT_synthesize")
    finally:
        module.register()
    assert hasattr(bpy.types, "GAIT_OT_synthesize")
