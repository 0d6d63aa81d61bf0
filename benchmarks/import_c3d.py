"""C3D import figures: 63 markers at 200 Hz for 10 s, 100 s and 1,000 s of capture.

For each length, a file is written with ``gait_analogy.c3d.write_c3d`` in a temporary folder,
then each measurement runs in a fresh process (so peak memory is its own):

- ezc3d alone: ``ezc3d.c3d(path)`` in-process, as a plain script would;
- read: ``read_c3d`` (child reader process, transfer, conversion to metres);
- scene: ``read_c3d`` then the scene build (one empty per marker, bulk keyframes) with bpy;
- operator: ``bpy.ops.gait.import_c3d`` end to end;
- start to saved file, as a user runs it: ``batch.py import FILE --out FILE.blend
  --frame-rate SET`` with ``--keys CAPTURE`` (a key per frame) and ``--keys SAMPLES``
  (sampled points), beside the io_anim_c3d add-on (Mattias Fredriksson's, its own defaults:
  an armature with a bone per marker, Bezier keys) run the same way in the same Python: the
  process from its start to the saved .blend.

io_anim_c3d is not part of this project: clone it beside the project (the default place,
``../io_anim_c3d``) or pass ``--io-anim-c3d FOLDER``; without it its columns are skipped.
``git clone https://github.com/MattiasFredriksson/io_anim_c3d ../io_anim_c3d``

Peak memory is the largest resident set of the measuring process and of its children.
Usage: ``python benchmarks/import_c3d.py [--seconds 10 100 1000] [--repeat 3]``.
"""

import argparse
import json
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
MARKERS, RATE = 63, 200.0
IO_ANIM_C3D = ROOT.parent / "io_anim_c3d"


def peak_mb():
    own = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    child = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    return max(own, child) / 1024.0


def write_file(path, seconds):
    from gait_analogy.c3d import write_c3d

    frames = int(seconds * RATE)
    rng = np.random.default_rng(0)
    t = np.arange(frames)[:, None] / RATE
    base = rng.uniform(-0.5, 0.5, (MARKERS, 3))
    positions = np.empty((frames, MARKERS, 3))
    positions[..., 0] = base[:, 0] + 1.2 * np.sin(0.3 * t)
    positions[..., 1] = base[:, 1] + 0.1 * np.sin(11.0 * t)
    positions[..., 2] = 0.5 + base[:, 2] + 0.03 * np.cos(11.0 * t)
    for marker in range(0, MARKERS, 7):  # some gaps, as in real captures
        start = rng.integers(0, max(frames - 50, 1), 3)
        for s in start:
            positions[s: s + 40, marker] = np.nan
    write_c3d(path, [f"M{i:02d}" for i in range(MARKERS)], positions, RATE)


def run_io_anim_c3d(folder, path, out):
    """Import ``path`` with the io_anim_c3d add-on in ``folder`` and save ``out`` (a .blend)."""
    import importlib.util

    import bpy

    spec = importlib.util.spec_from_file_location(
        "io_anim_c3d", Path(folder) / "__init__.py", submodule_search_locations=[str(folder)])
    addon = importlib.util.module_from_spec(spec)
    sys.modules["io_anim_c3d"] = addon
    spec.loader.exec_module(addon)
    addon.register()
    bpy.ops.wm.read_homefile(use_factory_startup=True, use_empty=True)
    bpy.ops.import_anim.c3d(filepath=str(path), perf_mon=False)
    bpy.ops.wm.save_as_mainfile(filepath=str(out), check_existing=False)


def start_to_saved(command):
    """Seconds from starting ``command`` to its end, the processor seconds of its processes
    (less disturbed by other work on a shared machine) and their peak memory."""
    with tempfile.TemporaryDirectory(prefix="gait-bench-out-") as folder:
        out = Path(folder) / "capture.blend"
        start = time.perf_counter()
        subprocess.run([*command, str(out)], check=True, capture_output=True)
        seconds = time.perf_counter() - start
        usage = resource.getrusage(resource.RUSAGE_CHILDREN)
        return {"seconds": seconds, "cpu_seconds": usage.ru_utime + usage.ru_stime,
                "peak_mb": peak_mb(), "blend_mb": out.stat().st_size / 1e6}


def measure(kind, path, io_anim_c3d=None):
    """Run one measurement in this process; returns a dict of figures."""
    if kind.startswith("batch-"):
        return start_to_saved([sys.executable, str(ROOT / "batch.py"), "import", str(path),
                               "--frame-rate", "SET", "--keys", kind[len("batch-"):], "--out"])
    if kind == "io_anim_c3d":
        return start_to_saved([sys.executable, __file__, "--io-anim-c3d", str(io_anim_c3d),
                               "--run-io-anim-c3d", str(path)])
    if kind == "ezc3d":
        import ezc3d

        start = time.perf_counter()
        capture = ezc3d.c3d(str(path), extract_forceplat_data=False)
        seconds = time.perf_counter() - start
        return {"seconds": seconds, "frames": int(capture["data"]["points"].shape[2]),
                "peak_mb": peak_mb()}
    if kind == "read":
        from gait_analogy.c3d import read_c3d

        start = time.perf_counter()
        capture = read_c3d(path)
        return {"seconds": time.perf_counter() - start, "frames": capture.frame_count,
                "reader": capture.reader, "peak_mb": peak_mb()}
    import bpy

    import batch

    batch.load_extension()
    batch.empty_scene()
    scene = bpy.context.scene
    scene.render.fps = int(RATE)
    if kind == "operator":
        start = time.perf_counter()
        bpy.ops.gait.import_c3d(filepath=str(path), frame_rate="SET")
        return {"seconds": time.perf_counter() - start, "peak_mb": peak_mb()}
    from gait_analogy_extension.gait_analogy.c3d import read_c3d
    from gait_analogy_extension.scene import markers

    start = time.perf_counter()
    capture = read_c3d(path)
    read_seconds = time.perf_counter() - start
    start = time.perf_counter()
    frames = markers.scene_frames(capture, RATE)
    markers.build_markers(scene, capture, "bench", frames=frames)
    return {"read_seconds": read_seconds, "build_seconds": time.perf_counter() - start,
            "keys": int(capture.valid.sum()) * 3, "peak_mb": peak_mb()}


def run(kind, path, repeat, io_anim_c3d=None):
    """The measurement in ``repeat`` fresh processes; per figure the smallest (on a shared
    machine the least disturbed run)."""
    runs = []
    for _ in range(repeat):
        extra = ["--io-anim-c3d", str(io_anim_c3d)] if io_anim_c3d else []
        done = subprocess.run([sys.executable, __file__, "--measure", kind, str(path), *extra],
                              capture_output=True, text=True, check=True)
        runs.append(json.loads(done.stdout.strip().splitlines()[-1]))
    return {key: min(r[key] for r in runs) if isinstance(runs[0][key], float) else runs[0][key]
            for key in runs[0]}


def timed(figures):
    return f"{figures['seconds']:.2f} ({figures['cpu_seconds']:.2f})"


def ratio(ours, theirs):
    """Our time over theirs, wall clock (processor time)."""
    return (f"{ours['seconds'] / theirs['seconds']:.2f} "
            f"({ours['cpu_seconds'] / theirs['cpu_seconds']:.2f})")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, nargs="+", default=[10, 100, 1000])
    parser.add_argument("--repeat", type=int, default=1,
                        help="runs of each measurement; the smallest figures are printed")
    parser.add_argument("--io-anim-c3d", type=Path, default=IO_ANIM_C3D, metavar="FOLDER",
                        help="the io_anim_c3d add-on's folder (default: ../io_anim_c3d)")
    parser.add_argument("--io-anim-c3d-up-to", type=float, default=100, metavar="SECONDS",
                        help="the longest capture io_anim_c3d is run on (default 100 s, "
                        "which keeps the run short)")
    parser.add_argument("--measure", nargs=2, metavar=("KIND", "PATH"), help=argparse.SUPPRESS)
    parser.add_argument("--write", nargs=2, metavar=("SECONDS", "PATH"), help=argparse.SUPPRESS)
    parser.add_argument("--run-io-anim-c3d", nargs=2, metavar=("PATH", "OUT"),
                        help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.write:
        write_file(Path(args.write[1]), float(args.write[0]))
        return
    if args.run_io_anim_c3d:
        run_io_anim_c3d(args.io_anim_c3d, *args.run_io_anim_c3d)
        return
    if args.measure:
        print(json.dumps(measure(args.measure[0], Path(args.measure[1]), args.io_anim_c3d)))
        return
    has_io = (args.io_anim_c3d / "__init__.py").is_file()
    if not has_io:
        print(f"io_anim_c3d is not at {args.io_anim_c3d}: its columns are skipped (see --help)")
    print(f"{MARKERS} markers at {RATE:g} Hz; seconds and peak resident memory (MB)")
    header = ("capture", "frames", "file MB", "ezc3d s", "ezc3d MB", "read s", "reader",
              "read MB", "build s", "keys", "scene MB", "operator s", "operator MB")
    saved_header = ("capture", "keys s (cpu)", "keys MB", "samples s (cpu)", "samples MB",
                    "io_anim_c3d s (cpu)", "io_anim_c3d MB", "keys / io", "samples / io")
    saved_rows = []
    with tempfile.TemporaryDirectory(prefix="gait-bench-") as folder:
        print(" | ".join(header))
        for seconds in args.seconds:
            path = Path(folder) / f"capture_{seconds:g}s.c3d"
            # written in a child: a process's peak memory passes on to the processes it starts
            subprocess.run([sys.executable, __file__, "--write", f"{seconds}", str(path)],
                           check=True)
            ezc3d_alone, read, scene, operator, keys, samples = (
                run(kind, path, args.repeat) for kind in (
                    "ezc3d", "read", "scene", "operator", "batch-CAPTURE", "batch-SAMPLES"))
            row = (f"{seconds:g} s", f"{read['frames']}", f"{path.stat().st_size / 1e6:.0f}",
                   f"{ezc3d_alone['seconds']:.2f} ({ezc3d_alone['frames']} frames)",
                   f"{ezc3d_alone['peak_mb']:.0f}", f"{read['seconds']:.2f}", read["reader"],
                   f"{read['peak_mb']:.0f}", f"{scene['build_seconds']:.2f}",
                   f"{scene['keys']}", f"{scene['peak_mb']:.0f}",
                   f"{operator['seconds']:.2f}", f"{operator['peak_mb']:.0f}")
            print(" | ".join(row), flush=True)
            saved = [f"{seconds:g} s", timed(keys), f"{keys['peak_mb']:.0f}", timed(samples),
                     f"{samples['peak_mb']:.0f}"]
            if has_io and seconds <= args.io_anim_c3d_up_to:
                io = run("io_anim_c3d", path, args.repeat, args.io_anim_c3d)
                saved += [timed(io), f"{io['peak_mb']:.0f}", ratio(keys, io), ratio(samples, io)]
            else:
                saved += ["-"] * 4
            saved_rows.append(saved)
            path.unlink()
    print("\nstart to saved .blend (batch.py import --frame-rate SET; io_anim_c3d defaults)")
    print(" | ".join(saved_header))
    for saved in saved_rows:
        print(" | ".join(saved))


if __name__ == "__main__":
    main()
