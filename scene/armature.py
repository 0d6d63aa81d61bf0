"""Armatures to and from core motions.

The core describes a pose with rest frames aligned with the armature (as BVH does): joint j's
rotation R_j turns its children in the frame its parent has at rest, in armature space (Z-up).
Blender keeps each pose bone's rotation in the bone's own rest frame B_j (Y along the bone);
the two are related by ``R_j = B_j basis_j B_j^-1``. Nothing is turned towards the direction
of travel here: the core takes the heading out of the root alone (``motion.to_analysis_space``).
Reading converts every bone, whatever its rotation mode, to the core's Euler angles; writing
keys quaternions, which never flip or lock.
"""

import bpy
import numpy as np
from mathutils import Matrix, Vector

from ..gait_analogy import quaternions
from ..gait_analogy import skeleton as sk
from ..gait_analogy.errors import GaitAnalogyError
from ..gait_analogy.motion import Motion
from . import animation, keys, pose_arrays
from .keys import FPS_KEY

_TAIL_LENGTH_M = 0.05


def create_armature(context, collection, name, skeleton, motion=None):
    """An armature object with a bone per joint of ``skeleton``, linked into ``collection``.

    With ``motion`` (a Motion of that skeleton), it gets a new action named ``name`` with the
    motion keyed on every frame from ``context``'s scene's start frame. Returns the object;
    the view layer's active object and mode are as they were.
    """
    data = bpy.data.armatures.new(name)
    obj = bpy.data.objects.new(name, data)
    collection.objects.link(obj)
    rest = skeleton.rest_positions()
    children = {}
    for j, parent in enumerate(skeleton.parents):
        children.setdefault(parent, []).append(j)
    with _edit_mode(context, obj):
        bones = []
        for j, joint in enumerate(skeleton.joints):
            bone = data.edit_bones.new(joint)
            bone.head = rest[j]
            bone.tail = _tail(skeleton, rest, j, children.get(j, []))
            if skeleton.parents[j] >= 0:
                bone.parent = bones[skeleton.parents[j]]
            bones.append(bone)
    if motion is not None:
        write_motion(obj, motion, name, context.scene.frame_start)
    return obj


def _tail(skeleton, rest, j, children):
    joint = skeleton.joints[j]
    if joint in skeleton.end_sites:
        return rest[j] + skeleton.end_sites[joint]
    for child in children:
        if np.linalg.norm(rest[child] - rest[j]) > 1e-4:
            return rest[child]
    return rest[j] + np.array([0.0, 0.0, _TAIL_LENGTH_M])


class _edit_mode:
    """Context manager: ``obj`` active and in edit mode inside; after, the view layer's
    active object back in the mode it was in."""

    def __init__(self, context, obj):
        self.view_layer = context.view_layer
        self.obj = obj

    def __enter__(self):
        self.previous = self.view_layer.objects.active
        self.mode = self.previous.mode if self.previous is not None else "OBJECT"
        if self.mode != "OBJECT":
            bpy.ops.object.mode_set(mode="OBJECT")
        self.view_layer.objects.active = self.obj
        bpy.ops.object.mode_set(mode="EDIT")

    def __exit__(self, *exc):
        bpy.ops.object.mode_set(mode="OBJECT")
        self.view_layer.objects.active = self.previous
        if self.mode != "OBJECT":
            bpy.ops.object.mode_set(mode=self.mode)


def root_bone(obj):
    """The armature's top bone (the one without a parent; the first if several)."""
    roots = [bone for bone in obj.data.bones if bone.parent is None]
    if not roots:
        raise GaitAnalogyError(f"armature {obj.name!r} has no bones")
    return roots[0]


def bone_rest_frames(obj):
    """Per bone name: B, its rest frame in armature space, as a 3x3 numpy array."""
    return {bone.name: np.array(bone.matrix_local.to_3x3()) for bone in obj.data.bones}


def joint_parents(obj):
    """(bone, parent) pairs of the armature, the top bones' parent "" (as Motion holds them)."""
    return tuple((bone.name, bone.parent.name if bone.parent else "") for bone in obj.data.bones)


def reach(obj):
    """The armature's size as ``skeleton.reach`` measures it, in its own units: the median
    path length from the top bone's head to the tips of the bones that end a chain."""
    bones = list(obj.data.bones)
    index = {bone.name: k for k, bone in enumerate(bones)}
    parents = [index[b.parent.name] if b.parent else -1 for b in bones]
    offsets = [np.array(b.head_local - b.parent.head_local) if b.parent else np.zeros(3)
               for b in bones]
    ends = {k: np.array(b.tail_local - b.head_local) for k, b in enumerate(bones)
            if not b.children}
    return sk.reach(parents, np.array(offsets), ends)


def frame_span(obj, frame_start=None, frame_end=None):
    """First and last frame (inclusive) to read of ``obj``'s action: its range by default."""
    action = obj.animation_data.action if obj.animation_data else None
    if action is None:
        raise GaitAnalogyError(f"armature {obj.name!r} has no action to read")
    start, end = action.frame_range
    start = int(round(start)) if frame_start is None else int(frame_start)
    end = int(round(end)) if frame_end is None else int(frame_end)
    if end <= start:
        raise GaitAnalogyError(
            f"armature {obj.name!r}: frame range {start}..{end} holds fewer than 2 frames"
        )
    return start, end


def frame_rate(obj):
    """The armature's frames per second: its capture's own, else its scene's."""
    value = keys.read(obj, FPS_KEY)
    if value is not None:
        return float(value)
    render = scene_of(obj).render
    return render.fps / render.fps_base


def scene_of(obj):
    """The scene ``obj`` is in (the first, if several); refuses an object in none."""
    if not obj.users_scene:
        raise GaitAnalogyError(f"{obj.name!r} is in no scene")
    return obj.users_scene[0]


def read_motion(obj, frame_start=None, frame_end=None, *, sampled=None):
    """The armature's action as a core Motion, one sample per frame.

    DOFs: the top bone's ``loc_x, loc_y, loc_z`` (armature space, the armature's units) and
    ``rot_x, rot_y, rot_z`` of every bone (degrees, rest frames aligned with the armature, the
    core's Euler order), with the bones' hierarchy and the armature's :func:`reach` as size.
    ``sampled``: a dict shared with :func:`joint_positions` of the same armature and action,
    so that its rotation curves are sampled once (:func:`pose_arrays.basis_quaternions`).
    """
    if obj is None or obj.type != "ARMATURE":
        raise GaitAnalogyError(f"{getattr(obj, 'name', obj)!r} is not an armature")
    start, end = frame_span(obj, frame_start, frame_end)
    action = obj.animation_data.action
    frames = np.arange(start, end + 1, dtype=np.float64)
    curves = {(fc.data_path, fc.array_index): fc for fc in animation.fcurves(action, obj)}
    root = root_bone(obj)
    pose_root = obj.pose.bones[root.name]
    location = pose_arrays.channel(curves, pose_root.path_from_id("location"), 3,
                                   pose_root.location, frames)
    rest_root = np.array(root.matrix_local.to_3x3())
    columns = [np.array(root.head_local) + location @ rest_root.T]
    names = [f"{root.name}.loc_{axis}" for axis in "xyz"]
    for bone_name, frame in bone_rest_frames(obj).items():
        basis = pose_arrays.basis_quaternions(obj.pose.bones[bone_name], curves, frames,
                                              sampled)
        rest = quaternions.from_matrices(frame)
        turned = quaternions.change_of_frame(rest, basis)  # R_j = B_j basis_j B_j^-1
        columns.append(sk.euler_from_quaternions(turned))
        names += [f"{bone_name}.rot_{axis}" for axis in "xyz"]
    values = np.concatenate(columns, axis=1)
    return Motion(values, tuple(names), fps=frame_rate(obj), root=root.name,
                  joint_parents=joint_parents(obj), size=max(reach(obj), 1e-9))


def write_motion(obj, motion, action_name, first):
    """Key ``motion`` (core DOFs, see :func:`read_motion`) onto ``obj`` as a new action.

    Rotations are keyed as quaternions on every frame from frame ``first``; the root's
    location too. Returns the action.
    """
    root = root_bone(obj)
    frames_of = bone_rest_frames(obj)
    action = animation.new_action(obj, action_name)
    frames = first + np.arange(motion.frames, dtype=np.float64)
    for bone in obj.data.bones:
        if f"{bone.name}.rot_x" not in motion.dof_names:
            continue
        pose_bone = obj.pose.bones[bone.name]
        pose_bone.rotation_mode = "QUATERNION"
        rest = quaternions.from_matrices(frames_of[bone.name])
        angles = np.stack([motion.curve(f"{bone.name}.rot_{a}") for a in "xyz"], axis=1)
        quat = quaternions.change_of_frame(quaternions.inverse(rest),
                                           sk.quaternions_from_euler(angles))
        quat = _continuous_quaternions(quat)[:, [3, 0, 1, 2]]
        path = pose_bone.path_from_id("rotation_quaternion")
        for index in range(4):
            animation.write_curve(action, obj, path, index, frames, quat[:, index],
                                  group=bone.name)
    position = np.stack([motion.curve(f"{root.name}.loc_{a}") for a in "xyz"], axis=1)
    location = (position - np.array(root.head_local)) @ frames_of[root.name]  # B^-1 (p - head)
    path = obj.pose.bones[root.name].path_from_id("location")
    for index in range(3):
        animation.write_curve(action, obj, path, index, frames, location[:, index],
                              group=root.name)
    return action


def _continuous_quaternions(quat):
    """Flip signs so consecutive quaternions (frames, 4) stay on the same hemisphere."""
    quat = quat.copy()
    flips = np.einsum("ij,ij->i", quat[1:], quat[:-1]) < 0
    signs = np.concatenate([[1.0], np.where(np.cumsum(flips) % 2 == 1, -1.0, 1.0)])
    return quat * signs[:, None]


def bone_matrices(obj, frame_start, frame_end, *, sampled=None):
    """World matrices of every pose bone per frame: ``(names, (frames, bones, 4, 4))``.

    From the action by forward kinematics on arrays where that is exact
    (:func:`pose_arrays.pose_matrices`, ``sampled`` as there); otherwise (constraints such as
    live IK, drivers, NLA) by stepping the scene, whose current frame is restored afterwards.
    """
    frames = np.arange(frame_start, frame_end + 1, dtype=np.float64)
    posed = pose_arrays.pose_matrices(obj, frames, sampled)
    if posed is not None:
        names, matrices = posed
        world = np.array(obj.matrix_world)
        return names, matrices if np.array_equal(world, np.eye(4)) else world @ matrices
    return scene_bone_matrices(obj, frame_start, frame_end)


def scene_bone_matrices(obj, frame_start, frame_end):
    """:func:`bone_matrices` by Blender's own evaluation, stepping the scene frame by frame."""
    scene = scene_of(obj)
    current = scene.frame_current
    names = [bone.name for bone in obj.pose.bones]
    matrices = np.empty((frame_end - frame_start + 1, len(names), 4, 4))
    try:
        for i, frame in enumerate(range(frame_start, frame_end + 1)):
            scene.frame_set(frame)
            world = obj.matrix_world
            for b, pose_bone in enumerate(obj.pose.bones):
                matrices[i, b] = world @ pose_bone.matrix
    finally:
        scene.frame_set(current)
    return names, matrices


def joint_positions(obj, frame_start, frame_end, *, sampled=None):
    """World positions per frame of every bone's head and tail.

    Returns ``(names, heads, tails)`` with arrays of shape (frames, bones, 3) in metres.
    ``sampled``: as :func:`read_motion`'s.
    """
    frames = np.arange(frame_start, frame_end + 1, dtype=np.float64)
    posed = pose_arrays.bone_poses(obj, frames, sampled)
    if posed is None:
        names, matrices = scene_bone_matrices(obj, frame_start, frame_end)
        return (names, *heads_and_tails(obj, names, matrices))
    names, poses = posed  # in armature space: the object's matrix moves the points and axes
    world = np.array(obj.matrix_world)
    heads = np.stack([pose[:, :3, 3] for pose in poses], axis=1)
    y_axes = np.stack([pose[:, :3, 1] for pose in poses], axis=1)
    if not np.array_equal(world, np.eye(4)):
        heads, y_axes = heads @ world[:3, :3].T + world[:3, 3], y_axes @ world[:3, :3].T
    return (names, *_heads_and_tails_of(obj, names, heads, y_axes))


def heads_and_tails(obj, names, matrices):
    """The heads and tails (frames, bones, 3) of the bones ``names`` of ``obj`` from their world
    matrices (frames, bones, 4, 4), as :func:`bone_matrices` gives them."""
    return _heads_and_tails_of(obj, names, matrices[..., :3, 3], matrices[..., :3, 1])


def _heads_and_tails_of(obj, names, heads, y_axes):
    """Heads and tails (frames, bones, 3) from the heads and the bones' Y axes in the world
    (frames, bones, 3): a bone points along its Y, as long as its rest length."""
    lengths = np.array([obj.data.bones[name].length for name in names])
    return heads, heads + y_axes * lengths[None, :, None]


def copy_armature(context, source, name, collection):
    """A new armature object with a copy of ``source``'s bones and transform, no animation,
    linked into ``collection`` (of ``context``'s view layer)."""
    data = source.data.copy()
    data.name = name
    obj = bpy.data.objects.new(name, data)
    obj.matrix_world = Matrix(source.matrix_world)
    collection.objects.link(obj)
    context.view_layer.update()  # gives the new object its pose
    return obj


def rest_size(obj):
    """Sum of the armature's bone lengths in metres (its subject's size)."""
    scale = Vector(obj.matrix_world.to_scale())
    return float(sum(bone.length for bone in obj.data.bones)) * float(np.mean(scale))
