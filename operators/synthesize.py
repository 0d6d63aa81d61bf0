"""The synthesis operator: B' armatures from healthy (A), affected (A') and target (B) armatures."""

import bpy
from bpy.props import BoolProperty, FloatProperty, IntProperty, IntVectorProperty, StringProperty

from ..gait_analogy import analogy, strides
from ..gait_analogy.errors import GaitAnalogyError
from ..gait_analogy.footfall_patterns import check_compatible
from ..gait_analogy.motion import same_dofs, scale_locations
from ..gait_analogy.paws import parse_paws
from ..gait_analogy.standard import standard
from ..scene import armature, gaits

RESULT_KEY = "gait_analogy_result"
INPUT_KEYS = {"A": "gait_healthy", "A'": "gait_affected", "B": "gait_target"}  # B' properties
TARGET_FRAMES_KEY = "gait_target_frames"  # B' property: B's first and last frame B' spans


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


def _check_bones(target, others):
    for other in others:
        try:
            same_dofs(target.motion, other.motion)
        except GaitAnalogyError as error:
            raise GaitAnalogyError(
                f"armatures {target.obj.name!r} and {other.obj.name!r} do not share their "
                f"bones: {error}"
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
    paws: StringProperty(name="Paw Bones", description="Optional: LH=bone,LF=bone,RH=bone,"
                         "RF=bone; by default the chain ends that stand still on the ground "
                         "while the dog moves")

    def execute(self, context):
        self.notes = []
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
        paws = parse_paws(self.paws) if self.paws.strip() else None
        ranges = {"healthy": self.healthy_range, "affected": self.affected_range,
                  "target": self.target_range}
        sources = {
            role: [_Input(obj, ranges[role], paws) for obj in _armatures(names, role)]
            for role, names in (("healthy", self.healthy), ("affected", self.affected))
        }
        targets = [_Input(obj, ranges["target"], paws)
                   for obj in _armatures(self.target, "target")]
        weights = analogy.Weights(self.wa, self.wb)
        jobs = []
        for target in targets:
            _check_bones(target, sources["healthy"] + sources["affected"])
            matched = {
                role: [_matched(source, target, self.notes) for source in sources[role]]
                for role in sources
            }
            size = armature.rest_size(target.obj)
            a_set = _normalized(matched["healthy"], size, self.standard_healthy)
            a2_set = _normalized(matched["affected"], size, self.standard_affected)
            jobs += [(target, a, a2) for a in a_set for a2 in a2_set]
        for note in dict.fromkeys(self.notes):
            self.report({"INFO"}, note)
        results = []
        window = context.window_manager
        window.progress_begin(0, len(jobs))
        try:
            for done, (target, a, a2) in enumerate(jobs):
                synthesis = analogy.synthesize(a[1], a2[1], target.used_motion(),
                                               weights=weights, max_slope=self.max_slope)
                results.append(_write_result(context, target, a[0], a2[0], synthesis.motion))
                window.progress_update(done + 1)
        finally:
            window.progress_end()
        return results


class _Input:
    """An input armature: its motion over the chosen frames, and its gait where it has one."""

    def __init__(self, obj, frame_range, paws):
        self.obj = obj
        self.explicit = tuple(frame_range) != (0, 0)
        start, end = frame_range if self.explicit else (None, None)
        self.first = armature.frame_span(obj, start, end)[0]
        self.motion, self.forward = armature.read_motion(obj, start, end)
        try:
            self.gait = gaits.analyse(obj, start, end, paws)
        except GaitAnalogyError as error:
            self.gait, self.gait_error = None, str(error)

    @property
    def used(self):
        """The (start, stop) frames of ``motion`` to use: the chosen frames as they are, else
        those the gait analysis picked (its steady stretch)."""
        if self.explicit or self.gait is None:
            return 0, self.motion.frames
        return self.gait.used

    def used_motion(self):
        return self.motion.crop(*self.used)

    def used_note(self):
        """A sentence naming the frames used (the action's numbers) and why."""
        start, stop = self.used
        frames = f"frames {self.first + start}-{self.first + stop - 1}"
        if self.explicit:
            return f"{self.obj.name}: {frames}, as chosen."
        if self.gait is None:
            return f"{self.obj.name}: {frames}, all (strides not found: {self.gait_error})."
        return (f"{self.obj.name}: {frames}, {self.gait.why}; "
                f"{self.gait.pattern.describe()}.")


def _matched(source, target, notes):
    """The source's motion cut to the gait phases where the target's frames start and end.

    Refuses a source whose gait is not the target's. Frames the user chose, or motions whose
    strides cannot be found, are taken as they are; otherwise the source is cut from its own
    steady stretch and the target's frames are those of its steady stretch.
    """
    notes.append(target.used_note())
    if source.gait is None or target.gait is None:
        missing = source if source.gait is None else target
        notes.append(f"{missing.obj.name}: strides not found ({missing.gait_error}); its frames "
                     "are used as they are")
        return source.obj, source.motion
    check_compatible(source.gait.pattern, target.gait.pattern, source.obj.name,
                     target.obj.name)
    if source.explicit:
        notes.append(source.used_note())
        return source.obj, source.motion
    notes.append(source.used_note())
    name = source.obj.name
    _, segments, cut_notes = strides.match_ranges(
        target.gait.phase[slice(*target.used)], {name: source.gait.phase},
        target_name=target.obj.name, source_ranges={name: source.used})
    notes.extend(cut_notes)
    return source.obj, strides.take(source.motion, segments[name])


def _normalized(pairs, target_size, as_standard):
    """(label, motion) pairs from (armature, motion) pairs, the motions carried onto the
    target's proportions (thesis sec. 3.2)."""
    scaled = [(obj.name, scale_locations(m, target_size / armature.rest_size(obj)))
              for obj, m in pairs]
    if as_standard and len(scaled) > 1:
        label = "standard(" + "+".join(name for name, _ in scaled) + ")"
        return [(label, standard([m for _, m in scaled]))]
    return scaled


def _write_result(context, target, healthy_label, affected_label, motion):
    """A new armature with B's bones and the synthesized motion; the inputs stay as they are."""
    target_obj = target.obj
    name = f"{target_obj.name} as {affected_label}"
    obj = armature.copy_armature(target_obj, name, context.scene.collection)
    armature.write_motion(obj, motion, name, forward=target.forward)
    obj[armature.FPS_KEY] = motion.fps
    obj[RESULT_KEY] = f"{healthy_label} : {affected_label} :: {target_obj.name}"
    start, stop = target.used
    obj[TARGET_FRAMES_KEY] = (target.first + start, target.first + stop - 1)
    for key, label in zip(INPUT_KEYS.values(), (healthy_label, affected_label, target_obj.name),
                          strict=True):
        obj[key] = label
    return obj


classes = (GAIT_OT_synthesize,)
