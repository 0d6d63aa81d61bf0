"""A marker collection read back from the scene, and the dog's armature built from it.

A marker collection holds one empty per marker, named by its label (the C3D importer makes
one per file, keeping the label in the empty's ``keys.LABEL_KEY`` property and the file in
``keys.SOURCE_KEY``), with ``location`` keyed on every frame the marker is seen, or sampled at every
frame with the gaps where ``hide_viewport`` is keyed on. The empties are only read: the
armature and its action are new.
"""

import re
from pathlib import Path

import numpy as np

from ..gait_analogy.capture import skeleton_from_markers
from ..gait_analogy.errors import GaitAnalogyError
from . import animation, armature, keys
from .keys import LABEL_KEY, SOURCE_KEY

_DUPLICATE_SUFFIX = re.compile(r"\.\d{3}$")  # Blender's ".001" for a repeated object name
_GAP_FACTOR = 1.5  # keys further apart than this times their usual spacing bound a gap


def _label(obj):
    return str(keys.read(obj, LABEL_KEY) or _DUPLICATE_SUFFIX.sub("", obj.name))


def _location_curves(obj):
    anim = obj.animation_data
    if anim is None or anim.action is None:
        return None
    curves = {fc.array_index: fc for fc in animation.fcurves(anim.action, obj)
              if fc.data_path == "location"}
    return curves if len(curves) == 3 else None


def _points(fcurve):
    """(frame, value) of a curve's keys, or of its sampled points if it has no keys: (n, 2)."""
    points = fcurve.keyframe_points if len(fcurve.keyframe_points) else fcurve.sampled_points
    co = np.empty(2 * len(points))
    points.foreach_get("co", co)
    return co.reshape(-1, 2)


def _hidden(obj, frames):
    """(frames,) bool: where the empty's keyed ``hide_viewport`` (constant) hides it."""
    hide = [fc for fc in animation.fcurves(obj.animation_data.action, obj)
            if fc.data_path == "hide_viewport"]
    if not hide or not len(hide[0].keyframe_points):
        return np.zeros(len(frames), dtype=bool)
    keys = _points(hide[0])
    index = np.clip(np.searchsorted(keys[:, 0], frames + 1e-6, side="right") - 1, 0, None)
    return keys[index, 1] > 0.5


def read_marker_collection(name, marker_empties):
    """Labels, positions (frames, markers, 3) in scene units with NaN where a marker has no
    key, the first scene frame sampled, and the empties read, from the marker empties of the
    collection ``name``.

    Every whole scene frame from the first to the last key of any marker is sampled; a frame
    between two keys further apart than 1.5 times the marker's usual key spacing, or where the
    empty is hidden, is a gap.
    """
    empties = [(obj, _location_curves(obj)) for obj in marker_empties]
    empties = [(obj, curves) for obj, curves in empties if curves is not None]
    if not empties:
        raise GaitAnalogyError(
            f"collection {name!r} has no empties with animated locations (import "
            f"a C3D capture first: one empty per marker)")
    keyed = {obj.name: _points(curves[0])[:, 0] for obj, curves in empties}
    first = int(np.ceil(min(k.min() for k in keyed.values() if len(k))))
    last = int(np.floor(max(k.max() for k in keyed.values() if len(k))))
    frames = np.arange(first, last + 1, dtype=np.float64)
    positions = np.full((len(frames), len(empties), 3), np.nan)
    for i, (obj, curves) in enumerate(empties):
        keys = np.sort(keyed[obj.name])
        if len(keys) < 2:
            continue
        spacing = np.median(np.diff(keys))
        after = np.clip(np.searchsorted(keys, frames, side="right"), 1, len(keys) - 1)
        inside = (frames >= keys[0] - 1e-6) & (frames <= keys[-1] + 1e-6)
        bridged = keys[after] - keys[after - 1] <= _GAP_FACTOR * spacing + 1e-6
        on_key = np.isclose(keys[after - 1], frames) | np.isclose(keys[after], frames)
        seen = inside & (bridged | on_key) & ~_hidden(obj, frames)
        for axis in range(3):
            positions[seen, i, axis] = animation.sample_curve(curves[axis], frames[seen])
    labels = [_label(obj) for obj, _ in empties]
    return labels, positions, first, [obj for obj, _ in empties]


def _capture_file(empties):
    """The C3D file the markers came from (``SOURCE_KEY`` of the empties), or None."""
    for obj in empties:
        path = keys.read(obj, SOURCE_KEY)
        if path and Path(str(path)).is_file():
            return Path(str(path))
    return None


def build_armature(context, name, marker_empties):
    """A new armature in ``context``'s scene with the dog's skeleton and its motion baked from
    ``marker_empties``, the empties of the marker collection ``name``; the empties are only
    read, and the scene's frame range is left as it is.

    Returns ``(obj, result)``: the armature and the :class:`skeleton_from_markers.Reconstruction`,
    with its warnings.
    """
    scene = context.scene
    labels, positions, first, empties = read_marker_collection(name, marker_empties)
    rate = scene.render.fps / scene.render.fps_base
    path = _capture_file(empties)
    measurements = {}
    if path is not None and path.suffix.lower() == ".c3d":
        measurements = skeleton_from_markers.read_markers(path)[3]
    result = skeleton_from_markers.rebuild(
        labels, positions * scene.unit_settings.scale_length, rate,
        measurements=measurements, capture_path=path,
        source=f"marker collection {name!r}", first_frame=first)
    obj = armature.create_armature(context, scene.collection, f"{name} skeleton",
                                   result.skeleton)
    armature.write_motion(obj, result.motion, obj.name, first + result.first)
    obj[armature.FPS_KEY] = rate
    return obj, result
