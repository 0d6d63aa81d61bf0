"""The synthesis operator: B' armatures from healthy (A), affected (A') and target (B) armatures."""

import bpy
from bpy.props import BoolProperty, FloatProperty, IntProperty, IntVectorProperty, StringProperty

from ..gait_analogy import analogy
from ..gait_analogy.errors import GaitAnalogyError
from ..gait_analogy.motion import same_dofs, scale_locations
from ..gait_analogy.standard import standard
from ..scene import armature

RESULT_KEY = "gait_analogy_result"


def _armatures(names, role):
    """The armature objects named in a comma-separated list; raises for missing ones."""
    found = []
    for name in (n.strip() for n in names.split(",")):
        if not name:
            continue
        obj = bpy.data.objects.get(name)
        if obj is None or obj.type != "ARMATURE":
            raise GaitAnalogyError(f"{role} {name!r} is not an armature in this file")
        if obj.animation_data is None or obj.animation_data.action is None:
            raise GaitAnalogyError(f"{role} armature {name!r} has no action")
        found.append(obj)
    if not found:
        raise GaitAnalogyError(f"choose at least one {role} armature")
    return found


def _read(obj, frame_range):
    start, end = frame_range
    if (start, end) == (0, 0):
        return armature.read_motion(obj)
    return armature.read_motion(obj, start, end)


def _check_bones(target_obj, target_motion, others):
    for obj, motion in others:
        try:
            same_dofs(target_motion, motion)
        except GaitAnalogyError as error:
            raise GaitAnalogyError(
                f"armatures {target_obj.name!r} and {obj.name!r} do not share their bones: "
                f"{error}"
            ) from None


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

    def execute(self, context):
        try:
            results = self._synthesize(context)
        except GaitAnalogyError as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        for obj in context.view_layer.objects:
            obj.select_set(obj in results)
        context.view_layer.objects.active = results[-1]
        self.report({"INFO"}, "Made " + ", ".join(obj.name for obj in results))
        return {"FINISHED"}

    def _synthesize(self, context):
        healthy = [
            (o, _read(o, self.healthy_range)[0]) for o in _armatures(self.healthy, "healthy")
        ]
        affected = [
            (o, _read(o, self.affected_range)[0]) for o in _armatures(self.affected, "affected")
        ]
        targets = _armatures(self.target, "target")
        weights = analogy.Weights(self.wa, self.wb)
        window = context.window_manager
        jobs = []
        for target_obj in targets:
            target_motion, forward = _read(target_obj, self.target_range)
            _check_bones(target_obj, target_motion, healthy + affected)
            size = armature.rest_size(target_obj)
            a_set = _normalized(healthy, size, self.standard_healthy)
            a2_set = _normalized(affected, size, self.standard_affected)
            jobs += [(target_obj, target_motion, forward, a, a2) for a in a_set for a2 in a2_set]
        results = []
        window.progress_begin(0, len(jobs))
        try:
            for done, (target_obj, target_motion, forward, a, a2) in enumerate(jobs):
                synthesis = analogy.synthesize(a[1], a2[1], target_motion, weights=weights,
                                               max_slope=self.max_slope)
                results.append(_write_result(context, target_obj, forward, a[0], a2[0],
                                             synthesis.motion))
                window.progress_update(done + 1)
        finally:
            window.progress_end()
        return results


def _normalized(pairs, target_size, as_standard):
    """(label, motion) pairs carried onto the target's proportions (thesis sec. 3.2)."""
    scaled = [(obj.name, scale_locations(m, target_size / armature.rest_size(obj)))
              for obj, m in pairs]
    if as_standard and len(scaled) > 1:
        label = "standard(" + "+".join(name for name, _ in scaled) + ")"
        return [(label, standard([m for _, m in scaled]))]
    return scaled


def _write_result(context, target_obj, forward, healthy_label, affected_label, motion):
    """A new armature with B's bones and the synthesized motion; the inputs stay as they are."""
    name = f"{target_obj.name} as {affected_label}"
    obj = armature.copy_armature(target_obj, name, context.scene.collection)
    armature.write_motion(obj, motion, name, forward=forward)
    obj[RESULT_KEY] = f"{healthy_label} : {affected_label} :: {target_obj.name}"
    return obj


classes = (GAIT_OT_synthesize,)
