"""A marker capture in the scene: one collection per file, one animated empty per marker.

Each empty's ``location`` is animated in one of three ways (``keys``):

- ``CAPTURE``: a key at every capture frame where the marker is seen (linear interpolation);
- ``SCENE``: a key at every whole scene frame where the marker is seen, interpolated linearly
  from the capture (fewer keys when the capture's rate is above the scene's);
- ``SAMPLES``: sampled F-curve points at every whole scene frame from the marker's first to its
  last sight (16 bytes each against about 72 for a key; not editable as keys), across gaps
  interpolated between the gap's ends.

Gaps are shown as gaps: ``hide_viewport`` and ``hide_render`` are keyed with constant
interpolation, on where a gap starts and off where the marker is seen again, so an empty
disappears while its marker is not seen instead of gliding across the gap. A marker that is
never seen gets an empty that is hidden and has no keys. Positions stay float32 (what keys
hold) and are converted one marker at a time, so memory follows the capture's own size.
"""

import math
from pathlib import Path

import bpy
import numpy as np

from ..gait_analogy.capture.c3d_points import all_finite
from . import animation
from .keys import LABEL_KEY, SOURCE_KEY

MARKER_SIZE = 0.01  # m, the empties' display size when the file gives no marker diameter


def scene_frames(capture, fps, *, start=None):
    """(frames,) scene frame of each capture frame, at the scene's ``fps``.

    The capture's own timing is kept: capture frame ``n`` is at ``(n - 1) / rate`` seconds,
    which is scene frame ``1 + seconds * fps`` (so at equal rates a capture frame keeps its own
    number). With ``start``, everything is shifted so the first capture frame is scene frame
    ``start``. Events map through :func:`time_to_frame` with the same shift.
    """
    return time_to_frame(capture, capture.times, fps, start=start)


def time_to_frame(capture, seconds, fps, *, start=None):
    """Scene frames of capture times ``seconds`` (array or float), see :func:`scene_frames`."""
    frames = 1.0 + np.asarray(seconds, dtype=np.float64) * fps
    if start is not None:
        frames = frames + (start - 1.0 - (capture.first_frame - 1) / capture.rate * fps)
    return frames


def _visibility_keys(seen):
    """(indices, hidden) of the frames where a marker's visibility changes, first frame included."""
    hidden = ~seen
    changes = np.flatnonzero(hidden[1:] != hidden[:-1]) + 1
    index = np.concatenate(([0], changes))
    return index, hidden[index].astype(np.float64)


KEYS = ("CAPTURE", "SCENE", "SAMPLES")


def whole_frames(frames):
    """How capture frames at scene ``frames`` (n,), increasing, map onto the whole scene frames
    between the first and the last: (whole frames (w,), capture frame below each (w,),
    weight of the one above (w,) float32), or None where the two coincide."""
    whole = np.arange(np.ceil(frames[0] - 1e-4), np.floor(frames[-1] + 1e-4) + 1)
    if len(whole) == len(frames) and np.allclose(whole, frames, rtol=0, atol=1e-4):
        return None
    if len(frames) < 2:
        return whole, np.zeros(len(whole), dtype=np.int64), np.zeros(len(whole), np.float32)
    position = np.interp(whole, frames, np.arange(len(frames), dtype=np.float64))
    below = np.minimum(position.astype(np.int64), len(frames) - 2)
    return whole, below, (position - below).astype(np.float32)


def at_whole_frames(grid, values):
    """Values (n, k) of capture frames at the whole frames of ``grid`` (:func:`whole_frames`),
    linearly interpolated: (w, k) float32. A whole frame next to a gap (a NaN neighbour) is
    NaN unless it falls on a seen capture frame."""
    _, below, weight = grid
    lower = values[below]
    if len(values) < 2:
        return lower
    upper = values[below + 1]
    result = lower + weight[:, None] * (upper - lower)
    result[weight == 0] = lower[weight == 0]
    result[weight == 1] = upper[weight == 1]
    return result


def _write_location(action, empty, label, frames, grid, positions, keys):
    """The three ``location`` curves of one marker, positions (frames, 3) with NaN gaps, at
    capture ``frames`` or at the whole frames of ``grid``."""
    if keys != "CAPTURE" and grid is not None:
        frames, positions = grid[0], at_whole_frames(grid, positions)
    if keys != "SAMPLES":
        for axis in range(3):
            animation.write_curve(action, empty, "location", axis, frames, positions[:, axis],
                                  group=label)
        return
    frames = np.round(frames)
    seen = np.flatnonzero(all_finite(positions))
    if not len(seen):  # seen only between two whole scene frames
        return
    span = slice(seen[0], seen[-1] + 1)
    frames, positions, seen = frames[span], positions[span], seen - seen[0]
    if len(seen) < len(frames):  # across a gap: a line between its ends
        positions = np.stack([np.interp(frames, frames[seen], positions[seen, axis])
                              for axis in range(3)], axis=1)
    animation.write_samples(action, empty, "location", int(frames[0]), positions, group=label)


def build_markers(scene, capture, name, *, frames, rotation=None, scale=1.0, keys="CAPTURE",
                  progress=None):
    """Create the collection ``name`` in ``scene`` with one empty per marker of ``capture``.

    Parameters
    ----------
    frames : (capture frames,) scene frame of each capture frame (see :func:`scene_frames`).
    rotation : (3, 3) applied to positions before ``scale`` (identity by default).
    scale : scene units per metre.
    keys : "CAPTURE", "SCENE" or "SAMPLES" (see the module docstring).
    progress : called with the number of markers done so far, optional.

    Returns the collection. All empties are animated by one action named ``name`` (a slot per
    empty) on Blender 4.4+, and by one action per empty on 4.2.
    """
    if keys not in KEYS:
        raise ValueError(f"keys must be one of {', '.join(KEYS)}; got {keys!r}")
    rotation = np.eye(3) if rotation is None else np.asarray(rotation, dtype=np.float64)
    transform = (rotation.T * scale).astype(np.float32)
    # Z up at scale 1, the usual case, changes nothing: the capture's own positions are used
    # (63 products of a strided (frames, 3) column took 23 ms at 20,000 frames)
    unchanged = np.array_equal(transform, np.eye(3))
    frames = np.asarray(frames, dtype=np.float64)
    grid = whole_frames(frames) if keys != "CAPTURE" and len(frames) else None
    seen = capture.valid
    # per marker, in one pass each over the capture: seen at all, throughout, first seen
    seen_at_all, seen_throughout, first_seen = (
        seen.any(axis=0), seen.all(axis=0), np.argmax(seen, axis=0))
    collection = bpy.data.collections.new(name)
    scene.collection.children.link(collection)
    diameter = capture.measurements.get("marker_diameter")
    size = (diameter / 2000.0 if diameter else MARKER_SIZE) * scale
    action = None
    full_labels = capture.full_labels
    for index, label in enumerate(capture.labels):
        empty = bpy.data.objects.new(label, None)
        empty.empty_display_type = "SPHERE"
        empty.empty_display_size = size
        empty[LABEL_KEY] = full_labels[index]
        empty[SOURCE_KEY] = capture.source
        collection.objects.link(empty)
        if not seen_at_all[index]:
            empty.hide_viewport = empty.hide_render = True
        else:
            positions = capture.positions[:, index]  # (frames, 3) float32, never written
            if not unchanged:
                positions = positions @ transform
            empty.location = positions[first_seen[index]]
            title = name if action is None else f"{name}: {label}"
            action = animation.new_action(empty, title, share=action)
            _write_location(action, empty, label, frames, grid, positions, keys)
            if not seen_throughout[index]:
                key_index, hidden = _visibility_keys(seen[:, index])
                for path in ("hide_viewport", "hide_render"):
                    animation.write_curve(action, empty, path, 0, frames[key_index], hidden,
                                          group=label, interpolation="CONSTANT")
        if progress is not None:
            progress(index + 1)
    return collection


def add_events(scene, capture, frame_of):
    """A timeline marker per event of ``capture``, named "Left Foot Strike", at
    ``frame_of(seconds)`` rounded to a whole frame. Returns the timeline markers."""
    markers = []
    for event in capture.events:
        title = f"{event.context} {event.label}".strip() or "Event"
        frame = int(round(float(frame_of(event.time))))
        markers.append(scene.timeline_markers.new(title, frame=frame))
    return markers


def import_captures(context, captures, *, up_axis="AUTO", scale=1.0, keys="SAMPLES",
                    set_rate=False, from_scene_start=False, set_frame_range=True,
                    progress=None):
    """Build each of ``captures`` (``MarkerCapture``, read before) in ``context.scene``: one
    collection of animated empties per file (:func:`build_markers`) and its events as timeline
    markers (:func:`add_events`). Returns the collections, in the order of ``captures``.

    ``up_axis``: the file's axis that becomes Blender's Z ("+Z", "-Y", ...), or "AUTO" for the
    one the file declares (Z when it declares none); ``scale``: scene units per metre;
    ``set_rate``: the scene's frame rate becomes the first capture's, else the keys fall at the
    scene frames of the capture's times; ``from_scene_start``: a capture's first frame at the
    scene's start frame, else capture frame n at (n - 1) / rate seconds from scene frame 1;
    ``set_frame_range``: the scene's start and end frames span what was imported;
    ``progress(markers)``: called with the count of markers built so far, over all captures.
    """
    from ..gait_analogy.capture.c3d_file import up_axis_rotation

    scene = context.scene
    if set_rate:
        rate = captures[0].rate
        scene.render.fps = max(int(round(rate)), 1)
        scene.render.fps_base = scene.render.fps / rate
    fps = scene.render.fps / scene.render.fps_base
    start = scene.frame_start if from_scene_start else None
    collections, spans, done = [], [], 0
    for capture in captures:
        up = (capture.up_axis or "+Z") if up_axis == "AUTO" else up_axis
        frames = scene_frames(capture, fps, start=start)
        collections.append(build_markers(
            scene, capture, Path(capture.source).stem, frames=frames,
            rotation=up_axis_rotation(up), scale=scale, keys=keys,
            progress=None if progress is None else lambda n, base=done: progress(base + n)))
        add_events(scene, capture,
                   lambda t, capture=capture: time_to_frame(capture, t, fps, start=start))
        if len(frames):
            spans.append((frames[0], frames[-1]))
        done += len(capture.labels)
    if set_frame_range and spans:
        scene.frame_start = math.floor(min(first for first, _ in spans))
        scene.frame_end = max(math.ceil(max(last for _, last in spans)), scene.frame_start)
    return collections
