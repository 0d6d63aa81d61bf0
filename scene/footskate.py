"""Footskate cleanup with Blender's own IK constraints (Kovar, Schreiner and Gleicher 2002).

For an armature's action: the paws are found by structure and motion
(:func:`gait_analogy.gait.paws.find_paws`), their plants are their stances as the one contact
detector finds them (:func:`gait_analogy.gait.footfalls.find_footfalls`, with the frames the paw
touches down and rolls off on, and those it is swept along at its ground level), cut where
the leg cannot reach them, each with its target, the tip's mean position over the plant.
Each limb chain (thigh to paw, upper arm to paw) gets one IK constraint on its paw bone,
aimed at a target empty keyed where the paw is held (:func:`gait_analogy.gait.footplant.held_path`:
on each plant, and around it the animated tip shifted by the offset it was held by, eased out;
raised a little where the leg would otherwise bend or stretch faster than the animated one,
:func:`footplant.paced_stretch`);
the IK's influence is keyed with the same eases (:func:`hold_weights`). A pole empty per limb
follows the animated knee or elbow, offset along the way it bends, so the IK keeps the limb's
own bending plane and the joint bends the right way. Where a target is out of the chain's
reach the root bone is lowered, eased in and out. The chains' rotations as Blender evaluates
them are then keyed into the action (:mod:`visual_bake`) and the helpers removed, unless they
are kept (an empty per plant added in by Copy Location constraints, the IK disabled, so the
baked action plays unchanged) to be edited.

Nothing changes before every check has passed; then only the given armature, its action (a
copy of it if other objects share it) and the helper objects made here are touched.
"""

from dataclasses import dataclass, field

import bpy
import numpy as np
from mathutils import Vector

from ..gait_analogy.errors import GaitAnalogyError
from ..gait_analogy.gait import footfalls, footplant
from ..gait_analogy.gait.paws import PAW_LABELS
from . import animation, armature, gaits, keys, visual_bake
from .keys import HELPER_KEY

CONSTRAINT_NAME = "Footplant"  # the IK; "Footplant 1", ... pull its target onto plants
_REACH = 0.97  # how far a chain may be stretched, as a fraction of its rest span
_LOWEST = 0.05  # the root is lowered by at most this fraction of the mean limb span
_PACE = 0.85  # a held leg bends at most this fraction of the animated leg's fastest, a frame
_RELEASE = 1.0  # a hold brings the paw back onto its path at most this many limb spans a second


@dataclass
class Cleanup:
    """What a cleanup did, per paw bone; speeds in m/s, angles in degrees, lengths in m."""

    chains: dict
    plants: dict
    frame_start: int
    frame_end: int
    action: str = ""  # the action cleaned
    copied: bool = False  # True if that is a copy made because others shared the action
    sliding_before: dict = field(default_factory=dict)
    sliding_after: dict = field(default_factory=dict)
    angle_change_outside: float = 0.0  # largest change of a chain joint angle off the plants
    pop_before: float = 0.0  # largest frame-to-frame change of a knee or elbow angle
    pop_after: float = 0.0
    pop_added: float = 0.0  # largest frame-to-frame change of what the cleanup did to one
    steps_before: dict = field(default_factory=dict)  # per paw bone, its knee's or elbow's
    steps_after: dict = field(default_factory=dict)  # largest step, deg/frame
    lowered: float = 0.0  # largest lowering of the root
    holds: dict = field(default_factory=dict)  # per paw bone, the hold's influence (frames,)
    helpers: tuple = ()  # names of the helper objects kept

    def ranges(self) -> dict:
        """Per paw bone, its plants as the action's inclusive frame ranges ("1-38, 62-98")."""
        return {paw: footplant.frame_ranges(plants, self.frame_start)
                for paw, plants in self.plants.items()}

    def summary(self) -> str:
        count = sum(len(p) for p in self.plants.values())
        before = _mean(self.sliding_before.values()) * 100
        after = _mean(self.sliding_after.values()) * 100
        less = f" ({1 - after / before:.0%} less)" if before > 0 else ""
        text = (f"{count} plants on {len(self.plants)} paws, frames {self.frame_start}-"
                f"{self.frame_end}: paw sliding {before:.1f} -> {after:.1f} cm/s{less}")
        if self.lowered > 0:
            text += f", root lowered up to {self.lowered * 100:.1f} cm"
        if self.copied:
            text += f"; the action was shared, the cleaned copy is {self.action!r}"
        return text


def _mean(values):
    values = [v for v in values if np.isfinite(v)]
    return float(np.mean(values)) if values else 0.0


def clean_footskate(context, obj, *, paws=None, blend=0.1, keep_helpers=False) -> Cleanup:
    """Hold the paws of armature ``obj`` (in ``context``'s view layer) still during their
    plants; see the module docstring. The scene stays on its frame, selection and active object.

    ``paws``: ``{"LH": bone, "LF": bone, "RH": bone, "RF": bone}`` (default: found, see
    :func:`paws.find_paws`); ``blend``: seconds over which each hold eases in and out.
    The plants are the paws' stances (:func:`footfalls.find_footfalls`, with the frames the
    paw touches down and rolls off on). Returns a :class:`Cleanup`.
    """
    action = _action(obj)
    start, end = (int(round(f)) for f in action.frame_range)
    if end - start < 2:
        raise GaitAnalogyError(f"armature {obj.name!r}: its action has fewer than 3 frames")
    fps = armature.frame_rate(obj)
    if not blend >= 0:
        raise GaitAnalogyError(f"the blend time must be 0 s or more; got {blend}")
    blend = int(round(blend * fps))
    names, matrices = armature.bone_matrices(obj, start, end)
    heads, tails = armature.heads_and_tails(obj, names, matrices)
    bones, chains = limbs(obj, names, heads, tails, paws)
    middle = {bones[label]: at for label, at in footplant.knee_or_elbow(
        {label: chains[bones[label]] for label in PAW_LABELS}).items()}
    _refuse_other_constraints(obj, chains)
    index = {name: i for i, name in enumerate(names)}
    reach = {paw: _span(obj, chain) for paw, chain in chains.items()}
    tips = np.stack([tails[:, index[bones[label]]] for label in PAW_LABELS], axis=1)
    try:
        found = footfalls.find_footfalls(tips, fps, rolling=True)
    except GaitAnalogyError as error:
        raise GaitAnalogyError(f"armature {obj.name!r}: {error}") from None
    result = Cleanup(chains, {}, start, end)
    weights, targets = {}, {}
    for label in PAW_LABELS:
        paw = bones[label]
        tip = tails[:, index[paw]]
        top = heads[:, index[chains[paw][0]]]
        plants = footplant.within_reach(footplant.plants_of(found.stances(label), tip), tip,
                                        top, reach[paw])
        result.plants[paw] = plants
        result.sliding_before[paw] = footplant.sliding_speed(tip, fps, plants)
        weights[paw] = hold_weights(obj, chains, tip, plants, fps, blend)
        result.holds[paw] = weights[paw].sum(axis=0)
        targets[paw] = footplant.held_path(tip, plants, weights[paw])
    if not any(result.plants.values()):
        raise GaitAnalogyError(
            f"armature {obj.name!r}: no paw of {', '.join(chains)} is ever planted; check "
            "the paw bones"
        )
    held = [paw for paw in chains if result.plants[paw]]
    drop = footplant.root_drop(
        np.stack([heads[:, index[chains[p][0]]] for p in held]),
        np.stack([targets[p] for p in held]),
        np.stack([weights[p].sum(axis=0) for p in held]),
        np.array([reach[p] * _REACH for p in held]), blend,
        np.minimum(_LOWEST * float(np.mean(list(reach.values()))),
                   _room_below(tails, index, result.plants, weights)))
    heads[..., 2] -= drop[:, None]  # where the joints will be once the root is lowered
    lift = np.outer(drop, [0.0, 0.0, 1.0])  # a held paw keeps its height: the legs bend more
    tails[..., 2] -= drop[:, None]
    bends = {paw: footplant.bend_directions(heads[:, index[chains[paw][0]]],
                                            heads[:, index[chains[paw][middle[paw]]]],
                                            tails[:, index[paw]]) for paw in held}
    axes = {paw: (matrices[:, index[chains[paw][0]], :3, 0],
                  matrices[:, index[chains[paw][0]], :3, 2]) for paw in held}
    # Everything is checked: from here on the scene changes.
    remove_helpers(context, obj)
    action = _own_action(obj, action, result)
    if drop.any():
        _lower_root(obj, action, start, drop)
        result.lowered = float(drop.max())
    helpers, held_targets, paths = [], {}, {}
    try:
        for paw in held:
            chain = chains[paw]
            tip = tails[:, index[paw]] + lift
            paths[paw] = footplant.paced_stretch(
                heads[:, index[chain[0]]], np.where(np.isnan(targets[paw]), tip, targets[paw]),
                tip, weights[paw].sum(axis=0), reach[paw] * _REACH, _PACE)
            made, held_targets[paw] = _hold(
                context, obj, action, paw, chain, weights[paw], heads[:, index[chain[0]]],
                heads[:, index[chain[middle[paw]]]], tip, paths[paw], bends[paw], axes[paw],
                reach[paw], start)
            helpers += made
        holding = np.flatnonzero(np.any([weights[p].sum(axis=0) > 0 for p in held], axis=0))
        visual_bake.bake_rotations(obj, action, [b for p in held for b in chains[p]],
                                   start + holding, (start, end))
        if keep_helpers:
            for paw in held:
                helpers += _editable_plants(obj, held_targets[paw], paw, result.plants[paw],
                                            weights[paw], paths[paw], reach[paw], start)
    except BaseException:
        _remove(context, obj, action, helpers)
        raise
    if keep_helpers:
        for paw in chains:
            for constraint in obj.pose.bones[paw].constraints:
                if constraint.name == CONSTRAINT_NAME:
                    constraint.enabled = False
        result.helpers = tuple(h.name for h in helpers)
    else:
        _remove(context, obj, action, helpers)
    _, heads_after, tails_after = armature.joint_positions(obj, start, end)
    _figures(result, index, middle, fps, weights, heads, tails, heads_after, tails_after)
    return result


def hold_weights(obj, chains, tip, plants, fps, blend):
    """Each plant's share of the hold of a paw tip (frames, 3) of armature ``obj`` with limb
    ``chains`` (plants, frames; :func:`footplant.influence`): eased in and out over ``blend``
    frames, or longer where the paw is held far from its animated path, so that it goes back
    onto it at no more than ``_RELEASE`` mean limb spans a second."""
    span = float(np.mean([_span(obj, chain) for chain in chains.values()]))
    ramps = footplant.release_frames(tip, plants, blend, fps / (_RELEASE * span))
    return footplant.influence(plants, len(tip), ramps)


def _own_action(obj, action, result):
    """The action to clean: ``action``, or a copy for ``obj`` if other objects play it too."""
    result.action = action.name
    if action.users - int(action.use_fake_user) <= 1:
        return action
    copy = action.copy()
    copy.name = f"{action.name} cleaned"
    obj.animation_data.action = copy
    result.action, result.copied = copy.name, True
    return copy


def _action(obj):
    if obj is None or obj.type != "ARMATURE":
        raise GaitAnalogyError(f"{getattr(obj, 'name', obj)!r} is not an armature")
    action = obj.animation_data.action if obj.animation_data else None
    if action is None:
        raise GaitAnalogyError(f"armature {obj.name!r} has no action to clean")
    return action


def limbs(obj, names, heads, tails, paws=None):
    """The paw bones ``{"LH": bone, ...}`` and the limb chains (paw bone -> bone names, top to
    paw) of armature ``obj`` from its bones' world positions (frames, bones, 3) over its action
    (``names`` as :func:`armature.joint_positions` gives); ``paws`` names them, else they are
    found (:func:`paws.find_paws`)."""
    try:
        found = gaits.paw_points(obj, names, heads, tails, paws)
        bones = {label: names[j] for label, j in found.paw_bones().items()}
        return bones, footplant.ik_chains(names, found.parents[:found.bones],
                                          [bones[p] for p in PAW_LABELS])
    except GaitAnalogyError as error:
        raise GaitAnalogyError(f"armature {obj.name!r}: {error}") from None


def _refuse_other_constraints(obj, chains):
    for chain in chains.values():
        for bone in chain:
            others = [c.name for c in obj.pose.bones[bone].constraints
                      if not (c.type == "IK" and c.name == CONSTRAINT_NAME)]
            if others:
                raise GaitAnalogyError(
                    f"bone {bone!r} of armature {obj.name!r} has constraints "
                    f"({', '.join(others)}); apply or remove them before the cleanup bakes it"
                )


def _span(obj, chain):
    """The longest distance the chain can span: head to head down the chain, then the tip (m)."""
    world = obj.matrix_world
    points = [world @ obj.data.bones[b].head_local for b in chain]
    points.append(world @ obj.data.bones[chain[-1]].tail_local)
    return float(sum((b - a).length for a, b in zip(points[:-1], points[1:], strict=True)))


def _room_below(tails, index, plants, weights):
    """(frames,) m: how far the root may go down before a paw not (fully) held goes below its
    own ground level (its median height over its plants)."""
    room = np.full(tails.shape[0], np.inf)
    for paw, paw_plants in plants.items():
        if not paw_plants:
            continue
        z = tails[:, index[paw], 2]
        ground = np.median(np.concatenate([z[p.start:p.stop] for p in paw_plants]))
        free = weights[paw].sum(axis=0) < 1.0
        room[free] = np.minimum(room[free], np.maximum(z[free] - ground, 0.0))
    return room


def _lower_root(obj, action, start, drop):
    """Add a world-space lowering (frames,) m to the root bone's location curves."""
    root = armature.root_bone(obj)
    pose_root = obj.pose.bones[root.name]
    world_to_bone = (root.matrix_local.to_3x3().inverted()
                     @ obj.matrix_world.to_3x3().inverted())
    shift = np.outer(-drop, np.array(world_to_bone @ Vector((0.0, 0.0, 1.0))))
    frames = start + np.arange(len(drop), dtype=np.float64)
    path = f'pose.bones["{root.name}"].location'
    curves = {fc.array_index: fc for fc in animation.fcurves(action, obj) if fc.data_path == path}
    for axis in range(3):
        if axis in curves:
            values = animation.sample_curve(curves[axis], frames)
        else:
            values = np.full(len(frames), pose_root.location[axis])
        animation.write_curve(action, obj, path, axis, frames, values + shift[:, axis],
                              group=root.name)


def _hold(context, obj, action, paw, chain, weights, top, middle, tip, path, bend, axes,
          reach, start):
    """The pole, the target and the IK constraint for one paw: ``(helpers made, target)``.

    The IK aims at one target empty per paw, keyed on ``path`` (frames, 3), where the paw is
    held (:func:`footplant.held_path`; the animated ``tip`` where free), while the IK's own
    influence blends the solved chain in and out. (Blender's IK does not leave a
    chain alone at zero influence, so there is one IK constraint per paw, not one per plant.)
    """
    collection = obj.users_collection[0] if obj.users_collection else context.collection
    frames = start + np.arange(len(tip), dtype=np.float64)
    pole = _helper(collection, obj, f"{obj.name} {paw} pole", "SINGLE_ARROW", reach * 0.2)
    pole_action = animation.new_action(pole, pole.name)
    placed = middle + bend * reach
    for axis in range(3):
        animation.write_curve(pole_action, pole, "location", axis, frames, placed[:, axis])
    target = _helper(collection, obj, f"{obj.name} {paw} target", "PLAIN_AXES", reach * 0.1)
    _key_location(target, path, frames)
    pole_angles = footplant.pole_angles(axes[0], axes[1], top, tip, placed)
    bone = obj.pose.bones[paw]
    constraint = bone.constraints.new("IK")
    constraint.name = CONSTRAINT_NAME
    constraint.target = target
    constraint.pole_target = pole
    constraint.chain_count = len(chain)
    constraint.use_tail = True
    constraint.use_stretch = False
    path = f'{bone.path_from_id()}.constraints["{constraint.name}"].'
    animation.write_curve(action, obj, path + "influence", 0, frames, weights.sum(axis=0),
                          group=CONSTRAINT_NAME)
    animation.write_curve(action, obj, path + "pole_angle", 0, frames, pole_angles,
                          group=CONSTRAINT_NAME)
    return [pole, target], target


def _key_location(empty, positions, frames):
    """Key an empty's location (positions (frames, 3), world) on ``frames``, in its own action."""
    empty_action = (empty.animation_data.action if empty.animation_data
                    and empty.animation_data.action else animation.new_action(empty, empty.name))
    for axis in range(3):
        animation.write_curve(empty_action, empty, "location", axis, frames, positions[:, axis])


def _editable_plants(obj, target, paw, plants, weights, path, reach, start):
    """For a kept cleanup: an empty per plant (move it to move the plant), whose location a
    Copy Location constraint of the paw's target adds, scaled by the plant's influence, to the
    target's keyed path (``path``, where the paw is held, less that share of each plant's
    empty): the same targets as baked, to edit. Returns the empties."""
    collection = target.users_collection[0]
    frames = start + np.arange(len(path), dtype=np.float64)
    spots, keyed_path = [], path.copy()
    for i, (plant, w) in enumerate(zip(plants, weights, strict=True)):
        spot = _helper(collection, obj, f"{obj.name} {paw} plant {i + 1}", "SPHERE",
                       reach * 0.05)
        spot.location = Vector(plant.target)
        spots.append(spot)
        copy = target.constraints.new("COPY_LOCATION")
        copy.name = f"{CONSTRAINT_NAME} {i + 1}"
        copy.target = spot
        copy.use_offset = True  # adds the empty's location, times the influence
        copy.use_z = False  # held where it stands; the paw's own height (rolling) is kept
        keyed_path[:, :2] -= w[:, None] * plant.target[:2]
        keyed = np.flatnonzero(w > 0)
        first, last = max(keyed[0] - 1, 0), min(keyed[-1] + 1, len(w) - 1)
        animation.write_curve(target.animation_data.action, target,
                              f'constraints["{copy.name}"].influence', 0,
                              frames[first : last + 1], w[first : last + 1])
    _key_location(target, keyed_path, frames)
    return spots


def _helper(collection, obj, name, display, size):
    empty = bpy.data.objects.new(name, None)
    empty.empty_display_type = display
    empty.empty_display_size = size
    empty[HELPER_KEY] = obj.name
    collection.objects.link(empty)
    return empty


def remove_helpers(context, obj):
    """Remove the footskate helpers a kept cleanup left on ``obj`` (constraints, empties)."""
    action = obj.animation_data.action if obj.animation_data else None
    helpers = [o for o in bpy.data.objects if keys.read(o, HELPER_KEY) == obj.name]
    _remove(context, obj, action, helpers)


def _remove(context, obj, action, helpers):
    for pose_bone in obj.pose.bones:
        for constraint in list(pose_bone.constraints):
            if constraint.name == CONSTRAINT_NAME and constraint.type == "IK":
                pose_bone.constraints.remove(constraint)
    if action is not None:
        curves = animation.fcurves(action, obj)
        mine = f'.constraints["{CONSTRAINT_NAME}"].'
        for fcurve in [fc for fc in curves if mine in fc.data_path]:
            curves.remove(fcurve)
    for helper in helpers:
        helper_action = helper.animation_data.action if helper.animation_data else None
        bpy.data.objects.remove(helper)
        if helper_action is not None and helper_action.users == 0:
            bpy.data.actions.remove(helper_action)
    context.view_layer.update()


def _figures(result, index, middle, fps, weights, heads, tails, heads_after, tails_after):
    """Sliding after the cleanup, joint angle changes off the plants, knee and elbow steps
    (``middle``: per paw bone, the knee's or elbow's place in its chain)."""
    changes, added = [0.0], [0.0]
    for paw, chain in result.chains.items():
        result.sliding_after[paw] = footplant.sliding_speed(
            tails_after[:, index[paw]], fps, result.plants[paw])
        free = weights[paw].sum(axis=0) == 0
        for joint in range(1, len(chain)):
            before = _joint_angle(heads, tails, index, chain, joint)
            after = _joint_angle(heads_after, tails_after, index, chain, joint)
            changes.append(float(np.abs(after - before)[free].max(initial=0.0)))
            if joint == middle[paw]:
                result.steps_before[paw] = float(np.abs(np.diff(before)).max())
                result.steps_after[paw] = float(np.abs(np.diff(after)).max())
                added.append(float(np.abs(np.diff(after - before)).max()))
    result.angle_change_outside = max(changes)
    result.pop_before = max(result.steps_before.values())
    result.pop_after = max(result.steps_after.values())
    result.pop_added = max(added)


def _joint_angle(heads, tails, index, chain, joint):
    """Angle (frames,) in degrees at the head of ``chain[joint]`` between it and its parent."""
    above = heads[:, index[chain[joint - 1]]]
    at = heads[:, index[chain[joint]]]
    below = tails[:, index[chain[joint]]]
    return footplant.joint_angle(above, at, below)

