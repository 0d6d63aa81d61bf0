"""Export an armature's motion as a Y-up BVH file through Blender's own exporter."""

import bpy
from bpy.props import StringProperty
from bpy_extras.io_utils import ExportHelper

from ..gait_analogy.errors import GaitAnalogyError
from ..scene import armature, files
from .polls import active_animated_armature


class GAIT_OT_export_bvh(bpy.types.Operator, ExportHelper):
    """Export the active armature's action as BVH (Y-up, its bone names and hierarchy)"""

    bl_idname = "gait.export_bvh"
    bl_label = "Export Gait (.bvh)"
    bl_options = {"REGISTER"}

    filename_ext = ".bvh"
    filter_glob: StringProperty(default="*.bvh", options={"HIDDEN"})

    @classmethod
    def poll(cls, context):
        return active_animated_armature(cls, context, "export")

    def execute(self, context):
        obj = context.active_object
        try:
            motion = armature.read_motion(obj)
            files.export_bvh(obj, self.filepath, motion.fps, motion.frames)
        except (GaitAnalogyError, OSError) as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        self.report({"INFO"}, f"Exported {obj.name} to {self.filepath}")
        return {"FINISHED"}


classes = (GAIT_OT_export_bvh,)
