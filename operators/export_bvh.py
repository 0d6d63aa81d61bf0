"""Export an armature's motion as a Y-up BVH file through Blender's own exporter."""

import bpy
from bpy.props import StringProperty
from bpy_extras.io_utils import ExportHelper

from ..gait_analogy.errors import GaitAnalogyError
from ..scene import armature, files


class GAIT_OT_export_bvh(bpy.types.Operator, ExportHelper):
    """Export the active armature's action as BVH (Y-up, its bone names and hierarchy)"""

    bl_idname = "gait.export_bvh"
    bl_label = "Export Gait (.bvh)"
    bl_options = {"REGISTER"}

    filename_ext = ".bvh"
    filter_glob: StringProperty(default="*.bvh", options={"HIDDEN"})

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        if obj is None or obj.type != "ARMATURE":
            cls.poll_message_set("Make an armature the active object")
            return False
        if obj.animation_data is None or obj.animation_data.action is None:
            cls.poll_message_set("The active armature has no action to export")
            return False
        return True

    def execute(self, context):
        obj = context.active_object
        try:
            motion, _ = armature.read_motion(obj)
            files.export_bvh(obj, self.filepath, motion.fps, motion.frames)
        except (GaitAnalogyError, OSError) as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        self.report({"INFO"}, f"Exported {obj.name} to {self.filepath}")
        return {"FINISHED"}


classes = (GAIT_OT_export_bvh,)
