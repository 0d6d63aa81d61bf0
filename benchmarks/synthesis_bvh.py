"""Whole synthesis through ``batch.py`` beside Blender's own BVH import and export.

    python benchmarks/synthesis_bvh.py [FRAMES ...] [--repeat N]

For each length (default 300, 1,000, 3,000, 7,000 and 10,000 frames at 60 fps) the sample dogs
of ``tools/make_samples.py`` (a healthy Labrador, one with hip dysplasia, a healthy German
Shepherd; 0.3 degree of noise) are written as BVH files walking that long, then two processes
run from their start to their end:

- ``batch.py synthesize --healthy A.bvh --affected A_prime.bvh --target B.bvh --no-cleanup
  --export-bvh B_prime.bvh`` (no .blend saved), as a user runs it;
- Blender's own work on the same files: a process that imports the three files with Blender's
  BVH importer (the options ``scene/files.py`` uses) and exports B with its BVH exporter.

It prints the wall and processor seconds of each (the least of ``--repeat`` runs), their
ratio (the goal: at most 1.3 at 7,000 frames) and the peak memory of each process.
"""

import argparse
import json
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
INPUTS = {  # file stem: (breed, condition or None, noise seed), as in tools/make_samples.py
    "healthy": ("labrador", None, 1),
    "affected": ("labrador", "hip_dysplasia", 2),
    "target": ("german_shepherd", None, 3),
}
FPS = 60.0


def write_inputs(folder, frames):
    """The three BVH files of about ``frames`` frames each, through Blender's exporter."""
    sys.path.insert(0, str(ROOT / "tools"))
    import make_samples

    import batch

    batch.load_extension()
    from tools.made_up_dogs import synthetic

    for stem, (breed, condition, seed) in INPUTS.items():
        strides = frames / FPS * synthetic.breed(breed).stride_frequency
        skeleton, motion = make_samples.sample_motion(breed, condition, seed, strides=strides)
        make_samples.write_bvh(Path(folder) / f"{stem}.bvh", skeleton, motion)


def blender_import_export(folder, out):
    """Blender's BVH importer on the three files, its exporter on the target's armature."""
    import bpy

    bpy.ops.wm.read_homefile(use_factory_startup=True, use_empty=True)
    imported = {}
    for stem in INPUTS:
        bpy.ops.import_anim.bvh(
            filepath=str(Path(folder) / f"{stem}.bvh"), global_scale=1.0, frame_start=1,
            use_fps_scale=False, update_scene_fps=False, update_scene_duration=False,
            rotate_mode="NATIVE", axis_forward="-Z", axis_up="Y")
        imported[stem] = bpy.context.view_layer.objects.active
    target = imported["target"]
    scene = bpy.context.scene
    scene.render.fps = int(FPS)
    action = target.animation_data.action
    scene.frame_start, scene.frame_end = 1, int(action.frame_range[1])
    for obj in scene.objects:
        obj.select_set(obj == target)
    bpy.context.view_layer.objects.active = target
    bpy.ops.export_anim.bvh(filepath=str(out), frame_start=scene.frame_start,
                            frame_end=scene.frame_end, root_transform_only=False)


def timed(command):
    """Wall seconds, processor seconds and peak resident MB of running ``command``, measured
    in a fresh process so that the figures are its own."""
    measure = subprocess.run([sys.executable, __file__, "--measure", json.dumps(command)],
                             capture_output=True, text=True, check=True)
    return json.loads(measure.stdout.strip().splitlines()[-1])


def measure(command):
    start = time.perf_counter()
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(command)} failed:\n{done.stderr}")
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return {"seconds": time.perf_counter() - start, "cpu": usage.ru_utime + usage.ru_stime,
            "peak_mb": usage.ru_maxrss / 1024.0}


def least(runs):
    return {key: min(run[key] for run in runs) for key in runs[0]}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("frames", type=int, nargs="*", default=[300, 1000, 3000, 7000, 10000])
    parser.add_argument("--repeat", type=int, default=1)
    parser.add_argument("--measure", help=argparse.SUPPRESS)
    parser.add_argument("--write", nargs=2, metavar=("FRAMES", "FOLDER"), help=argparse.SUPPRESS)
    parser.add_argument("--blender", nargs=2, metavar=("FOLDER", "OUT"), help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.measure:
        print(json.dumps(measure(json.loads(args.measure))))
        return
    if args.write:
        write_inputs(args.write[1], int(args.write[0]))
        return
    if args.blender:
        blender_import_export(*args.blender)
        return
    print("seconds from process start to end, wall (processor); peak resident MB")
    print(f"{'frames':>7} | {'batch.py synthesize':>21} {'MB':>6} | "
          f"{'Blender BVH import x3 + export':>30} {'MB':>6} | {'ratio':>13}")
    for frames in args.frames:
        with tempfile.TemporaryDirectory(prefix="gait-bench-bvh-") as folder:
            subprocess.run([sys.executable, __file__, "--write", str(frames), folder],
                           check=True, capture_output=True)
            files = {stem: str(Path(folder) / f"{stem}.bvh") for stem in INPUTS}
            ours = least([timed([
                sys.executable, str(ROOT / "batch.py"), "synthesize",
                "--healthy", files["healthy"], "--affected", files["affected"],
                "--target", files["target"], "--no-cleanup",
                "--export-bvh", str(Path(folder) / "b_prime.bvh")]) for _ in range(args.repeat)])
            blender = least([timed([
                sys.executable, __file__, "--blender", folder, str(Path(folder) / "b.bvh")])
                for _ in range(args.repeat)])
        ratio = (f"{ours['seconds'] / blender['seconds']:.2f} "
                 f"({ours['cpu'] / blender['cpu']:.2f})")
        print(f"{frames:>7} | {ours['seconds']:>11.2f} ({ours['cpu']:>7.2f}) "
              f"{ours['peak_mb']:>6.0f} | {blender['seconds']:>20.2f} ({blender['cpu']:>7.2f}) "
              f"{blender['peak_mb']:>6.0f} | {ratio:>13}", flush=True)


if __name__ == "__main__":
    main()
