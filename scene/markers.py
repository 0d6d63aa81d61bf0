"""A marker capture in the scene: one collection per file, one animated empty per marker.

Each empty's ``location`` is keyed at every frame where the marker is seen (linear
interpolation). Gaps are shown as gaps: ``hide_viewport`` and ``hide_render`` are keyed with
constant interpolation, on where a gap starts and off where the marker is seen again, so an
empty disappears while its marker is not seen instead of gliding across the gap. A marker that
is never seen gets an empty that is hidden and has no keys.
"""

import bpy
import numpy as np

from . import animation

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


def build_markers(scene, capture, name, *, frames, rotation=None, scale=1.0, progress=None):
    """Create the collection ``name`` in ``scene`` with one empty per marker of ``capture``.

    Parameters
    ----------
    frames : (capture frames,) scene frame of each capture frame (see :func:`scene_frames`).
    rotation : (3, 3) applied to positions before ``scale`` (identity by default).
    scale : scene units per metre.
    progress : called with the number of markers done so far, optional.

    Returns the collection. All empties are animated by one action named ``name`` (a slot per
    empty) on Blender 4.4+, and by one action per empty on 4.2.
    """
    rotation = np.eye(3) if rotation is None else np.asarray(rotation, dtype=np.float64)
    positions = (capture.positions @ rotation.T) * scale
    seen = capture.valid
    collection = bpy.data.collections.new(name)
    scene.collection.children.link(collection)
    diameter = capture.measurements.get("marker_diameter")
    size = (diameter / 2000.0 if diameter else MARKER_SIZE) * scale
    action = None
    for index, label in enumerate(capture.labels):
        empty = bpy.data.objects.new(label, None)
        empty.empty_display_type = "SPHERE"
        empty.empty_display_size = size
        empty["c3d_label"] = capture.full_labels[index]
        empty["c3d_file"] = capture.source
        collection.objects.link(empty)
        marker_seen = seen[:, index]
        if not marker_seen.any():
            empty.hide_viewport = empty.hide_render = True
        else:
            empty.location = positions[np.argmax(marker_seen), index]
            title = name if action is None else f"{name}: {label}"
            action = animation.new_action(empty, title, share=action)
            for axis in range(3):
                animation.write_curve(action, empty, "location", axis, frames,
                                      positions[:, index, axis], group=label)
            if not marker_seen.all():
                keys, hidden = _visibility_keys(marker_seen)
                for path in ("hide_viewport", "hide_render"):
                    animation.write_curve(action, empty, path, 0, frames[keys], hidden,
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
