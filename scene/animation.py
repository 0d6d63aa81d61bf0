"""The one place that knows how Blender stores animation, for Blender 4.2 LTS up to 5.x.

Blender 4.2 keeps an action's F-curves in ``Action.fcurves``. Blender 4.4 introduced layered
actions: F-curves live in a channelbag per action slot, on a keyframe strip of a layer, and
``Action.fcurves`` is gone in 5.0. Everything else in the extension reads and writes F-curves
through these functions.
"""

import bpy
import numpy as np

_LAYERED = bpy.app.version >= (4, 4, 0)


def new_action(id_owner, name, *, share=None):
    """Create an action named ``name`` and assign it to ``id_owner`` (an object).

    Returns the action. On layered-action Blender a slot for ``id_owner`` is created and
    assigned as well. With ``share`` (an action from an earlier call), layered-action Blender
    gives ``id_owner`` its own slot in that action and returns it; Blender 4.2, whose actions
    hold one set of curves for all their users, creates a new action instead.
    """
    shared = share is not None and _LAYERED
    action = share if shared else bpy.data.actions.new(name)
    anim = id_owner.animation_data or id_owner.animation_data_create()
    anim.action = action
    if _LAYERED:
        if shared or anim.action_slot is None:
            slot = action.slots.new(id_type=id_owner.id_type, name=id_owner.name)
            anim.action_slot = slot
    return action


def _channelbag(action, id_owner, create):
    """The channelbag of ``id_owner``'s slot in ``action`` (layered actions), or None.

    With ``create`` the action's first layer, its keyframe strip and the channelbag are made
    where missing: the strip's ``channelbag(slot, ensure=True)`` of Blender 4.4 and newer, not
    5.0's ``anim_utils`` helpers, which 4.4 and 4.5 do not have.
    """
    anim = id_owner.animation_data
    slot = anim.action_slot if anim is not None and anim.action == action else None
    if slot is None:
        slot = action.slots[0] if len(action.slots) else None
    if slot is None:
        return None
    if not len(action.layers):
        if not create:
            return None
        action.layers.new("Layer")
    strips = action.layers[0].strips
    if not len(strips):
        if not create:
            return None
        strips.new(type="KEYFRAME")
    return strips[0].channelbag(slot, ensure=create)


def fcurves(action, id_owner):
    """The F-curves that animate ``id_owner`` in ``action`` (an empty tuple if none)."""
    if not _LAYERED:
        return action.fcurves
    bag = _channelbag(action, id_owner, create=False)
    return bag.fcurves if bag is not None else ()


def _curves_and_groups(action, id_owner):
    """The F-curves and groups that animate ``id_owner`` in ``action``, made where missing."""
    if _LAYERED:
        bag = _channelbag(action, id_owner, create=True)
        return bag.fcurves, bag.groups
    return action.fcurves, action.groups


def _emptied_curve(curves, data_path, index, group):
    """The F-curve ``data_path[index]`` of ``curves``, made where missing and put in ``group``
    (an action group, or None), without keys."""
    fcurve = curves.find(data_path, index=index)
    if fcurve is not None and len(fcurve.sampled_points):  # points that clear() leaves
        curves.remove(fcurve)
        fcurve = None
    if fcurve is None:
        fcurve = curves.new(data_path, index=index)
    else:
        fcurve.keyframe_points.clear()
    if group is not None and fcurve.group != group:
        fcurve.group = group
    return fcurve


def _group(groups, name):
    """The group named ``name`` in ``groups``, made where missing; None for None."""
    return None if name is None else groups.get(name) or groups.new(name)


def write_samples(action, id_owner, data_path, first, values, *, group=None):
    """Write the F-curves ``data_path[0]`` to ``data_path[k - 1]`` as sampled points: column
    ``i`` of ``values`` (n, k) at the whole frames ``first`` to ``first + n - 1`` (16 bytes a
    point against about 72 for a key; played back, drawn and read like keys, not editable as
    keys). Returns the F-curves."""
    curves, groups = _curves_and_groups(action, id_owner)
    group = _group(groups, group)
    points = np.empty((len(values), 2), dtype=np.float32)
    points[:, 0] = np.arange(first, first + len(values))
    written = []
    for index in range(values.shape[1]):
        fcurve = _emptied_curve(curves, data_path, index, group)
        # one key makes the curve; converting it to samples makes a point per whole frame,
        # which then take the values (a flat curve is the quickest for Blender to sample:
        # 3.0 ms for 200,000 points against 4.4 ms between two keys)
        fcurve.keyframe_points.add(1)
        fcurve.convert_to_samples(first, first + len(values))
        points[:, 1] = values[:, index]
        fcurve.sampled_points.foreach_set("co", points.ravel())
        written.append(fcurve)
    return written


def write_curve(action, id_owner, data_path, index, frames, values, *, group=None,
                interpolation="LINEAR"):
    """Write one F-curve in bulk: a keyframe at each of ``frames`` with ``values``.

    ``frames`` and ``values`` have shape (n,). Non-finite values are left out, so a gap in the
    data stays a gap (no key) instead of becoming zero. Interpolation is linear by default,
    which shows captured samples as they are; "CONSTANT" holds each value until the next key
    (for on/off channels). Returns the F-curve.
    """
    frames = np.asarray(frames, dtype=np.float64)
    values = np.asarray(values, dtype=np.float64)
    keep = np.isfinite(values)
    curves, groups = _curves_and_groups(action, id_owner)
    fcurve = _emptied_curve(curves, data_path, index, _group(groups, group))
    count = int(keep.sum())
    fcurve.keyframe_points.add(count)
    # float32 is what keyframes store, and foreach_set copies it without a per-item conversion
    co = np.empty((count, 2), dtype=np.float32)
    co[:, 0] = frames[keep]
    co[:, 1] = values[keep]
    in_order = interpolation != "BEZIER" and bool((np.diff(co[:, 0]) > 0).all())
    # keys already in time order that no Bezier segment joins get their handles on the keys
    # themselves, where the Graph Editor's view of the curve counts them, instead of update()
    # (sort and handle fit, 5 times slower: 0.9 s against 0.16 s for 189 curves of 20,000 keys;
    # Blender refits them when a key is edited): "co_ui" moves a key with its handles, and the
    # keys just added are all at (0, 0), handles included, so one pass puts all three at ``co``
    # (half the time of setting "co", "handle_left" and "handle_right" one by one)
    fcurve.keyframe_points.foreach_set("co_ui" if in_order else "co", co.ravel())
    # an enum takes a list faster than a numpy array (3x, measured on 5.0)
    fcurve.keyframe_points.foreach_set("interpolation", [_INTERPOLATION[interpolation]] * count)
    if not in_order:
        fcurve.update()
    return fcurve


_INTERPOLATION = {
    item.identifier: item.value
    for item in bpy.types.Keyframe.bl_rna.properties["interpolation"].enum_items
}


def sample_curve(fcurve, frames):
    """Evaluate an F-curve at ``frames`` (shape (n,)); returns values of shape (n,).

    The keys are read in bulk: a frame on a key takes the key's value, a frame inside a linear
    or constant segment (or beyond the keys with constant extrapolation) is interpolated on the
    arrays, as Blender does; only the frames inside other segments (Bezier, easings) and curves
    with modifiers or keys out of time order go through ``fcurve.evaluate``.
    """
    frames = np.asarray(frames, dtype=np.float64)
    points = fcurve.keyframe_points
    count = len(points)
    if not count or len(fcurve.modifiers):
        return _evaluate(fcurve, frames)
    co = np.empty(2 * count, dtype=np.float32)
    points.foreach_get("co", co)
    keys, values = co[0::2].astype(np.float64), co[1::2].astype(np.float64)
    if (np.diff(keys) <= 0).any():
        return _evaluate(fcurve, frames)
    nearest = np.searchsorted(keys, frames)
    hit = (nearest < count) & (keys[np.minimum(nearest, count - 1)] == frames)
    if hit.all():  # every frame on a key, as for captures keyed on every frame
        return values[nearest]
    out = np.full(len(frames), np.nan)
    out[hit] = values[nearest[hit]]
    kinds = np.empty(count, dtype=np.int32)
    points.foreach_get("interpolation", kinds)
    segment = np.clip(nearest - 1, 0, max(count - 2, 0))  # the key before, for frames between
    outside = ~hit & ((frames < keys[0]) | (frames > keys[-1]))
    if fcurve.extrapolation == "CONSTANT":
        out[outside] = np.where(frames[outside] < keys[0], values[0], values[-1])
    inside = ~hit & ~outside
    kind = kinds[segment]
    held = inside & (kind == _INTERPOLATION["CONSTANT"])
    out[held] = values[segment[held]]
    straight = inside & (kind == _INTERPOLATION["LINEAR"])
    k = segment[straight]
    share = (frames[straight] - keys[k]) / (keys[k + 1] - keys[k])
    out[straight] = values[k] + share * (values[k + 1] - values[k])
    rest = np.isnan(out)
    out[rest] = _evaluate(fcurve, frames[rest])
    return out


def _evaluate(fcurve, frames):
    """``fcurve.evaluate`` at each of ``frames`` (shape (n,)), one call a frame."""
    return np.fromiter((fcurve.evaluate(f) for f in frames), dtype=np.float64, count=len(frames))


def play_in_nla(id_owner, action, slot_of, *, frame_start, action_range, scale=1.0):
    """Play ``action`` on ``id_owner`` as one NLA strip, leaving the action as it is.

    The strip starts at scene frame ``frame_start``, plays the action's frames
    ``action_range`` (first, last) at ``scale`` scene frames per action frame, and holds its
    last pose after. On layered-action Blender it plays the slot that ``slot_of`` (the action's
    own user) has. Returns the strip.
    """
    anim = id_owner.animation_data or id_owner.animation_data_create()
    track = anim.nla_tracks.new()
    track.name = action.name
    strip = track.strips.new(action.name, int(frame_start), action)
    wanted = slot_of.animation_data.action_slot if _LAYERED else None
    if wanted is not None and (strip.action_slot is None
                               or strip.action_slot.handle != wanted.handle):
        # only when it differs: bpy 5.0.1 crashes on assigning the slot a strip already has
        strip.action_slot_handle = wanted.handle
    strip.action_frame_start, strip.action_frame_end = action_range
    strip.scale = scale
    strip.frame_start_ui = frame_start
    strip.extrapolation = "HOLD_FORWARD"
    return strip
