"""BVH captures in any unit become armatures in metres: by the skeleton's size, or as told."""

import bpy
import pytest
from gait_analogy_extension.gait_analogy import GaitAnalogyError
from gait_analogy_extension.scene import armature, files

from tests.conftest import shared_path
from tests.e2e.conftest import SAMPLES


def test_the_shared_real_dog_in_centimetres_is_read_in_metres_with_a_note(scene):
    notes = []
    obj = files.import_bvh(bpy.context, shared_path("dog-captures", "D1_008_KAN01_001.bvh"),
                           report=notes.append)
    reach = armature.reach(obj)
    assert 0.5 < reach < 1.0, f"the real dog reaches {reach:.2f} m from its hips"
    assert len(notes) == 1 and "read in centimetres" in notes[0], notes
    hips = float(armature.read_motion(obj).curve("Hips.loc_z").mean())
    assert 0.2 < hips < 0.6, f"the hips are {hips:.2f} m high"


def test_a_told_unit_is_taken_as_it_is(scene):
    path = SAMPLES / "labrador_healthy.bvh"
    notes = []
    metres = armature.reach(files.import_bvh(bpy.context, path, report=notes.append))
    inches = armature.reach(files.import_bvh(bpy.context, path, unit="in", report=notes.append))
    assert inches == pytest.approx(metres * 0.0254, rel=1e-6)
    assert notes == []


def test_an_unknown_unit_is_refused_by_name(scene):
    with pytest.raises(GaitAnalogyError, match="unknown unit 'furlong'"):
        files.import_bvh(bpy.context, SAMPLES / "labrador_healthy.bvh", unit="furlong")


def test_the_panel_imports_bvh_in_the_unit_chosen(scene):
    import bpy

    result = bpy.ops.gait.import_bvh(filepath=str(SAMPLES / "labrador_healthy.bvh"), unit="cm")
    assert result == {"FINISHED"}
    obj = next(o for o in bpy.data.objects if o.type == "ARMATURE")
    assert armature.reach(obj) == pytest.approx(0.01 * 1.0055, rel=0.01)
