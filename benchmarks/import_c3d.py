"""C3D import figures: 63 markers at 200 Hz, 300, 1,000, 3,000, 10,000 and 20,000 frames.

For each length (``--frames``, or ``--seconds`` for long captures: 1,000 s is 200,000 frames),
a file is written with ``gait_analogy.capture.c3d_file.write_c3d`` in a temporary folder, then each
measurement runs in a fresh process (so peak memory is its own):

- ezc3d alone: ``ezc3d.c3d(path)`` in-process, as a plain script would;
- read: ``read_c3d`` (header, parameters and points, conversion to metres);
- scene: ``read_c3d`` then the scene build (one empty per marker, bulk keyframes) with bpy;
- operator: ``bpy.ops.gait.import_c3d`` end to end, with its defaults (sampled points);
- stages: the processor seconds of each stage of ``batch.py import``, sampled points and keys
  (batch.py's imports, extension load, empty scene, reading with the reader child's own
  share (none where ezc3d is not needed), empties and curves, the scene's evaluation, save);
- Blender's own calls: the same scene (the same empties, actions, curves and values) made by
  bare ``bpy`` calls from arrays computed before, then evaluated and saved: the floor under
  the stages, what no change of the product's code can take away;
- start to saved file, as a user runs it: ``batch.py import FILE --out FILE.blend
  --frame-rate SET`` with ``--keys CAPTURE`` (a key per frame) and ``--keys SAMPLES``
  (sampled points), beside the io_anim_c3d add-on (Mattias Fredriksson's, its own defaults:
  an armature with a bone per marker, Bezier keys) run the same way in the same Python, from
  the same empty scene (the factory startup file read again with ``use_empty``), the three
  taking turns. Two spans of the same processes, each with the process's peak resident
  memory: the whole process, from its start to its end (Blender's own start, 0.45 s of
  processor time, is in both), and the import, from just after ``import bpy`` (Blender up, no
  add-on or extension loaded yet) to the saved .blend: what a user waits for in Blender, where
  Blender is already running. The span ends in Blender's ``save_post`` handler for both.

``--memory`` measures the long capture instead (1,000 s, 200,000 frames, unless ``--seconds``
says otherwise): ``batch.py import`` with each Keys choice, at ``--frame-rate SET`` (a 200 fps
scene) and ``KEEP`` (the factory scene's 24 fps, where Scene Frames keys fewer frames), the
peak resident memory of the whole process against the goal (2 GB), and the same import in
Blender's window, where the window manager keeps an undo step of the import (the operator,
then ``ed.undo_push`` as Blender pushes it after an operator that supports undo).

The processes write Python's bytecode cache as a user's Blender does (in a temporary folder,
``PYTHONPYCACHEPREFIX``, whatever ``PYTHONDONTWRITEBYTECODE`` says): one run of each importer
before the measured ones fills it. The machine's load (its 1-minute average) is printed at the
start and the end: on a shared machine the figures move with it.

io_anim_c3d is not part of this project: clone it beside the project (the default place,
``../io_anim_c3d``) or pass ``--io-anim-c3d FOLDER``; without it its columns are skipped.
``git clone https://github.com/MattiasFredriksson/io_anim_c3d ../io_anim_c3d``

Peak memory is the largest resident set of the measuring process and of its children, in MB
(10^6 bytes).
Usage: ``python benchmarks/import_c3d.py [--frames 300 1000 3000 10000 20000 | --seconds 1000]
[--repeat 3] [--memory]``.
"""

import argparse
import ast
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
MARKERS, RATE = 63, 200.0
IO_ANIM_C3D = ROOT.parent / "io_anim_c3d"


def peak_mb():
    """The peak resident memory of this process or of one it waited for, in MB (10^6 bytes;
    ``ru_maxrss`` counts kibibytes)."""
    own = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    child = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    return max(own, child) * 1024 / 1e6


def write_file(path, frames):
    import numpy as np

    from gait_analogy.capture.c3d_file import write_c3d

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


def cpu_seconds(*who):
    """Processor seconds of this process (RUSAGE_SELF) or of the processes it waited for
    (RUSAGE_CHILDREN), or their sum."""
    return sum(resource.getrusage(w).ru_utime + resource.getrusage(w).ru_stime for w in who)


def mark_bpy_imported(mark):
    """``import bpy``, then write to ``mark`` the monotonic clock and this process's processor
    seconds, where the import's span starts, and again once a .blend is saved (Blender's
    ``save_post`` handler), where it ends."""
    import bpy

    everything = (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN)  # the reader child's too
    marks = {"start": [time.monotonic(), cpu_seconds(*everything)]}
    Path(mark).write_text(json.dumps(marks))

    @bpy.app.handlers.persistent
    def saved(*_):
        marks["end"] = [time.monotonic(), cpu_seconds(*everything)]
        Path(mark).write_text(json.dumps(marks))

    bpy.app.handlers.save_post.append(saved)


def run_batch(mark, arguments):
    """Run ``batch.py`` with ``arguments`` in this process as ``python batch.py`` would, the
    import's span starting at its own ``import bpy`` (:func:`mark_bpy_imported`): Python
    compiles the whole script before it runs its first line, and batch.py's statements before
    ``import bpy`` (its standard library imports) run before it too."""
    script = ROOT / "batch.py"
    tree = ast.parse(script.read_bytes(), str(script))
    first = next(i for i, node in enumerate(tree.body) if isinstance(node, ast.Import)
                 and any(alias.name == "bpy" for alias in node.names))
    before, after = (compile(ast.Module(body=part, type_ignores=[]), str(script), "exec")
                     for part in (tree.body[:first], tree.body[first:]))
    sys.argv = [str(script), *arguments]
    namespace = {"__name__": "__main__", "__file__": str(script), "__builtins__": __builtins__}
    exec(before, namespace)
    mark_bpy_imported(mark)
    exec(after, namespace)


def run_io_anim_c3d(folder, path, out, mark):
    """Import ``path`` with the io_anim_c3d add-on in ``folder`` and save ``out`` (a .blend)
    after :func:`mark_bpy_imported`, into the empty scene that ``batch.py`` starts from (the
    factory startup file read again with ``use_empty``, as batch.py does)."""
    import importlib.util

    mark_bpy_imported(mark)
    import bpy

    bpy.ops.wm.read_homefile(use_factory_startup=True, use_empty=True)

    spec = importlib.util.spec_from_file_location(
        "io_anim_c3d", Path(folder) / "__init__.py", submodule_search_locations=[str(folder)])
    addon = importlib.util.module_from_spec(spec)
    sys.modules["io_anim_c3d"] = addon
    spec.loader.exec_module(addon)
    addon.register()
    bpy.ops.import_anim.c3d(filepath=str(path), perf_mon=False)
    bpy.ops.wm.save_as_mainfile(filepath=str(out), check_existing=False)


def start_to_saved(command):
    """Run ``command(out, mark)``, which writes the .blend ``out`` and the clocks of
    :func:`mark_bpy_imported` to ``mark``; returns the seconds from its start to its end and of
    the import's span, the processor seconds of each (less disturbed by other work on a shared
    machine; those of the reader child included) and the peak memory."""
    with tempfile.TemporaryDirectory(prefix="gait-bench-out-") as folder:
        out, mark = Path(folder) / "capture.blend", Path(folder) / "mark.json"
        start = time.monotonic()
        subprocess.run(command(out, mark), check=True, capture_output=True)
        end = time.monotonic()
        marks = json.loads(mark.read_text())
        return {"seconds": end - start, "cpu_seconds": cpu_seconds(resource.RUSAGE_CHILDREN),
                "import_seconds": marks["end"][0] - marks["start"][0],
                "import_cpu_seconds": marks["end"][1] - marks["start"][1],
                "peak_mb": peak_mb(), "blend_mb": out.stat().st_size / 1e6}


def stage_timer(figures):
    """A function ``done(stage)`` that puts into ``figures`` the processor seconds since its
    last call (or since now) under ``stage``, the reader child's included."""
    everything = (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN)
    last = cpu_seconds(*everything)

    def done(stage):
        nonlocal last
        now = cpu_seconds(*everything)
        figures[stage], last = now - last, now

    return done


def evaluate_and_save(done):
    """The scene's evaluation (what ``bpy.ops`` runs after an operator) and a save to a
    temporary .blend, timed by ``done`` as "depsgraph" and "save"."""
    import bpy

    bpy.context.view_layer.update()
    done("depsgraph")
    with tempfile.TemporaryDirectory(prefix="gait-bench-out-") as folder:
        bpy.ops.wm.save_as_mainfile(filepath=str(Path(folder) / "capture.blend"),
                                    check_existing=False)
    done("save")


STAGES = ("batch.py", "extension", "empty scene", "read", "reader child",
          "empties and curves", "depsgraph", "save")


def stages(path, keys):
    """Processor seconds of each stage of ``batch.py import --frame-rate SET --keys KEYS`` on
    ``path``, done as it does them, in this process after ``import bpy``: batch.py's own
    imports, loading the extension (module imports, registration), the empty scene, reading
    (``read_c3d``: the reader child, of which its own processor time is "reader child", the
    transfer, decoding, conversion to metres), the empties and their curves, the scene's
    evaluation that ``bpy.ops`` runs after an operator, and the save."""
    import bpy

    figures = {}
    done = stage_timer(figures)
    import batch

    done("batch.py")
    batch.load_extension()
    done("extension")
    # as where batch.py starts as a script: this process holds the factory startup file
    batch._factory_startup_as_loaded = bpy.app.factory_startup and not bpy.data.filepath
    batch.empty_scene()
    done("empty scene")
    from gait_analogy_extension.gait_analogy.capture.c3d_file import read_c3d
    from gait_analogy_extension.scene import marker_empties

    child = cpu_seconds(resource.RUSAGE_CHILDREN)
    capture = read_c3d(path)
    figures["reader child"] = cpu_seconds(resource.RUSAGE_CHILDREN) - child
    done("read")
    scene = bpy.context.scene
    scene.render.fps = int(RATE)
    marker_empties.build_markers(scene, capture, "bench",
                                 frames=marker_empties.scene_frames(capture, RATE), keys=keys)
    done("empties and curves")
    evaluate_and_save(done)
    figures["total"] = sum(figures[stage] for stage in STAGES if stage != "reader child")
    return figures


FLOOR_STAGES = ("empty scene", "empties and curves", "depsgraph", "save")


def marker_curves(capture, keys):
    """Per marker of ``capture`` (at --frame-rate SET: capture frame n at scene frame n): its
    label, first seen position, its three ``location`` curves as (n, 2) float32 (frame, value)
    in ``co`` order (keys where it is seen, or sampled points from its first to its last
    sight, a gap a line between its ends) and its visibility keys, or None if never hidden."""
    import numpy as np

    frames = np.arange(capture.frame_count, dtype=np.float64) + capture.first_frame
    for index, label in enumerate(capture.labels):
        xyz, seen = capture.positions[:, index], capture.valid[:, index]
        where = np.flatnonzero(seen)
        if not len(where):
            continue
        if keys == "SAMPLES":
            at = frames[where[0]: where[-1] + 1]
            values = [np.interp(at, frames[where], xyz[where, axis]) for axis in range(3)]
        else:
            at, values = frames[where], [xyz[where, axis] for axis in range(3)]
        curves = [np.stack([at, value], axis=1).astype(np.float32) for value in values]
        hidden = ~seen
        changes = np.concatenate(([0], np.flatnonzero(hidden[1:] != hidden[:-1]) + 1))
        visibility = None if seen.all() else np.stack(
            [frames[changes], hidden[changes]], axis=1).astype(np.float32)
        yield label, xyz[where[0]], curves, visibility


def floor(path, keys):
    """Blender's own share of ``batch.py import --frame-rate SET --keys KEYS``: the same scene
    (the empty scene, a collection, an empty per marker with its two properties, one action
    with a slot per empty, the ``location`` curves as keys or sampled points, the visibility
    keys) made by bare ``bpy`` calls from arrays computed before (with the product's reader),
    then the evaluation and the save; processor seconds of each."""
    from gait_analogy.capture.c3d_file import read_c3d

    made = list(marker_curves(read_c3d(path), keys))
    import bpy

    interpolation = {item.identifier: item.value for item in
                     bpy.types.Keyframe.bl_rna.properties["interpolation"].enum_items}
    figures = {}
    done = stage_timer(figures)
    bpy.ops.wm.read_homefile(use_factory_startup=True, use_empty=True)
    done("empty scene")
    scene = bpy.context.scene
    scene.render.fps = int(RATE)
    collection = bpy.data.collections.new("capture")
    scene.collection.children.link(collection)
    layered = bpy.app.version >= (4, 4, 0)  # one action, a slot per empty; 4.2: one each
    action = bpy.data.actions.new("capture")
    strip = action.layers.new("Layer").strips.new(type="KEYFRAME") if layered else None
    for label, first, curves, visibility in made:
        empty = bpy.data.objects.new(label, None)
        empty.empty_display_type, empty.empty_display_size = "SPHERE", 0.01
        empty["gait_analogy_c3d_label"], empty["gait_analogy_c3d_file"] = label, str(path)
        collection.objects.link(empty)
        empty.location = first
        animation = empty.animation_data_create()
        if layered:
            animation.action = action
            animation.action_slot = action.slots.new(id_type="OBJECT", name=label)
            bag = strip.channelbag(animation.action_slot, ensure=True)
            group, fcurves = bag.groups.new(label), bag.fcurves
        else:
            animation.action = bpy.data.actions.new(label)
            group, fcurves = animation.action.groups.new(label), animation.action.fcurves
        channels = [("location", axis, co, "LINEAR") for axis, co in enumerate(curves)]
        if visibility is not None:
            channels += [(name, 0, visibility, "CONSTANT")
                         for name in ("hide_viewport", "hide_render")]
        for data_path, axis, co, mode in channels:
            fcurve = fcurves.new(data_path, index=axis)
            fcurve.group = group
            if keys == "SAMPLES" and data_path == "location":
                fcurve.keyframe_points.add(1)
                fcurve.convert_to_samples(int(co[0, 0]), int(co[-1, 0]) + 1)
                fcurve.sampled_points.foreach_set("co", co.ravel())
                continue
            fcurve.keyframe_points.add(len(co))
            fcurve.keyframe_points.foreach_set("co_ui", co.ravel())
            fcurve.keyframe_points.foreach_set("interpolation", [interpolation[mode]] * len(co))
    done("empties and curves")
    evaluate_and_save(done)
    figures["total"] = sum(figures[stage] for stage in FLOOR_STAGES)
    return figures


def measure(kind, path, io_anim_c3d=None):
    """Run one measurement in this process; returns a dict of figures."""
    if kind.startswith("stages-"):
        return stages(path, kind[len("stages-"):])
    if kind.startswith("floor-"):
        return floor(path, kind[len("floor-"):])
    if kind.startswith("batch-"):  # batch-RATE-KEYS: batch.py import --frame-rate --keys
        _, rate, keys = kind.split("-")
        return start_to_saved(lambda out, mark: [
            sys.executable, __file__, "--run-batch", str(mark), "import", str(path),
            "--frame-rate", rate, "--keys", keys, "--out", str(out)])
    if kind == "io_anim_c3d":
        return start_to_saved(lambda out, mark: [
            sys.executable, __file__, "--run-io-anim-c3d", str(io_anim_c3d), str(path),
            str(out), str(mark)])
    if kind == "ezc3d":
        import ezc3d

        start = time.perf_counter()
        capture = ezc3d.c3d(str(path), extract_forceplat_data=False)
        seconds = time.perf_counter() - start
        return {"seconds": seconds, "frames": int(capture["data"]["points"].shape[2]),
                "peak_mb": peak_mb()}
    if kind == "read":
        from gait_analogy.capture.c3d_file import read_c3d

        start = time.perf_counter()
        capture = read_c3d(path)
        return {"seconds": time.perf_counter() - start, "frames": capture.frame_count,
                "reader": capture.reader, "peak_mb": peak_mb()}
    import bpy

    import batch

    batch.load_extension()
    batch.empty_scene()
    scene = bpy.context.scene
    if not kind.startswith("window-"):
        scene.render.fps = int(RATE)
    if kind == "operator":
        start = time.perf_counter()
        bpy.ops.gait.import_c3d(filepath=str(path), frame_rate="SET")
        return {"seconds": time.perf_counter() - start, "peak_mb": peak_mb()}
    if kind.startswith("window-"):  # window-RATE-KEYS: the operator and its undo step
        _, rate, keys = kind.split("-")
        bpy.ops.ed.undo_push(message="before the import")
        start = time.perf_counter()
        bpy.ops.gait.import_c3d(filepath=str(path), frame_rate=rate, keys=keys)
        bpy.ops.ed.undo_push(message="Import C3D Markers")
        return {"seconds": time.perf_counter() - start, "peak_mb": peak_mb()}
    from gait_analogy_extension.gait_analogy.capture.c3d_file import read_c3d
    from gait_analogy_extension.scene import marker_empties

    start = time.perf_counter()
    capture = read_c3d(path)
    read_seconds = time.perf_counter() - start
    start = time.perf_counter()
    frames = marker_empties.scene_frames(capture, RATE)
    marker_empties.build_markers(scene, capture, "bench", frames=frames)
    return {"read_seconds": read_seconds, "build_seconds": time.perf_counter() - start,
            "keys": int(capture.valid.sum()) * 3, "peak_mb": peak_mb()}


def run(kind, path, repeat, io_anim_c3d=None):
    """The measurement in ``repeat`` fresh processes; per figure the smallest (on a shared
    machine the least disturbed run)."""
    return run_in_turns([kind], path, repeat, io_anim_c3d)[kind]


def run_in_turns(kinds, path, repeat, io_anim_c3d=None):
    """Each measurement of ``kinds`` in ``repeat`` fresh processes, the kinds taking turns (so
    that other work on the machine falls on all of them alike); per kind and figure the
    smallest."""
    runs = {kind: [] for kind in kinds}
    extra = ["--io-anim-c3d", str(io_anim_c3d)] if io_anim_c3d else []
    for _ in range(repeat):
        for kind in kinds:
            done = subprocess.run(
                [sys.executable, __file__, "--measure", kind, str(path), *extra],
                capture_output=True, text=True, check=True)
            runs[kind].append(json.loads(done.stdout.strip().splitlines()[-1]))
    return {kind: {key: min(r[key] for r in made) if isinstance(made[0][key], float)
                   else made[0][key] for key in made[0]} for kind, made in runs.items()}


def timed(figures, span=""):
    """Wall (processor) seconds of the whole process (``span`` "") or the import ("import_")."""
    return f"{figures[span + 'seconds']:.3f} ({figures[span + 'cpu_seconds']:.3f})"


def ratio(ours, theirs, span=""):
    """Our time over theirs, wall clock (processor time)."""
    return (f"{ours[span + 'seconds'] / theirs[span + 'seconds']:.2f} "
            f"({ours[span + 'cpu_seconds'] / theirs[span + 'cpu_seconds']:.2f})")


def load():
    """The machine's 1-minute load average, as a sentence."""
    return f"load {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores"


def write_capture(folder, frames):
    """Write the capture of ``frames`` frames into ``folder`` (in a child: a process's peak
    memory passes on to the processes it starts); returns its path."""
    path = Path(folder) / f"capture_{frames}.c3d"
    subprocess.run([sys.executable, __file__, "--write", f"{frames}", str(path)], check=True)
    return path


def lengths_table(args, folder, has_io):
    """Per length: the figures of each measurement, both spans of batch.py and io_anim_c3d,
    and the stages."""
    print(f"{MARKERS} markers at {RATE:g} Hz; seconds and peak resident memory (MB)")
    header = ("capture", "frames", "file MB", "ezc3d s", "ezc3d MB", "read s", "reader",
              "read MB", "build s", "keys", "scene MB", "operator s", "operator MB")
    saved_header = ("capture", "span", "keys s (cpu)", "keys MB", "samples s (cpu)",
                    "samples MB", "io_anim_c3d s (cpu)", "io_anim_c3d MB", "keys / io",
                    "samples / io")
    saved_rows, stage_rows = [], []
    print(" | ".join(header))
    lengths = [round(s * RATE) for s in args.seconds] if args.seconds else args.frames
    for number, frames in enumerate(lengths):
        seconds, size = frames / RATE, f"{frames:,} ({frames / RATE:g} s)"
        path = write_capture(folder, frames)
        has_io_here = has_io and seconds <= args.io_anim_c3d_up_to
        if number == 0:  # fills the bytecode cache
            run("batch-SET-CAPTURE", path, 1)
            if has_io_here:
                run("io_anim_c3d", path, 1, args.io_anim_c3d)
        ezc3d_alone, read, scene, operator = (
            run(kind, path, args.repeat) for kind in ("ezc3d", "read", "scene", "operator"))
        # the spans of batch.py and of io_anim_c3d, taking turns
        importers = ["batch-SET-CAPTURE", "batch-SET-SAMPLES",
                     *(["io_anim_c3d"] * has_io_here)]
        spans = run_in_turns(importers, path, args.repeat, args.io_anim_c3d)
        keys, samples = spans["batch-SET-CAPTURE"], spans["batch-SET-SAMPLES"]
        io = spans.get("io_anim_c3d")
        row = (size, f"{read['frames']}", f"{path.stat().st_size / 1e6:.1f}",
               f"{ezc3d_alone['seconds']:.2f} ({ezc3d_alone['frames']} frames)",
               f"{ezc3d_alone['peak_mb']:.0f}", f"{read['seconds']:.2f}", read["reader"],
               f"{read['peak_mb']:.0f}", f"{scene['build_seconds']:.2f}",
               f"{scene['keys']}", f"{scene['peak_mb']:.0f}",
               f"{operator['seconds']:.2f}", f"{operator['peak_mb']:.0f}")
        print(" | ".join(row), flush=True)
        for keys_kind in ("SAMPLES", "CAPTURE"):
            staged = run(f"stages-{keys_kind}", path, args.repeat)
            stage_rows.append([size, keys_kind.lower()] + [
                f"{staged[stage]:.3f}" for stage in (*STAGES, "total")])
            bare = run(f"floor-{keys_kind}", path, args.repeat)
            stage_rows.append([size, f"{keys_kind.lower()}, Blender's own calls"] + [
                f"{bare[stage]:.3f}" if stage in bare else "-" for stage in (*STAGES, "total")])
        for span, title in (("", "process"), ("import_", "import")):
            saved = [size, title, timed(keys, span), f"{keys['peak_mb']:.0f}",
                     timed(samples, span), f"{samples['peak_mb']:.0f}"]
            if io is not None:
                saved += [timed(io, span), f"{io['peak_mb']:.0f}", ratio(keys, io, span),
                          ratio(samples, io, span)]
            else:
                saved += ["-"] * 4
            saved_rows.append(saved)
        path.unlink()
    print("\nbatch.py import --frame-rate SET, and io_anim_c3d with its defaults: the whole "
          "process (process) and from just after `import bpy` to the saved .blend (import), "
          "with the process's peak resident memory (MB)")
    print(" | ".join(saved_header))
    for saved in saved_rows:
        print(" | ".join(saved))
    print("\nwhere the import's processor seconds go (the same work as batch.py import, in "
          "stages; least of the runs), and Blender's own calls for the same scene made from "
          "arrays computed before (its floor)")
    print(" | ".join(("capture", "keys", *STAGES, "total")))
    for row in stage_rows:
        print(" | ".join(row))


MEMORY_GOAL_MB = 2000.0  # 2 GB


def memory_table(args, folder, has_io):
    """The long capture through batch.py import with each Keys choice and frame rate, and in
    Blender's window (an undo step kept): peak resident memory against the goal, seconds."""
    lengths = [round(s * RATE) for s in (args.seconds or [1000.0])]
    keys_choices = ("SAMPLES", "CAPTURE", "SCENE")
    for frames in lengths:
        size = f"{frames:,} frames ({frames / RATE:g} s) of {MARKERS} markers at {RATE:g} Hz"
        path = write_capture(folder, frames)
        run("batch-SET-SAMPLES", path, 1)  # fills the bytecode cache
        kinds = [f"{where}-{rate}-{keys}" for where in ("batch", "window")
                 for rate in ("SET", "KEEP") for keys in keys_choices]
        if has_io and frames / RATE <= args.io_anim_c3d_up_to:
            kinds.append("io_anim_c3d")
        figures = run_in_turns(kinds, path, args.repeat, args.io_anim_c3d)
        print(f"\n{size}: peak resident memory (MB, goal under {MEMORY_GOAL_MB:.0f}) and "
              "seconds, wall (processor); least of the runs")
        print(" | ".join(("import", "frame rate", "keys", "peak MB", "goal", "process s",
                          "import s", ".blend MB")))
        for kind in kinds:
            made = figures[kind]
            where, rate, keys = kind.split("-") if kind != "io_anim_c3d" else (kind, "", "")
            title = {"batch": "batch.py import", "window": "operator and its undo step"}
            scene_rate = {"SET": f"SET ({RATE:g} fps)", "KEEP": "KEEP (24 fps)", "": "-"}
            row = [title.get(where, where), scene_rate[rate], keys.lower() or "its own",
                   f"{made['peak_mb']:.0f}",
                   "met" if made["peak_mb"] < MEMORY_GOAL_MB else "missed"]
            if "import_seconds" in made:
                row += [timed(made), timed(made, "import_"), f"{made['blend_mb']:.1f}"]
            else:
                row += ["-", f"{made['seconds']:.3f}", "-"]
            print(" | ".join(row), flush=True)
        path.unlink()


def main():
    if sys.argv[1:2] == ["--run-batch"]:  # before argparse: the span starts at once
        run_batch(sys.argv[2], sys.argv[3:])
        return
    if sys.argv[1:2] == ["--run-io-anim-c3d"]:
        run_io_anim_c3d(*sys.argv[2:6])
        return
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sizes = parser.add_mutually_exclusive_group()
    sizes.add_argument("--frames", type=int, nargs="+",
                       default=[300, 1000, 3000, 10000, 20000],
                       help="capture lengths in frames at 200 Hz (default 300 1000 3000 10000 "
                       "20000)")
    sizes.add_argument("--seconds", type=float, nargs="+",
                       help="capture lengths in seconds instead (e.g. 1000: 200,000 frames)")
    parser.add_argument("--memory", action="store_true",
                        help="peak memory of the long capture (1,000 s unless --seconds) with "
                        "each Keys choice, through batch.py and in Blender's window")
    parser.add_argument("--repeat", type=int, default=1,
                        help="runs of each measurement; the smallest figures are printed")
    parser.add_argument("--io-anim-c3d", type=Path, default=IO_ANIM_C3D, metavar="FOLDER",
                        help="the io_anim_c3d add-on's folder (default: ../io_anim_c3d)")
    parser.add_argument("--io-anim-c3d-up-to", type=float, default=100, metavar="SECONDS",
                        help="the longest capture io_anim_c3d is run on (default 100 s, "
                        "which keeps the run short)")
    parser.add_argument("--measure", nargs=2, metavar=("KIND", "PATH"), help=argparse.SUPPRESS)
    parser.add_argument("--write", nargs=2, metavar=("SECONDS", "PATH"), help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.write:
        write_file(Path(args.write[1]), int(args.write[0]))
        return
    if args.measure:
        print(json.dumps(measure(args.measure[0], Path(args.measure[1]), args.io_anim_c3d)))
        return
    has_io = (args.io_anim_c3d / "__init__.py").is_file()
    if not has_io:
        print(f"io_anim_c3d is not at {args.io_anim_c3d}: its columns are skipped (see --help)")
    print(f"start: {load()}", flush=True)
    with tempfile.TemporaryDirectory(prefix="gait-bench-") as folder:
        # the bytecode cache a user's Blender keeps, shared by the processes started from here
        os.environ.pop("PYTHONDONTWRITEBYTECODE", None)
        os.environ["PYTHONPYCACHEPREFIX"] = str(Path(folder) / "pycache")
        (memory_table if args.memory else lengths_table)(args, folder, has_io)
    print(f"end: {load()}")


if __name__ == "__main__":
    main()
