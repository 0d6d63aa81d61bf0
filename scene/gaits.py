"""Gait analysis of armatures: paws, footfalls, pattern and stride phase, and the report."""

from pathlib import Path

from ..gait_analogy.errors import GaitAnalogyError
from ..gait_analogy.gait import footfalls, gait_lab, metrics, report, report_pdf, strides
from ..gait_analogy.gait import paws as pw
from . import armature


def analyse(obj, frame_start=None, frame_end=None, paws=None, *, sampled=None):
    """The :class:`strides.Gait` of an armature's action over its frames (or the given ones).

    ``paws`` optionally names the paw bones (``{"LH": bone, ...}``); otherwise they are found
    by structure and motion (:func:`paws.find_paws`). ``sampled``: as
    :func:`armature.read_motion`'s.
    """
    start, end = armature.frame_span(obj, frame_start, frame_end)
    names, heads, tails = armature.joint_positions(obj, start, end, sampled=sampled)
    return strides.analyse(names, bone_parents(obj, names), heads, tails, armature.frame_rate(obj),
                           override=paws)


def limb_bones(obj, gait):
    """The bone names of the four limbs of a :func:`analyse` result, each top to paw."""
    bones = [name for name in gait.names if name in obj.data.bones]
    paws = {label: bones.index(gait.names[point].removesuffix(".tail"))
            for label, point in gait.paws.items()}
    chains = pw.limb_chains(bone_parents(obj, bones), paws)
    return tuple(tuple(bones[j] for j in chains[label]) for label in pw.PAW_LABELS)


def summary(obj):
    """One line on an armature's gait for the panel: pattern, strides, frames, or the problem."""
    try:
        gait = analyse(obj)
    except GaitAnalogyError as error:
        return f"strides not found: {error}"
    strides_held = float(gait.phase[-1] - gait.phase[0])
    return f"{gait.pattern.name}, {strides_held:.1f} strides, {gait.phase.size} frames"


def paw_points(obj, names, heads, tails, paws=None):
    """:func:`paws.paw_points` of armature ``obj``'s bones ``names`` from their world
    positions (frames, bones, 3) over a motion, as :func:`armature.joint_positions` gives
    them; ``paws`` names the paw bones (``{"LH": bone, ...}``), else they are found."""
    return pw.paw_points(names, bone_parents(obj, names), heads, tails, override=paws)


def bone_parents(obj, names):
    """Parent index (into ``names``) of each named bone; -1 for a bone without a parent."""
    bones = obj.data.bones
    return [names.index(bones[n].parent.name) if bones[n].parent else -1 for n in names]


def write_report(path, roles, *, notes=(), paws=None):
    """Write the JSON report, its PNG figure and its PDF (same name, ``.png`` and ``.pdf``)
    for labelled armatures.

    ``roles`` maps a role ("A", "A'", "B", "B'") to an armature object. The same joints and
    DOFs, chosen on the first armature, are measured on every one. Returns the three paths.
    """
    entries, curves, touchdowns, rates = [], {}, {}, {}
    joint_dofs = dofs = None
    for role, obj in roles.items():
        sampled = {}  # the action's rotation curves, sampled once for both
        motion = armature.read_motion(obj, sampled=sampled)
        start, end = armature.frame_span(obj)
        names, heads, tails = armature.joint_positions(obj, start, end, sampled=sampled)
        points = paw_points(obj, names, heads, tails, paws)
        found = footfalls.find_footfalls(points.tips, motion.fps)
        if joint_dofs is None:
            joint_dofs = metrics.major_joint_dofs(motion, points.names, points.parents,
                                                  points.paws)
            dofs = _figure_dofs(motion, joint_dofs)
        _check_dofs(obj, motion, [*joint_dofs.values(), *dofs])
        entries.append(gait_lab.analyse_motion(
            role, obj.name, points.positions, points.parents, points.paws, motion.fps,
            frames_used=(start, end), footfalls=found,
            extra={"range_of_motion": metrics.range_of_motion(motion, joint_dofs)}))
        label = f"{role}: {obj.name}"
        curves[label] = {dof: motion.curve(dof) for dof in dofs}
        touchdowns[label] = found.touchdowns("LH")
        rates[label] = motion.fps
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    built = report.make_report(entries, notes)
    json_path = report.write_report_json(path, built)
    png_path = Path(path).with_suffix(".png")
    report.write_figure(png_path, curves, touchdowns, fps=rates, dofs=dofs,
                        title=_analogy_title(roles),
                        emphasis=[label for label in curves if label.startswith("B'")])
    pdf_path = report_pdf.write_report_pdf(Path(path).with_suffix(".pdf"), built)
    return json_path, png_path, pdf_path


def _check_dofs(obj, motion, dofs):
    missing = [dof for dof in dict.fromkeys(dofs) if dof not in motion.dof_names]
    if missing:
        raise GaitAnalogyError(
            f"armature {obj.name!r} has no {', '.join(missing)}: the motions of a report need "
            "the same bones"
        )


def _analogy_title(roles):
    """``A : A' :: B : B'`` with the armatures' names, as far as the roles are given."""
    names = [roles[r].name if r in roles else "?" for r in ("A", "A'", "B", "B'")]
    return f"{names[0]} : {names[1]} :: {names[2]} : {names[3]}"


def _figure_dofs(motion, joint_dofs):
    """The thesis's figure DOFs where the skeleton has them, else two major-joint DOFs."""
    if all(dof in motion.dof_names for dof in report.FIGURE_DOFS):
        return report.FIGURE_DOFS
    return tuple(list(joint_dofs.values())[:2])
