"""An armature's pose over many frames from its action, by forward kinematics on arrays.

Blender gives a pose bone's matrix in armature space as ``parent_pose @ offset @ basis``, where
``offset = parent_rest^-1 @ rest`` (the bones' ``matrix_local``) and ``basis`` is the bone's
location (none for a connected bone), rotation (any mode) and scale channels composed as
``T @ R @ S``. That holds for the bones' default settings (inherited rotation and full scale,
local location, no enabled constraints); :func:`pose_matrices` computes it for all frames at
once and returns None for an armature it would not get exactly right, so that the caller
evaluates the scene instead.
"""

import numpy as np

from ..gait_analogy import quaternions
from . import animation

_TRANSFORMS = ("location", "rotation_quaternion", "rotation_euler", "rotation_axis_angle",
               "scale")


def channel(curves, path, size, default, frames):
    """(frames, size) samples of a vector property, static ``default`` where not animated."""
    out = np.tile(np.asarray(default, dtype=np.float64), (len(frames), 1))
    for index in range(size):
        fcurve = curves.get((path, index))
        if fcurve is not None:
            out[:, index] = animation.sample_curve(fcurve, frames)
    return out


def basis_quaternions(pose_bone, curves, frames, sampled=None):
    """The pose bone's animated rotation relative to rest at ``frames``, whatever its rotation
    mode, as unit quaternions (frames, 4) in scipy's (x, y, z, w) order.

    ``sampled``: optionally a dict kept for one armature and action, in which the result is
    kept and found again for the same bone and frames (the motion and the joint positions of
    an armature read its rotation curves once)."""
    key = (pose_bone.name, float(frames[0]), float(frames[-1]), len(frames))
    if sampled is not None and key in sampled:
        return sampled[key]
    quat = _basis_quaternions(pose_bone, curves, frames)
    if sampled is not None:
        sampled[key] = quat
    return quat


def _basis_quaternions(pose_bone, curves, frames):
    base = pose_bone.path_from_id() + "."  # names escaped as the curves have them
    mode = pose_bone.rotation_mode
    if mode == "QUATERNION":
        wxyz = channel(curves, base + "rotation_quaternion", 4, pose_bone.rotation_quaternion,
                       frames)
        quat = wxyz[:, [1, 2, 3, 0]]
    elif mode == "AXIS_ANGLE":
        axis_angle = channel(curves, base + "rotation_axis_angle", 4,
                             pose_bone.rotation_axis_angle, frames)
        norm = np.linalg.norm(axis_angle[:, 1:], axis=1, keepdims=True)
        half = axis_angle[:, :1] / 2
        quat = np.concatenate([axis_angle[:, 1:] / np.maximum(norm, 1e-12) * np.sin(half),
                               np.cos(half)], axis=1)
        quat[norm[:, 0] == 0] = (0.0, 0.0, 0.0, 1.0)  # no axis: no rotation, as in Blender
    else:  # Euler: the first axis of the mode turns first, about the bone's fixed axes
        euler = channel(curves, base + "rotation_euler", 3, pose_bone.rotation_euler, frames)
        quat = quaternions.from_euler(mode.lower(),
                                      euler[:, ["XYZ".index(axis) for axis in mode]])
    return quat / np.linalg.norm(quat, axis=1, keepdims=True)


def _plain_bone(pose_bone):
    """True when Blender poses the bone as ``parent_pose @ offset @ basis``."""
    bone = pose_bone.bone
    live = any(constraint.enabled for constraint in pose_bone.constraints)
    return (not live and bone.use_inherit_rotation
            and bone.inherit_scale == "FULL" and bone.use_local_location
            and not bone.use_relative_parent)


def _action_alone(obj):
    """The action whose curves alone pose ``obj`` (no NLA, drivers, blending), else None."""
    anim = obj.animation_data
    if anim is None or anim.action is None or len(anim.drivers) or anim.use_tweak_mode:
        return None
    if anim.action_influence != 1.0 or anim.action_blend_type != "REPLACE":
        return None
    if anim.use_nla and any(not track.mute and len(track.strips) for track in anim.nla_tracks):
        return None
    data_anim = obj.data.animation_data
    if data_anim is not None and (data_anim.action is not None or len(data_anim.drivers)):
        return None
    return anim.action


def _bone_curves(obj, action):
    """{(data_path, index): F-curve} of the bones' transforms, or None if any other curve (the
    object's own transform, say) or a muted one could change the pose."""
    curves = {}
    for fcurve in animation.fcurves(action, obj):
        path = fcurve.data_path
        if not path.startswith("pose.bones["):
            if path.split(".")[-1].split("[")[0] in _TRANSFORMS or path.startswith("delta_"):
                return None  # the object itself moves
            continue
        if fcurve.mute or (fcurve.group is not None and fcurve.group.mute):
            return None
        curves[(path, fcurve.array_index)] = fcurve
    return curves


def pose_matrices(obj, frames, sampled=None):
    """Every pose bone's matrix in armature space at ``frames`` (shape (n,)), by forward
    kinematics on the action: ``(names, (n, bones, 4, 4))``, or None when the armature has
    something this does not reproduce (enabled constraints, drivers, NLA, a moving object, a
    parent, bones with other inheritance, the rest position shown). ``sampled``: see
    :func:`basis_quaternions`."""
    posed = bone_poses(obj, frames, sampled)
    if posed is None:
        return None
    names, poses = posed
    return names, np.stack(poses, axis=1)


def bone_poses(obj, frames, sampled=None):
    """:func:`pose_matrices` as ``(names, [(n, 4, 4) per bone])``, each bone's matrices
    contiguous (stacking them copies every matrix, about 0.06 s for 7,000 frames of 23
    bones, where the joints' positions need two of their columns)."""
    action = _action_alone(obj)
    if (action is None or obj.parent is not None or len(obj.constraints)
            or obj.data.pose_position != "POSE"
            or not all(_plain_bone(pose_bone) for pose_bone in obj.pose.bones)):
        return None
    curves = _bone_curves(obj, action)
    if curves is None:
        return None
    frames = np.asarray(frames, dtype=np.float64)
    pose_bones = list(obj.pose.bones)
    index = {pose_bone.name: b for b, pose_bone in enumerate(pose_bones)}
    posed = [None] * len(pose_bones)  # (n, 4, 4) each, contiguous for the products

    def pose(b):
        if posed[b] is not None:
            return posed[b]
        pose_bone = pose_bones[b]
        bone = pose_bone.bone
        rest = np.array(bone.matrix_local)
        base = pose_bone.path_from_id() + "."  # names escaped as the curves have them
        basis = np.zeros((len(frames), 4, 4))
        scale = channel(curves, base + "scale", 3, pose_bone.scale, frames)
        rotation = quaternions.matrices(basis_quaternions(pose_bone, curves, frames,
                                                             sampled))
        basis[:, :3, :3] = rotation * scale[:, None]
        if not bone.use_connect:  # a connected bone's head stays on its parent's tail
            basis[:, :3, 3] = channel(curves, base + "location", 3, pose_bone.location, frames)
        basis[:, 3, 3] = 1.0
        if bone.parent is None:
            posed[b] = rest @ basis
        else:
            offset = np.array(bone.parent.matrix_local.inverted()) @ rest
            posed[b] = pose(index[bone.parent.name]) @ (offset @ basis)
        return posed[b]

    return [pose_bone.name for pose_bone in pose_bones], [pose(b) for b in range(len(pose_bones))]
