"""Benchmark of the compare layout and its preview video, in Blender (the bpy module).

    python benchmarks/preview_video.py [FRAMES [WIDTHxHEIGHT]]

Lays out four sample-like walks (Labrador, Labrador with hip dysplasia, German Shepherd, and
the German Shepherd with hip dysplasia) with preview bodies and renders FRAMES frames (default
120) of the side and top views (default 480x540 each) to H.264; prints the seconds the layout
took, the seconds per frame of the video and its size.
"""

import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import batch  # noqa: E402


def run(frames, size):
    import bpy
    from gait_analogy_extension.gait_analogy import skeleton
    from gait_analogy_extension.scene import armature, compare, preview_video

    from tools.made_up_dogs import synthetic

    batch.empty_scene()
    scene = bpy.context.scene
    roles = {}
    for role, breed, condition in (("A", "labrador", None), ("A'", "labrador", "hip_dysplasia"),
                                   ("B", "german_shepherd", None),
                                   ("B'", "german_shepherd", "hip_dysplasia")):
        dog = synthetic.breed(breed)
        strides = frames / 60 * dog.stride_frequency + 1.5
        motion = synthetic.walk(dog, strides=strides)
        if condition:
            motion = synthetic.apply_condition(motion, synthetic.condition(condition), dog)
        obj = armature.create_armature(bpy.context, scene.collection, f"{role} {breed}",
                                       skeleton.canine(dog.proportions), motion)
        obj[armature.FPS_KEY] = motion.fps
        roles[role] = obj
    started = time.perf_counter()
    layout = compare.build_layout(bpy.context, roles)
    laid_out = time.perf_counter() - started
    first = layout.frames[0]
    with tempfile.TemporaryDirectory() as folder:
        path, count, per_frame = preview_video.render_preview(
            bpy.context, layout.collection, Path(folder) / "preview.mp4", size=size,
            frames=(first, first + frames - 1), report=lambda _line: None)
        megabytes = path.stat().st_size / 1e6
    print(f"{count} frames of 2 x {size[0]} x {size[1]}: layout {laid_out:.1f} s, "
          f"{per_frame:.2f} s a frame, {megabytes:.2f} MB")


if __name__ == "__main__":
    frames = int(sys.argv[1]) if len(sys.argv) > 1 else 120
    size = tuple(int(v) for v in sys.argv[2].split("x")) if len(sys.argv) > 2 else (480, 540)
    batch.load_extension()
    run(frames, size)
    batch.skip_crashing_exit(0)
