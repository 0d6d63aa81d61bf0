"""With Blender's BVH add-on turned off, BVH import and export say how to turn it on."""

from pathlib import Path

import addon_utils
import bpy
import pytest
from gait_analogy_extension.gait_analogy import GaitAnalogyError, skeleton
from gait_analogy_extension.scene import armature, captures, files

from tools.made_up_dogs import synthetic

SAMPLES = Path(__file__).resolve().parents[2] / "samples"


@pytest.fixture
def bvh_addon_off(scene):
    addon_utils.disable("io_anim_bvh")
    yield
    addon_utils.enable("io_anim_bvh")
    assert hasattr(bpy.types, "IMPORT_ANIM_OT_bvh")


def test_importing_a_bvh_names_the_file_and_the_add_on_to_enable(bvh_addon_off):
    path = SAMPLES / "labrador_healthy.bvh"
    with pytest.raises(GaitAnalogyError) as refused:
        captures.import_motion_file(bpy.context, path, report=print)
    message = str(refused.value)
    assert message.startswith(f"{path}: cannot import it: Blender's BVH add-on (io_anim_bvh)")
    assert "Edit > Preferences > Add-ons" in message
    assert "BioVision Motion Capture (BVH) format" in message
    assert len(bpy.data.objects) == 0


def test_the_export_button_is_grey_and_says_why(bvh_addon_off, scene, tmp_path):
    breed = synthetic.breed("labrador")
    obj = armature.create_armature(bpy.context, scene.collection, "Lab",
                                   skeleton.canine(breed.proportions),
                                   synthetic.walk(breed, strides=1))
    bpy.context.view_layer.objects.active = obj
    with pytest.raises(RuntimeError, match=r"io_anim_bvh\) is disabled: enable"):
        bpy.ops.gait.export_bvh(filepath=str(tmp_path / "lab.bvh"))
    with pytest.raises(GaitAnalogyError, match="cannot export it: Blender's BVH add-on"):
        files.export_bvh(bpy.context, obj, tmp_path / "lab.bvh", 60.0, 10)
    assert not (tmp_path / "lab.bvh").exists()
