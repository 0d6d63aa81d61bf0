"""The synthesis operator: B' armatures from healthy (A), affected (A') and target (B) armatures.

The work is :func:`scene.synthesis.synthesize`, imported when the operator runs (it brings
scipy), so that registering the extension imports none of it.
"""

import bpy
from bpy.props import BoolProperty, FloatProperty, IntProperty, IntVectorProperty, StringProperty

from .guard import all_or_nothing


class GAIT_OT_synthesize(bpy.types.Operator):
    """Make B' (a new armature) from healthy A, affected A' and target B armatures"""

    bl_idname = "gait.synthesize"
    bl_label = "Synthesize Affected Gait"
    bl_options = {"REGISTER", "UNDO"}

    healthy: StringProperty(name="Healthy (A)", description="Armature names, comma-separated")
    affected: StringProperty(name="Affected (A')", description="Armature names, comma-separated")
    target: StringProperty(name="Target (B)", description="Armature names, comma-separated")
    standard_healthy: BoolProperty(
        name="Standard of Healthy", description="Average several healthy motions into one"
    )
    standard_affected: BoolProperty(
        name="Standard of Affected", description="Average several affected motions into one"
    )
    healthy_range: IntVectorProperty(name="A Frames", size=2, default=(0, 0), min=0,
                                     description="First and last frame; 0, 0 for all")
    affected_range: IntVectorProperty(name="A' Frames", size=2, default=(0, 0), min=0,
                                      description="First and last frame; 0, 0 for all")
    target_range: IntVectorProperty(name="B Frames", size=2, default=(0, 0), min=0,
                                    description="First and last frame; 0, 0 for all")
    wa: FloatProperty(name="Smoothness of a", default=2e6, min=0.0,
                      description="Unit-free smoothness weight of the scale curve a(t)")
    wb: FloatProperty(name="Smoothness of b", default=2.0, min=0.0,
                      description="Unit-free smoothness weight of the offset curve b(t)")
    max_slope: IntProperty(name="Slope Limit", default=2, min=2, max=4,
                           description="Largest local speed ratio of the time alignment")
    paws: StringProperty(name="Paw Bones", description="Optional: LH=bone,LF=bone,RH=bone,"
                         "RF=bone; by default the four limb-chain ends nearest the ground")

    @all_or_nothing
    def execute(self, context):
        from ..gait_analogy.analogy import Weights
        from ..scene import synthesis

        notes = []
        window = context.window_manager
        window.progress_begin(0, 1)
        try:
            results = synthesis.synthesize(
                context,
                {"healthy": self.healthy, "affected": self.affected, "target": self.target},
                ranges={"healthy": self.healthy_range, "affected": self.affected_range,
                        "target": self.target_range},
                standards={"healthy": self.standard_healthy,
                           "affected": self.standard_affected},
                weights=Weights(self.wa, self.wb), max_slope=self.max_slope, paws=self.paws,
                report=notes.append,
                progress=lambda done, total: window.progress_update(done / total))
        finally:
            window.progress_end()
        for note in dict.fromkeys(notes):
            self.report({"INFO"}, note)
        for obj in context.view_layer.objects:
            obj.select_set(obj in results)
        context.view_layer.objects.active = results[-1]
        self.report({"INFO"}, "Made " + ", ".join(obj.name for obj in results))
        return {"FINISHED"}


classes = (GAIT_OT_synthesize,)
