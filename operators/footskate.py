"""The footskate cleanup operator: hold the active armature's paws still during their plants.

Headless, as the last step of a synthesis::

    bpy.context.view_layer.objects.active = b_prime  # the new B' armature
    bpy.ops.gait.clean_footskate()                    # or with paws="LeftFoot,RightFoot,..."
"""

import bpy
from bpy.props import BoolProperty, FloatProperty, StringProperty

from .guard import all_or_nothing
from .polls import active_animated_armature

RESULT_KEY = "gait_footskate"  # object property: the last cleanup's summary
PLANTS_KEY = "gait_footplants"  # object property: per paw bone, its plants' frame ranges


class GAIT_OT_clean_footskate(bpy.types.Operator):
    """Hold each paw still while it is planted (IK on the limb chains, baked into the action)"""

    bl_idname = "gait.clean_footskate"
    bl_label = "Clean Footskate"
    bl_options = {"REGISTER", "UNDO"}

    paws: StringProperty(
        name="Paw Bones",
        description="Paw bone names, comma-separated; empty: the canine paws, or else the four "
        "chain-ending bones lowest at rest",
    )
    height: FloatProperty(
        name="Height Threshold", default=0.06, min=0.001, max=1.0,
        description="A paw is planted below this height above the ground, as a fraction of "
        "the leg length",
    )
    speed: FloatProperty(
        name="Speed Threshold", default=0.8, min=0.001, max=10.0,
        description="... and slower than this, in leg lengths per second",
    )
    min_duration: FloatProperty(
        name="Shortest Plant", default=0.08, min=0.0, max=2.0, unit="TIME_ABSOLUTE",
        description="Plants shorter than this (seconds) are left alone",
    )
    blend: FloatProperty(
        name="Blend Time", default=0.1, min=0.0, max=1.0, unit="TIME_ABSOLUTE",
        description="Seconds over which each hold eases in before and out after the plant",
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
        from ..scene import footskate  # brings scipy: imported when first used

        obj = context.active_object
        paws = [name for name in self.paws.split(",") if name.strip()] or None
        result = footskate.clean_footskate(
            obj, paws=paws, height=self.height, speed=self.speed,
            min_duration=self.min_duration, blend=self.blend, keep_helpers=self.keep_helpers,
        )
        summary = result.summary()
        obj[RESULT_KEY] = summary
        obj[PLANTS_KEY] = result.ranges()
        for paw, ranges in result.ranges().items():
            self.report({"INFO"}, f"{paw} planted on frames {ranges}")
        self.report({"INFO"}, f"{obj.name}: {summary}")
        return {"FINISHED"}


classes = (GAIT_OT_clean_footskate,)
