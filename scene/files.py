"""Motion files in and out through Blender's own BVH importer and exporter."""

import math
from pathlib import Path

import bpy
from mathutils import Matrix

from ..gait_analogy import units
from ..gait_analogy.errors import GaitAnalogyError
from . import bvh_addon
from .armature import FPS_KEY


def bvh_frame_rate(path):
    """Frames per second from a BVH file's ``Frame Time:`` line."""
    with open(path, encoding="utf-8", errors="replace") as handle:
        for line in handle:
            if line.strip().lower().startswith("frame time:"):
                try:
                    seconds = float(line.split(":", 1)[1])
                except ValueError:
                    break
                if seconds > 0:
                    return _nice_rate(1.0 / seconds)
                break
    raise GaitAnalogyError(f"{path}: not a BVH motion (no valid 'Frame Time:' line)")


def _hierarchy_text(path):
    """A BVH file's text up to its line with the MOTION keyword (all of it if it has none):
    what its hierarchy is parsed from, without reading megabytes of motion."""
    lines = []
    with open(path, encoding="utf-8", errors="replace") as handle:
        for line in handle:
            lines.append(line)
            if "MOTION" in line.split():
                break
    return "".join(lines)


def _nice_rate(fps):
    """A whole-number rate where the file's rounded frame time lands within 0.01 % of it."""
    whole = round(fps)
    return float(whole) if whole > 0 and abs(fps - whole) < 1e-4 * fps else fps


def import_bvh(context, path, *, unit="auto", report=None):
    """Import a BVH file with Blender's importer into ``context``'s scene; returns the new
    armature object, selected and active as Blender's importer leaves it.

    The armature is in metres: ``unit`` (``"auto"``, ``"m"``, ``"cm"``, ``"mm"``, ``"in"``)
    is the file's, and with ``"auto"`` a skeleton implausible for a dog in metres is read in
    centimetres or millimetres (:func:`units.metres_per_unit`), with a note to ``report``
    (a callable taking one line). The armature keeps the file's joint names and hierarchy; its
    frame rate is stored on the object (``gait_analogy_fps``) so motions of different rates can
    be combined. The scene's frame rate, range and current frame are left as they were.
    """
    path = Path(path)
    if not path.is_file():
        raise GaitAnalogyError(f"{path}: no such file")
    _require_addon(path, "import")
    fps = bvh_frame_rate(path)
    try:
        reach = units.bvh_reach(_hierarchy_text(path))
        scale, note = units.metres_per_unit(reach, unit)
    except GaitAnalogyError as error:
        raise GaitAnalogyError(f"{path}: not a readable BVH file ({error})") from None
    if note and report is not None:
        report(f"{path.name}: {note}")
    before = set(bpy.data.objects)
    options = dict(filepath=str(path), global_scale=scale, frame_start=1, use_fps_scale=False,
                   update_scene_fps=False, update_scene_duration=False, rotate_mode="NATIVE",
                   axis_forward="-Z", axis_up="Y")
    try:
        if context.scene == bpy.context.scene and context.view_layer == bpy.context.view_layer:
            # the importer in the current context as it is: under a context override (even
            # an empty one) it takes a quarter more time, 0.2 s for a file of 7,000 frames
            bpy.ops.import_anim.bvh(**options)
        else:
            with context.temp_override(scene=context.scene, view_layer=context.view_layer):
                bpy.ops.import_anim.bvh(**options)
    except (RuntimeError, ValueError, IndexError, KeyError) as error:
        raise GaitAnalogyError(f"{path}: not a readable BVH file ({error})") from None
    new = [obj for obj in bpy.data.objects if obj not in before and obj.type == "ARMATURE"]
    if not new:
        raise GaitAnalogyError(f"{path}: the BVH file holds no skeleton")
    obj = new[0]
    obj[FPS_KEY] = fps
    return obj


def _require_addon(path, direction):
    problem = bvh_addon.disabled(direction)
    if problem is not None:
        raise GaitAnalogyError(f"{path}: cannot {direction} it: {problem}")


def set_scene_rate(scene, fps):
    """Set the scene's frame rate to ``fps`` (any positive rate, via fps_base)."""
    whole = max(1, int(round(fps)))
    scene.render.fps = whole
    scene.render.fps_base = whole / fps


def export_bvh(context, obj, path, fps, frame_count):
    """Export an armature's action with Blender's BVH exporter, Y-up as BVH files are.

    The file keeps the armature's bone names, hierarchy and animation; ``fps`` sets its frame
    time and ``frame_count`` how many frames from ``context``'s scene's start frame it holds. The
    exporter writes armature space as it is, so a temporary copy whose rest pose is turned from
    Blender's Z-up to Y-up is exported (the pose, stored relative to each bone's rest, turns with
    it) and removed again; ``obj`` is not changed. The copy is exported from a scene of its own:
    the exporter steps that scene frame by frame, and the current scene would evaluate every
    other animated object at each step too (what the copy's constraints or parent depend on is
    evaluated all the same). The user's scene keeps its frame rate, current frame, selection,
    active object and mode.
    """
    _require_addon(path, "export")
    start = context.scene.frame_start
    export_scene = bpy.data.scenes.new(f"{obj.name} BVH export")
    set_scene_rate(export_scene, fps)
    export_scene.frame_start = start
    view_layer = export_scene.view_layers[0]
    copy = obj.copy()
    copy.data = obj.data.copy()
    export_scene.collection.objects.link(copy)
    try:
        with context.temp_override(scene=export_scene, view_layer=view_layer,
                                       active_object=copy, object=copy,
                                       selected_objects=[copy],
                                       selected_editable_objects=[copy]):
            copy.select_set(True)
            view_layer.objects.active = copy
            copy.matrix_world = Matrix.Rotation(-math.pi / 2, 4, "X") @ obj.matrix_world
            view_layer.update()
            bpy.ops.object.transform_apply(location=False, rotation=True, scale=True)
            Path(path).parent.mkdir(parents=True, exist_ok=True)
            bpy.ops.export_anim.bvh(
                filepath=str(path), check_existing=False, frame_start=start,
                frame_end=start + frame_count - 1, global_scale=1.0, rotate_mode="NATIVE",
                root_transform_only=True,
            )
    finally:
        data = copy.data
        bpy.data.objects.remove(copy)
        bpy.data.armatures.remove(data)
        bpy.data.scenes.remove(export_scene)
    return Path(path)
