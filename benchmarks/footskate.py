"""Benchmark of the footskate cleanup on a four-legged armature, in Blender (the bpy module).

    python benchmarks/footskate.py [FRAMES ...]

For each length (default 300, 1,000 and 3,000 frames at 60 fps) it makes a Labrador with hip
dysplasia walking that long as an armature, runs ``footskate.clean_footskate`` on it and
prints the wall-clock and processor seconds per 1,000 frames (the processor's count all of
Blender's threads; on a shared machine wall-clock time varies with the load), the growth of
the process's peak memory over the cleanup, the plants found, paw sliding before and after
(cm/s), the largest bone rotation off the plants and the knee and elbow figures, as the
cleanup measured them.
"""

import resource
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import batch  # noqa: E402

FPS = 60


def run(frames):
    import bpy
    from gait_analogy_extension.gait_analogy import skeleton
    from gait_analogy_extension.scene import armature, footskate

    from tools.made_up_dogs import synthetic

    batch.empty_scene()
    scene = bpy.context.scene
    scene.render.fps = FPS
    dog = synthetic.breed("labrador")
    condition = synthetic.condition("hip_dysplasia")
    strides = frames / condition.duration_scale / FPS * dog.stride_frequency
    motion = synthetic.apply_condition(synthetic.walk(dog, strides=strides, fps=FPS), condition)
    obj = armature.create_armature(bpy.context, scene.collection, "Lab HD",
                                   skeleton.canine(dog.proportions), motion)
    bpy.context.view_layer.objects.active = obj
    peak_before = _peak_mb()
    started, processor = time.perf_counter(), time.process_time()
    r = footskate.clean_footskate(bpy.context, obj)
    seconds = time.perf_counter() - started
    processor = time.process_time() - processor
    count = sum(len(p) for p in r.plants.values())
    before = sum(r.sliding_before.values()) / len(r.sliding_before) * 100
    after = sum(r.sliding_after.values()) / len(r.sliding_after) * 100
    per = 1000 / motion.frames
    peak = _peak_mb()
    print(f"{motion.frames:6d} frames: {seconds * per:5.2f} s wall, {processor * per:5.2f} s "
          f"processor per 1,000 frames; peak memory {peak:.0f} MB (+{peak - peak_before:.0f} "
          f"MB); {count} plants; paw sliding {before:.1f} -> {after:.2f} cm/s; largest chain "
          f"joint change off the plants {r.angle_change_outside:.4f} deg; knee/elbow change "
          f"added {r.pop_added:.1f} deg/frame; largest knee/elbow step {r.pop_before:.1f} -> "
          f"{r.pop_after:.1f} deg/frame")


def _peak_mb():
    """The process's peak resident memory so far, MB (Linux reports kB)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def main(argv):
    batch.load_extension()
    for frames in [int(a) for a in argv] or [300, 1000, 3000]:
        run(frames)


if __name__ == "__main__":
    main(sys.argv[1:])
