"""batch.py's one line when an operator fails: its report, or the exception it stopped on."""

import bpy
import pytest

import batch


class TEST_OT_out_of_range(bpy.types.Operator):
    """An operator that stops on an exception, as one with a defect would"""

    bl_idname = "test.out_of_range"
    bl_label = "Out of Range"

    def execute(self, context):
        return [{"FINISHED"}][3]


class TEST_OT_reports(bpy.types.Operator):
    """An operator that reports an error on bad input"""

    bl_idname = "test.reports"
    bl_label = "Reports"

    def execute(self, context):
        self.report({"ERROR"}, "walk.c3d: not a readable C3D file")
        return {"CANCELLED"}


@pytest.fixture
def operators():
    for cls in (TEST_OT_out_of_range, TEST_OT_reports):
        bpy.utils.register_class(cls)
    yield
    for cls in (TEST_OT_out_of_range, TEST_OT_reports):
        bpy.utils.unregister_class(cls)


def test_an_exception_is_named_with_the_operator_not_the_tracebacks_first_line(operators):
    with pytest.raises(batch.BadInput) as raised:
        batch.run_operator(bpy.ops.test.out_of_range)
    message = str(raised.value)
    assert "Traceback" not in message
    assert message.startswith("test.out_of_range stopped on IndexError: list index out of "
                              "range"), message


def test_an_operators_report_is_the_line(operators):
    with pytest.raises(batch.BadInput) as raised:
        batch.run_operator(bpy.ops.test.reports)
    assert str(raised.value) == "walk.c3d: not a readable C3D file"
