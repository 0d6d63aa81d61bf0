"""Export an armature's motion as a Y-up BVH file through Blender's own exporter."""

import bpy
from bpy.props import StringProperty
from bpy_extras.io_utils import ExportHelper

from ..gait_analogy.errors import GaitAnalogyError
from ..scene import bvh_addon
from .guard import all_or_nothing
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
        problem = bvh_addon.disabled("export")
        if problem is not None:
            cls.poll_message_set(problem)
            return False
        return active_animated_armature(cls, context, "export")

    @all_or_nothing
    def execute(self, context):
        from ..scene import armature, files  # bring scipy: imported when first used

        obj = context.active_object
        try:
            motion = armature.read_motion(obj)
            files.export_bvh(context, obj, self.filepath, motion.fps, motion.frames)
        except OSError as error:
            raise GaitAnalogyError(f"{self.filepath}: {error}") from None
        self.report({"INFO"}, f"Exported {obj.name} to {self.filepath}")
        return {"FINISHED"}


classes = (GAIT_OT_export_bvh,)
