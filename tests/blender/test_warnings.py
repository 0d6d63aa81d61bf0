"""One warning channel: the core returns its warnings, the operators report them and the
scene layer hands them to the ``report`` it is given (batch.py prints them); nothing is printed
behind the user's back."""

import bpy
from gait_analogy_extension.scene import captures

from tests.e2e.conftest import SAMPLES

CAPTURE = SAMPLES / "labrador_healthy.c3d"  # markers hidden for a few frames (L_ISCH, ...)
GAPS = "filled short gaps by cubic spline"


def test_a_warning_of_the_rebuild_reaches_the_operators_report(scene, capfd):
    assert bpy.ops.gait.import_c3d(filepath=str(CAPTURE)) == {"FINISHED"}
    capfd.readouterr()
    assert bpy.ops.gait.build_armature(collection=CAPTURE.stem) == {"FINISHED"}
    shown = capfd.readouterr().out.splitlines()  # Blender prints reports when in background
    assert any(line.startswith(f"Warning: {GAPS}: L_ISCH") for line in shown), shown


def test_the_scene_layer_hands_warnings_to_its_report_and_prints_none(scene, capfd):
    said = []
    obj, _ = captures.import_motion_file(bpy.context, CAPTURE, report=said.append)
    assert obj.type == "ARMATURE"
    assert any(line.startswith(f"{CAPTURE.name}: {GAPS}: ") for line in said), said
    printed = capfd.readouterr()
    assert GAPS not in printed.out + printed.err


def test_a_warning_of_the_c3d_reading_reaches_the_import_report(scene, tmp_path, capfd):
    from gait_analogy_extension.gait_analogy.capture.c3d_file import write_c3d

    path = tmp_path / "blank.c3d"
    write_c3d(path, ["LASI"], [[[float("nan")] * 3]] * 5, 100.0)
    assert bpy.ops.gait.import_c3d(filepath=str(path)) == {"FINISHED"}
    shown = capfd.readouterr().out.splitlines()
    assert any(line.startswith("Warning: blank.c3d: No point in the file is valid")
               for line in shown), shown
