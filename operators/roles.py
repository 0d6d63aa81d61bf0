"""Operators that fill the panel's lists of A, A' and B armatures."""

import bpy
from bpy.props import EnumProperty, IntProperty

from ..properties import ROLE_LABELS, ROLES

_ROLE_ITEMS = [(role, ROLE_LABELS[role], "") for role in ROLES]


def _animated_armatures(objects):
    return [o for o in objects if o.type == "ARMATURE" and o.animation_data
            and o.animation_data.action]


def _any_chosen(cls, context):
    """Poll: some armature is chosen for A, A' or B (else say so on the button)."""
    settings = context.scene.gait_analogy
    if not any(len(getattr(settings, role)) for role in ROLES):
        cls.poll_message_set("No armature chosen yet")
        return False
    return True


class GAIT_OT_role_add(bpy.types.Operator):
    """Add the selected armatures with actions to a role of the analogy"""

    bl_idname = "gait.role_add"
    bl_label = "Add Selected"
    bl_options = {"REGISTER", "UNDO"}

    role: EnumProperty(items=_ROLE_ITEMS)

    @classmethod
    def poll(cls, context):
        if not _animated_armatures(context.selected_objects):
            cls.poll_message_set("Select one or more armatures that have an action")
            return False
        return True

    def execute(self, context):
        from ..scene import gaits  # brings scipy: imported when first used

        items = getattr(context.scene.gait_analogy, self.role)
        present = {item.armature for item in items}
        for obj in _animated_armatures(context.selected_objects):
            if obj not in present:
                item = items.add()
                item.armature = obj
                item.gait = gaits.summary(obj)
        return {"FINISHED"}


class GAIT_OT_role_remove(bpy.types.Operator):
    """Remove an armature from a role of the analogy"""

    bl_idname = "gait.role_remove"
    bl_label = "Remove"
    bl_options = {"REGISTER", "UNDO"}

    role: EnumProperty(items=_ROLE_ITEMS)
    index: IntProperty(min=0)

    @classmethod
    def poll(cls, context):
        return _any_chosen(cls, context)

    def execute(self, context):
        items = getattr(context.scene.gait_analogy, self.role)
        if self.index < len(items):
            items.remove(self.index)
        return {"FINISHED"}


class GAIT_OT_analyse_gaits(bpy.types.Operator):
    """Find again the footfall pattern and strides of every chosen armature"""

    bl_idname = "gait.analyse_gaits"
    bl_label = "Analyse Gaits"
    bl_options = {"REGISTER"}

    @classmethod
    def poll(cls, context):
        return _any_chosen(cls, context)

    def execute(self, context):
        from ..scene import gaits

        settings = context.scene.gait_analogy
        for role in ROLES:
            for item in getattr(settings, role):
                if item.armature is not None:
                    item.gait = gaits.summary(item.armature)
        return {"FINISHED"}


classes = (GAIT_OT_role_add, GAIT_OT_role_remove, GAIT_OT_analyse_gaits)
