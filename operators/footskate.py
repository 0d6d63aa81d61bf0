"""The footskate cleanup operator: hold the active armature's paws still during their plants.

Headless, as the last step of a synthesis::

    bpy.context.view_layer.objects.active = b_prime  # the new B' armature
    bpy.ops.gait.clean_footskate()  # or paws="LH=LeftFoot,LF=LeftHand,RH=...,RF=..."
"""

import bpy
from bpy.props import BoolProperty, FloatProperty, StringProperty

from ..scene.keys import FOOTSKATE_KEY, PLANTS_KEY
from .guard import all_or_nothing
from .polls import active_animated_armature


class GAIT_OT_clean_footskate(bpy.types.Operator):
    """Hold each paw still while it is planted (IK on the limb chains, baked into the action)"""

    bl_idname = "gait.clean_footskate"
    bl_label = "Clean Footskate"
    bl_options = {"REGISTER", "UNDO"}

    paws: StringProperty(
        name="Paw Bones",
        description="Optional: LH=bone,LF=bone,RH=bone,RF=bone; by default the paws are found "
        "as the chain ends that stand still on the ground while the dog moves",
    )
    blend: FloatProperty(
        name="Blend Time", default=0.1, min=0.0, max=1.0, unit="TIME_ABSOLUTE",
        description="Seconds over which each hold eases in before and out after the plant "
        "(longer where the paw was held far from its animated path)",
    )
    keep_helpers: BoolProperty(
        name="Keep Helpers",
        description="Keep the plant targets, poles and IK constraints (disabled) to edit them",
    )

    @classmethod
    def poll(cls, context):
        if not active_animated_armature(cls, context, "clean"):
            return False
        if context.mode not in {"OBJECT", "POSE"}:
            cls.poll_message_set("Leave edit mode first")
            return False
        return True

    @all_or_nothing
    def execute(self, context):
        from ..gait_analogy.gait.paws import parse_paws
        from ..scene import footskate  # brings scipy: imported when first used

        obj = context.active_object
        paws = parse_paws(self.paws) if self.paws.strip() else None
        result = footskate.clean_footskate(context, obj, paws=paws, blend=self.blend,
                                           keep_helpers=self.keep_helpers)
        summary = result.summary()
        obj[FOOTSKATE_KEY] = summary
        obj[PLANTS_KEY] = result.ranges()
        for paw, ranges in result.ranges().items():
            self.report({"INFO"}, f"{paw} planted on frames {ranges}")
        self.report({"INFO"}, f"{obj.name}: {summary}")
        return {"FINISHED"}


classes = (GAIT_OT_clean_footskate,)
