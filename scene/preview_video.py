"""The compare layout rendered as a video: a side view (from the left, looking down at 35
degrees, so the lanes stack up) beside a view from above (the same lanes, A at the top, all
walking to the right), with Blender's Workbench engine and FFmpeg H.264, headless or in
Blender.

Rendering uses two scenes of its own, removed afterwards: one that holds the layout's
collection with Workbench settings and both cameras, and one whose sequencer shows the two
views side by side and writes the video. The user's scene and its render settings are left as
they were; the cameras stay in the layout's collection.
"""

import math
import time
from pathlib import Path

import bpy
import numpy as np
from mathutils import Euler, Vector

from ..gait_analogy.errors import GaitAnalogyError
from . import animation, armature, keys
from .keys import PREVIEW_SIZE, ROLE_KEY, VIEW_KEY

SIDE_ELEVATION_DEG = 35.0


def layout_copies(collection):
    """The role copies of a compare layout's collection, by role."""
    return {keys.read(obj, ROLE_KEY): obj for obj in collection.objects
            if obj.type == "ARMATURE" and keys.holds(obj, ROLE_KEY)}


def place_cameras(scene, collection, frames, *, size=PREVIEW_SIZE):
    """Side and top orthographic cameras (new, or the collection's own, moved) that follow the
    dogs along the direction of travel (their mean position, keyed on every frame) and keep
    every copy of the layout and its label in view over ``frames`` (first, last) of ``scene``
    (its frame is restored). Returns ``{"side": cam, "top": cam}``."""
    if not layout_copies(collection):
        raise GaitAnalogyError(f"{collection.name!r} holds no compare layout")
    samples, centres, points = _shown_points(scene, collection, frames)
    every = np.arange(frames[0], frames[1] + 1)
    follow = np.interp(every, samples, centres)
    relative = np.concatenate([p - [c, 0.0, 0.0] for c, p in zip(centres, points, strict=True)])
    aspect = size[0] / size[1]
    cameras = {keys.read(obj, VIEW_KEY): obj for obj in collection.objects
               if keys.holds(obj, VIEW_KEY)}
    elevation = math.radians(SIDE_ELEVATION_DEG)
    views = {"side": Euler((math.pi / 2 - elevation, 0.0, 0.0)), "top": Euler((0.0, 0.0, 0.0))}
    for view, rotation in views.items():
        camera = cameras.get(view) or _new_camera(collection, view)
        turn = np.array(rotation.to_matrix())
        local = relative @ turn  # camera axes: x right, y up, z towards the camera
        low, high = local.min(axis=0), local.max(axis=0)
        centre = turn @ (0.5 * (low + high))
        extent = high - low
        # the orthographic scale spans the image's longer side
        wide, tall = (extent[0], extent[1] * aspect) if aspect >= 1 else (extent[0] / aspect,
                                                                           extent[1])
        camera.data.ortho_scale = 1.08 * max(wide, tall)
        camera.data.clip_end = 4.0 * np.linalg.norm(extent) + 10.0
        camera.rotation_euler = rotation
        camera.location = Vector(centre) + Vector(turn[:, 2]) * (np.linalg.norm(extent) + 2.0)
        anim = camera.animation_data
        action = anim.action if anim and anim.action else animation.new_action(camera,
                                                                               camera.name)
        animation.write_curve(action, camera, "location", 0, every, centre[0] + follow)
        cameras[view] = camera
    return cameras


def _shown_points(scene, collection, frames, samples=40):
    """What the cameras must show, at about ``samples`` frames from first to last: the frame
    numbers, the copies' mean root X (m) at each, and the points (n, 3) at each: every bone's
    head and tail and the corners of the labels, in world space."""
    current = scene.frame_current
    copies = list(layout_copies(collection).values())
    labels = [obj for obj in collection.objects if obj.type == "FONT"]
    step = max(1, (frames[1] - frames[0]) // samples)
    numbers = sorted(set(range(frames[0], frames[1] + 1, step)) | {frames[1]})
    centres, points = [], []
    try:
        for frame in numbers:
            scene.frame_set(frame)
            shown = [obj.matrix_world @ Vector(corner) for obj in labels
                     for corner in obj.bound_box]
            roots = []
            for obj in copies:
                bones = obj.pose.bones
                shown += [obj.matrix_world @ end for bone in bones for end in (bone.head,
                                                                                bone.tail)]
                roots.append((obj.matrix_world @ bones[armature.root_bone(obj).name].head).x)
            centres.append(float(np.mean(roots)))
            points.append(np.array(shown))
    finally:
        scene.frame_set(current)
    return np.array(numbers), np.array(centres), points


def _new_camera(collection, view):
    data = bpy.data.cameras.new(f"Gait Compare {view} view")
    data.type = "ORTHO"
    camera = bpy.data.objects.new(f"Gait Compare {view} view", data)
    collection.objects.link(camera)
    camera[VIEW_KEY] = view
    return camera


def render_preview(context, collection, path, *, report, size=PREVIEW_SIZE, frames=None,
                   batch=20):
    """Render the layout in ``collection`` (of ``context``'s scene) to the H.264 MP4 ``path``
    (the scene's frame, range and rate are left as they were): the side
    view on the left, the top view on the right, each ``size`` (width, height) pixels, over
    ``frames`` (first, last; by default the scene's range). A line goes to ``report`` every
    ``batch`` frames. Returns ``(path, frame count, seconds a frame)``."""
    scene = context.scene
    path = Path(path).resolve()
    if path.suffix.lower() != ".mp4":
        raise GaitAnalogyError(f"{path}: the preview video must be an .mp4 file")
    first, last = frames or (scene.frame_start, scene.frame_end)
    if last < first:
        raise GaitAnalogyError(f"preview frames {first}..{last}: the last comes before the first")
    width, height = (int(v) for v in size)
    if width < 16 or height < 16:
        raise GaitAnalogyError(f"preview size {width} x {height}: each view needs 16 pixels")
    width, height = width + width % 2, height + height % 2  # H.264 needs even sizes
    cameras = place_cameras(scene, collection, (first, last), size=(width, height))
    views = _views_scene(context, collection, (first, last), (width, height))
    output = _output_scene(views, cameras, (first, last), (width, height), path)
    path.parent.mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()
    total = last - first + 1

    def progress(rendered_scene, *_):
        if rendered_scene != output:
            return
        done = rendered_scene.frame_current - first + 1
        if done % batch == 0 or done == total:
            spent = time.perf_counter() - started
            report(f"preview: {done} of {total} frames rendered ({spent / done:.2f} s a frame)")

    bpy.app.handlers.render_write.append(progress)
    try:
        with context.temp_override(scene=output):
            bpy.ops.render.render(animation=True, scene=output.name)
    finally:
        bpy.app.handlers.render_write.remove(progress)
        bpy.data.scenes.remove(output)
        bpy.data.scenes.remove(views)
    per_frame = (time.perf_counter() - started) / total
    if not path.is_file():
        raise GaitAnalogyError(f"{path}: the video was not written")
    return path, total, per_frame


def _views_scene(context, collection, frames, size):
    """A scene that shows only the layout of ``context``'s scene at its rate, with
    Workbench's flat studio look."""
    scene = context.scene
    views = bpy.data.scenes.new("Gait Preview views")
    views.collection.children.link(collection)
    views.render.fps, views.render.fps_base = scene.render.fps, scene.render.fps_base
    views.frame_start, views.frame_end = frames
    views.render.engine = "BLENDER_WORKBENCH"
    views.render.resolution_x, views.render.resolution_y = size
    views.render.resolution_percentage = 100
    views.display.render_aa = "FXAA"
    shading = views.display.shading
    shading.light = "STUDIO"
    lights = {light.name for light in context.preferences.studio_lights}
    if "paint.sl" in lights:  # Blender's own soft studio light: a light floor, clear dogs
        shading.studio_light = "paint.sl"
    shading.color_type = "MATERIAL"
    shading.show_shadows = False  # shadows take three times as long a frame
    views.view_settings.view_transform = "Standard"
    world = bpy.data.worlds.get("Gait Preview") or bpy.data.worlds.new("Gait Preview")
    world.color = (0.93, 0.94, 0.96)
    views.world = world
    return views


def _output_scene(views, cameras, frames, size, path):
    """A sequencer scene with the two views side by side, writing H.264 in an MP4."""
    output = bpy.data.scenes.new("Gait Preview")
    width, height = size
    output.render.resolution_x, output.render.resolution_y = 2 * width, height
    output.render.resolution_percentage = 100
    output.render.fps, output.render.fps_base = views.render.fps, views.render.fps_base
    output.frame_start, output.frame_end = frames
    output.view_settings.view_transform = "Standard"
    editor = output.sequence_editor_create()
    strips = editor.strips if hasattr(editor, "strips") else editor.sequences  # 5.0 / 4.2
    for channel, (view, shift) in enumerate((("side", -0.5), ("top", 0.5)), start=1):
        strip = strips.new_scene(f"{view} view", views, channel, frames[0])
        strip.scene_camera = cameras[view]
        strip.transform.offset_x = shift * width
        strip.blend_type = "ALPHA_OVER"
        if hasattr(strip, "right_handle"):  # 5.1 on; frame_final_end is deprecated there
            strip.right_handle = frames[1] + 1
        else:
            strip.frame_final_end = frames[1] + 1
    settings = output.render.image_settings
    if hasattr(settings, "media_type"):  # 5.0: movies are a media type of their own
        settings.media_type = "VIDEO"
    settings.file_format = "FFMPEG"
    output.render.ffmpeg.format = "MPEG4"
    output.render.ffmpeg.codec = "H264"
    output.render.ffmpeg.constant_rate_factor = "MEDIUM"
    output.render.use_sequencer = True
    output.render.filepath = str(path)
    return output
