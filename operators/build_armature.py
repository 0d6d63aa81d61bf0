"""Build armature: the canine skeleton and its baked motion from a marker collection.

The work is :func:`scene.marker_collection.build_armature`, imported when the operator runs (it
brings scipy), so that registering the extension imports none of it.
"""

import bpy
from bpy.props import StringProperty

from ..gait_analogy.errors import GaitAnalogyError
from .guard import all_or_nothing
from .polls import marker_empties


class GAIT_OT_build_armature(bpy.types.Operator):
    """Build the dog's 23-joint armature and its baked motion from a marker collection"""

    bl_idname = "gait.build_armature"
    bl_label = "Build Armature"
    bl_options = {"REGISTER", "UNDO"}

    collection: StringProperty(
        name="Markers", description="Marker collection to read (the active one if empty)")

    @classmethod
    def poll(cls, context):
        if not any(marker_empties(c) for c in bpy.data.collections):
            cls.poll_message_set("Import a C3D capture first: it makes a marker collection")
            return False
        return True

    @all_or_nothing
    def execute(self, context):
        from ..scene.marker_collection import build_armature

        collection = (bpy.data.collections.get(self.collection) if self.collection
                      else context.collection)
        if collection is None:
            raise GaitAnalogyError(f"there is no collection named {self.collection!r}")
        empties = marker_empties(collection)
        if not empties:
            raise GaitAnalogyError(f"collection {collection.name!r} holds no marker empties; "
                                   "make a marker collection active")
        obj, result = build_armature(context, collection.name, empties)
        for warning in result.warnings:
            self.report({"WARNING"}, warning)
        self.report({"INFO"}, f"Built {obj.name}: {len(result.skeleton.joints)} bones, "
                              f"{result.motion.frames} frames")
        return {"FINISHED"}


classes = (GAIT_OT_build_armature,)
