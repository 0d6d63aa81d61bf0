"""The compare layout: A, A', B and B' side by side, in step, labelled and coloured by role.

Each armature is shown by a copy (its own bones, an NLA strip playing the input's action), so
the inputs' objects and actions stay exactly as they were. The copies walk in parallel lanes
across the direction of travel, each turned to walk along +X and starting at X = 0 at the
layout's first frame, all at the stride phase B' starts with (B' plays from its first frame,
the others from their first frame at that phase); the scene plays until the longest ends.
"""

import math
from dataclasses import dataclass

import bpy
import numpy as np
from mathutils import Matrix

from ..gait_analogy.errors import GaitAnalogyError
from ..gait_analogy.gait import report, strides
from ..gait_analogy.motion import heading_of
from . import animation, armature, body, files, gaits
from .keys import LAYOUT_KEY, ROLE_KEY

ROLES = ("A", "A'", "B", "B'")
PALETTES = {"A": "THEME04", "A'": "THEME01", "B": "THEME03", "B'": "THEME02"}  # bone colours
MARKER_PREFIX = "B' "
LANE_HEIGHTS = 2.2  # lane spacing in heights of the tallest dog (the side view looks down)


@dataclass
class Layout:
    """What :func:`build_layout` made: the collection, the copies by role, the scene frames
    played (first, last), the lane spacing (m) and the copies' joint positions over the played
    frames (frames, joints, 3) by role."""

    collection: object
    copies: dict
    frames: tuple
    lane_m: float
    positions: dict


@dataclass
class _Placement:
    """One armature in the layout: the frames it plays (its own, first and last), the world
    transform that puts it at the origin walking along +X, its height and width (m), and its
    gait over its whole action (frame 0 = the action's first)."""

    frames: tuple
    transform: object
    height: float
    width: float
    gait: object
    action_start: int


def _gait(obj, paws):
    start, end = armature.frame_span(obj)
    names, heads, tails = armature.joint_positions(obj, start, end)
    gait = strides.analyse(names, gaits.bone_parents(obj, names), heads, tails,
                           armature.frame_rate(obj), override=paws)
    return start, end, names, heads, gait


def _first_frame_at(phase, fraction):
    """The first frame (index) whose stride phase is ``fraction`` (0..1) of a stride, or the
    nearest frame after the motion's start that has it."""
    wanted = np.ceil(phase[0] - fraction - 1e-9) + fraction
    return int(np.clip(np.round(np.interp(wanted, phase, np.arange(phase.size))), 0,
                       phase.size - 1))


def _placement(obj, analysed, fraction):
    """Where and from which frame ``obj`` plays, starting at the stride phase ``fraction``."""
    start, end, names, heads, gait = analysed
    first = _first_frame_at(gait.phase, fraction)
    root = names.index(armature.root_bone(obj).name)
    path = heads[first:, root]
    travel = path[-1, :2] - path[0, :2]
    heading = heading_of(travel) if np.hypot(*travel) > 1e-3 else 0.0
    turn = Matrix.Rotation(-heading, 4, "Z")
    to_start = Matrix.Translation((-path[0, 0], -path[0, 1], 0.0))
    pose = heads[first] @ np.array(turn.to_3x3()).T
    return _Placement((start + first, end), turn @ to_start, float(np.ptp(heads[:, :, 2])),
                      float(np.ptp(pose[:, 1])), gait, start)


def build_layout(context, roles: dict, *, paws=None, bodies=True, motion_paths=False,
                 offset_m=0.0):
    """Lay out the armatures of ``roles`` ("A", "A'", "B", "B'" -> armature) in a new
    collection of the scene and set the scene's frame range and rate to what it plays.

    ``paws`` names the paw bones (else found), ``bodies`` gives each copy a preview body,
    ``motion_paths`` adds the path of each paw tip as a curve, ``offset_m`` moves the whole
    layout across the direction of travel (for several layouts in one scene). Returns a
    :class:`Layout`. Timeline markers are put at B''s touchdowns, one per paw and stride.
    """
    present = [role for role in ROLES if roles.get(role) is not None]
    if not present:
        raise GaitAnalogyError("the compare layout needs at least one of A, A', B, B'")
    scene = context.scene
    fps = armature.frame_rate(roles[present[-1]])
    files.set_scene_rate(scene, fps)
    analysed = {role: _gait(roles[role], paws) for role in present}
    # every dog starts at the stride phase the last (B') has at its first frame
    fraction = float(np.mod(analysed[present[-1]][4].phase[0], 1.0))
    placed = {role: _placement(roles[role], analysed[role], fraction) for role in present}
    lane = LANE_HEIGHTS * max(max(p.height for p in placed.values()),
                              1.2 * max(p.width for p in placed.values()))
    name = f"Gait Compare: {roles[present[-1]].name}"
    collection = bpy.data.collections.new(name)
    scene.collection.children.link(collection)
    collection[LAYOUT_KEY] = roles[present[-1]].name
    first_frame = scene.frame_start
    copies, last_frame = {}, first_frame
    for k, role in enumerate(present):
        source = roles[role]
        (start, end), place = placed[role].frames, placed[role].transform
        scale = fps / armature.frame_rate(source)
        copy = _copy(context, source, f"{role}: {source.name}", collection, role)
        lane_y = offset_m + (0.5 * (len(present) - 1) - k) * lane
        copy.matrix_world = Matrix.Translation((0.0, lane_y, 0.0)) @ place @ source.matrix_world
        animation.play_in_nla(copy, source.animation_data.action, source,
                              frame_start=first_frame, action_range=(start, end), scale=scale)
        last_frame = max(last_frame, int(math.ceil(first_frame + (end - start) * scale)))
        copies[role] = copy
    scene.frame_start, scene.frame_end = first_frame, last_frame
    context.view_layer.update()
    positions = joint_paths(scene, copies, first_frame, last_frame)
    ground = min(float(np.min(heads[..., 2])) for _, heads, _ in positions.values())
    for role, copy in copies.items():
        _label(copy, role, collection, lane, ground)
        if bodies:
            shown = body.add_preview_body(copy, collection, _rgba(role), paws=paws,
                                          joints=positions[role])
            shown[ROLE_KEY] = role
        if motion_paths:
            _paw_paths(copy, role, collection, positions[role], paws)
    if "B'" in present:
        _touchdown_markers(scene, placed["B'"], first_frame, fps / armature.frame_rate(
            roles["B'"]))
    _floor(collection, positions, lane)
    return Layout(collection, copies, (first_frame, last_frame), lane, positions)


def joint_paths(scene, copies: dict, first, last, step=1):
    """World positions of every bone's head and tail of several armatures of ``scene`` at
    once, every ``step`` frames from ``first`` to ``last``: ``{key: (names, heads, tails)}``,
    arrays (frames, bones, 3) in metres. The scene's frame is restored."""
    current = scene.frame_current
    frames = range(first, last + 1, step)
    found = {key: ([b.name for b in obj.pose.bones], [], []) for key, obj in copies.items()}
    try:
        for frame in frames:
            scene.frame_set(frame)
            for key, obj in copies.items():
                world = np.array(obj.matrix_world)
                matrices = np.array([np.array(b.matrix) for b in obj.pose.bones])
                matrices = world @ matrices
                lengths = np.array([b.length for b in obj.data.bones])
                found[key][1].append(matrices[:, :3, 3])
                found[key][2].append(matrices[:, :3, 3] + matrices[:, :3, 1] * lengths[:, None])
    finally:
        scene.frame_set(current)
    return {key: (names, np.array(heads), np.array(tails))
            for key, (names, heads, tails) in found.items()}


def _rgba(role):
    hex_colour = report.ROLE_COLOURS[role].lstrip("#")
    return (*(int(hex_colour[i: i + 2], 16) / 255 for i in (0, 2, 4)), 1.0)


def _copy(context, source, name, collection, role):
    """A new armature object with a copy of ``source``'s bones, coloured for ``role``."""
    data = source.data.copy()
    data.name = name
    obj = bpy.data.objects.new(name, data)
    collection.objects.link(obj)
    for bone in data.bones:
        bone.color.palette = PALETTES[role]
    context.view_layer.update()  # gives the new object its pose
    for pose_bone in obj.pose.bones:  # the action's channels need the source's modes
        pose_bone.rotation_mode = source.pose.bones[pose_bone.name].rotation_mode
    obj[ROLE_KEY] = role
    obj.show_in_front = True
    return obj


def _label(copy, role, collection, lane, ground):
    """A text object "role: name" on the ground beside the dog (on the side view's side),
    following it along the direction of travel, tilted towards the side view."""
    curve = bpy.data.curves.new(f"{copy.name} label", type="FONT")
    curve.body = copy.name
    curve.size = 0.08 * lane
    curve.align_x = "LEFT"
    text = bpy.data.objects.new(f"{copy.name} label", curve)
    collection.objects.link(text)
    lane_y = copy.matrix_world.translation.y
    text.location = (-0.3 * lane, lane_y - 0.3 * lane, ground + 0.01 * lane)
    text.rotation_euler = (math.radians(55.0), 0.0, 0.0)
    follow = text.constraints.new("COPY_LOCATION")
    follow.target = copy
    follow.subtarget = armature.root_bone(copy).name
    follow.use_y = follow.use_z = False
    follow.use_offset = True
    text.data.materials.append(body.solid_material(f"{copy.name} label", _rgba(role)))
    text[ROLE_KEY] = role
    return text


def _touchdown_markers(scene, placed, first_frame, scale):
    """Timeline markers "B' LH touchdown" ... at B''s touchdowns in the layout's frames."""
    for marker in [m for m in scene.timeline_markers if m.name.startswith(MARKER_PREFIX)]:
        scene.timeline_markers.remove(marker)
    start = placed.frames[0]
    for paw in strides.PAW_LABELS:
        for frame in placed.gait.footfalls.touchdowns(paw):
            source_frame = placed.action_start + int(frame)
            if source_frame >= start:
                scene.timeline_markers.new(f"{MARKER_PREFIX}{paw} touchdown",
                                           frame=int(round(first_frame + (source_frame - start)
                                                           * scale)))


def _paw_paths(copy, role, collection, positions, paws):
    """A poly curve along each paw tip's path over the layout's frames."""
    names, heads, tails = positions
    found = gaits.paw_points(copy, names, heads, tails, paws)
    material = body.solid_material(f"{copy.name} path", _rgba(role))
    for label, track in zip(strides.PAW_LABELS, found.tips.transpose(1, 0, 2), strict=True):
        curve = bpy.data.curves.new(f"{copy.name} {label} path", type="CURVE")
        curve.dimensions = "3D"
        curve.bevel_depth = 0.004
        spline = curve.splines.new("POLY")
        spline.points.add(len(track) - 1)
        spline.points.foreach_set("co", np.hstack([track, np.ones((len(track), 1))]).ravel())
        curve.materials.append(material)
        path = bpy.data.objects.new(f"{copy.name} {label} path", curve)
        collection.objects.link(path)
        path[ROLE_KEY] = role


def _floor(collection, positions, lane):
    """A grey ground plane under the lanes, at the paws' lowest height."""
    every = np.concatenate([np.asarray(p[1]).reshape(-1, 3) for p in positions.values()])
    low, high = every.min(axis=0), every.max(axis=0)
    x0, x1, y0, y1 = low[0] - 4 * lane, high[0] + 4 * lane, low[1] - 4 * lane, high[1] + 4 * lane
    z = float(low[2])
    mesh = bpy.data.meshes.new("Gait Compare floor")
    mesh.from_pydata([(x0, y0, z), (x1, y0, z), (x1, y1, z), (x0, y1, z)], [], [(0, 1, 2, 3)])
    mesh.materials.append(body.solid_material("Gait Compare floor", (1.0, 1.0, 0.97, 1.0)))
    floor = bpy.data.objects.new("Gait Compare floor", mesh)
    collection.objects.link(floor)
    floor.hide_select = True
    return floor
