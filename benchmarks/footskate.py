"""Benchmark of the footskate cleanup on a four-legged armature, in Blender (the bpy module).

    python benchmarks/footskate.py [FRAMES ...]

For each length (default 300, 1,000 and 3,000 frames at 60 fps) it makes a Labrador with hip
dysplasia walking that long as an armature, runs ``bpy.ops.gait.clean_footskate()`` on it and
prints the seconds per 1,000 frames, the plants found, paw sliding before and after (cm/s),
the largest bone rotation off the plants and the knee and elbow figures, as the operator
measured them.
"""

import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import batch  # noqa: E402

FPS = 60


def run(frames):
    import bpy
    from gait_analogy_extension.gait_analogy import skeleton, synthetic
    from gait_analogy_extension.scene import armature, footskate

    batch.empty_scene()
    scene = bpy.context.scene
    scene.render.fps = FPS
    dog = synthetic.breed("labrador")
    condition = synthetic.condition("hip_dysplasia")
    strides = frames / condition.duration_scale / FPS * dog.stride_frequency
    motion = synthetic.apply_condition(synthetic.walk(dog, strides=strides, fps=FPS), condition)
    obj = armature.create_armature(scene.collection, "Lab HD", skeleton.canine(dog.proportions),
                                   motion)
    bpy.context.view_layer.objects.active = obj
    started = time.perf_counter()
    r = footskate.clean_footskate(obj)
    seconds = time.perf_counter() - started
    count = sum(len(p) for p in r.plants.values())
    before = sum(r.sliding_before.values()) / len(r.sliding_before) * 100
    after = sum(r.sliding_after.values()) / len(r.sliding_after) * 100
    print(f"{motion.frames:6d} frames: {seconds:6.2f} s = {seconds * 1000 / motion.frames:5.2f} s "
          f"per 1,000 frames; {count} plants; paw sliding {before:.1f} -> {after:.2f} cm/s; "
          f"largest chain joint change off the plants {r.angle_change_outside:.4f} deg; "
          f"knee/elbow change added {r.pop_added:.1f} deg/frame; largest knee/elbow step "
          f"{r.pop_before:.1f} -> {r.pop_after:.1f} deg/frame")


def main(argv):
    batch.load_extension()
    for frames in [int(a) for a in argv] or [300, 1000, 3000]:
        run(frames)


if __name__ == "__main__":
    main(sys.argv[1:])
