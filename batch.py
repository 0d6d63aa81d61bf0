"""Headless entry of Gait Analogy.

Runs the same operators as the sidebar panel, either inside Blender::

    blender -b --factory-startup --python batch.py -- SUBCOMMAND ARGS

or with the ``bpy`` module from PyPI::

    python batch.py SUBCOMMAND ARGS

Exit status 0 on success; on bad input one line on stderr and a non-zero status.
"""

import argparse
import importlib.util
import os
import re
import sys
from pathlib import Path

import bpy

ROOT = Path(__file__).resolve().parent
PACKAGE = "gait_analogy_extension"
EXIT_BAD_INPUT = 2


def load_extension():
    """Import the extension from this folder under a fixed package name and register it."""
    if PACKAGE in sys.modules:
        return sys.modules[PACKAGE]
    spec = importlib.util.spec_from_file_location(
        PACKAGE, ROOT / "__init__.py", submodule_search_locations=[str(ROOT)]
    )
    module = importlib.util.module_from_spec(spec)
    sys.modules[PACKAGE] = module
    spec.loader.exec_module(module)
    module.register()
    return module


def skip_crashing_exit(status):
    """End the process at once with ``status`` where a normal exit would crash.

    The bpy module of Blender 4.2 crashes (SIGSEGV) in its C++ clean-up after Python has ended
    once Python classes were registered (a property with a poll function is enough, even
    unregistered again): seen with bpy 4.2.23, not with bpy 5.0.1. In a Blender binary and
    on 5.0 this returns and the process ends as usual.
    """
    if bpy.app.binary_path or bpy.app.version >= (5, 0, 0):
        return
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status)


def end_process(status):
    """End batch.py's process with ``status`` once its work is done.

    Everything it writes is written and closed by then. With the bpy module the process ends at
    once: Blender's teardown, which frees every datablock of the scene one by one (0.08 s of
    processor time after importing 100 s of 63 markers, more for larger scenes), is skipped, and
    Blender's session temporary folder is removed as the teardown would (see
    :func:`session_folder`). In a Blender binary, Blender ends as usual.
    """
    if bpy.app.binary_path:
        sys.exit(status)
    folder = session_folder(bpy.app.tempdir)
    if folder is not None:
        import shutil  # here: 2 ms of imports (bz2, lzma) that the work before needs none of

        shutil.rmtree(folder, ignore_errors=True)
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status)


def session_folder(tempdir):
    """``tempdir`` (``bpy.app.tempdir``) as a Path where it is the folder Blender made for this
    session ("blender_" and six characters, inside the temporary folder), else None.

    Where Blender cannot make one (a temporary folder that is full, read-only or too deep for
    Blender's 1,024-character paths) ``bpy.app.tempdir`` is the shared temporary folder itself,
    which holds other programs' files and other runs' inputs: it is never removed.
    """
    folder = Path(tempdir)
    return folder if re.fullmatch(r"blender_\w{6}", folder.name) else None


class BadInput(Exception):
    """Raised by a subcommand for input it cannot use; its message is the one stderr line."""


def run_operator(operator, **options):
    """Call a ``bpy.ops`` operator; an error it reports becomes :class:`BadInput`."""
    try:
        result = operator(**options)
    except RuntimeError as error:
        raise BadInput(operator_error(operator.idname_py(), str(error))) from None
    if "FINISHED" not in result:
        raise BadInput(f"{operator.idname_py()} did not finish: {sorted(result)}")
    return result


def operator_error(idname, message):
    """The one line that says why operator ``idname`` failed, from its RuntimeError ``message``.

    An error the operator reports is its first line. Where the operator stopped on an exception
    Blender's message is its traceback ("Python: Traceback ..."): the line naming the exception
    is given, with the operator, instead of the traceback's first line, which says nothing.
    """
    lines = message.strip().removeprefix("Error:").strip().splitlines() or ["failed"]
    if not lines[0].startswith("Python: Traceback"):
        return lines[0]
    raised = [line for line in lines[1:] if line.strip() and not line[0].isspace()
              and not line.startswith("Location:")]
    cause = raised[-1] if raised else "an exception"
    return f"{idname} stopped on {cause} (a defect of Gait Analogy: its traceback is above)"


def save_blend(path):
    """Save the current scene as ``path`` (a .blend file), creating its folder."""
    path = Path(path).resolve()
    path.parent.mkdir(parents=True, exist_ok=True)
    bpy.ops.wm.save_as_mainfile(filepath=str(path), check_existing=False)
    return path


COMMANDS = {}


def command(name, help_text):
    """Register a subcommand: ``configure(parser)`` adds its arguments, ``run(args)`` does it."""

    def decorate(configure):
        COMMANDS[name] = (help_text, configure)
        return configure

    return decorate


def _numbered(path, index, count):
    """``path`` itself for a single result, else ``stem_N.ext`` for result N (from 1)."""
    path = Path(path)
    return path if count == 1 else path.with_name(f"{path.stem}_{index + 1}{path.suffix}")


@command("synthesize", "make B' from healthy A, affected A' and target B captures")
def configure_synthesize(parser):
    parser.add_argument("--healthy", action="append", required=True, metavar="FILE",
                        help="healthy capture of the first dog (A, .bvh or .c3d); repeatable")
    parser.add_argument("--affected", action="append", required=True, metavar="FILE",
                        help="affected capture of the same dog (A'); repeatable")
    parser.add_argument("--target", action="append", required=True, metavar="FILE",
                        help="healthy capture of the second dog (B); repeatable")
    parser.add_argument("--standard-healthy", action="store_true",
                        help="average several healthy captures into one standard")
    parser.add_argument("--standard-affected", action="store_true",
                        help="average several affected captures into one standard")
    parser.add_argument("--out", metavar="RESULT.blend", help="save the scene with B' here")
    parser.add_argument("--export-bvh", metavar="FILE",
                        help="write B' as BVH (numbered if several)")
    parser.add_argument("--export-c3d", metavar="FILE",
                        help="write B' as C3D markers: the target's marker set, or its joints")
    parser.add_argument("--report", metavar="FILE.json",
                        help="gait figures of A, A', B, B' as JSON, with a PNG figure beside")
    parser.add_argument("--preview", metavar="FILE.mp4",
                        help="render A, A', B, B' side by side (side and top views) to a video")
    parser.add_argument("--preview-size", default="480x540", metavar="WIDTHxHEIGHT",
                        help="pixels of each of the two views (default 480x540)")
    parser.add_argument("--preview-frames", default="", metavar="FIRST:LAST",
                        help="frames of the compare layout to render (default: all it plays)")
    parser.add_argument("--no-compare", action="store_true",
                        help="no compare layout in the saved scene (made by default with --out)")
    parser.add_argument("--no-cleanup", action="store_true",
                        help="leave B''s footskate as synthesized (no IK cleanup)")
    parser.add_argument("--paws", default="", metavar="LH=bone,LF=bone,RH=bone,RF=bone",
                        help="the paw bones, where they are not the limb-chain ends")
    for role in ("healthy", "affected", "target"):
        parser.add_argument(f"--{role}-frames", type=int, nargs=2, default=(0, 0),
                            metavar=("FIRST", "LAST"),
                            help=f"the {role} captures' frames to use (from 1, inclusive), taken "
                            "as they are, without cutting them to corresponding strides")
    parser.add_argument("--bvh-unit", default="auto", choices=["auto", "m", "cm", "mm", "in"],
                        help="the unit of the BVH inputs (auto: metres unless the skeleton is "
                        "implausible for a dog, then centimetres or millimetres)")
    parser.add_argument("--wa", type=float,
                        help="smoothness of a(t), unit-free (default: gait.synthesize's)")
    parser.add_argument("--wb", type=float,
                        help="smoothness of b(t), unit-free (default: gait.synthesize's)")
    return run_synthesize


def run_synthesize(args):
    """Import the inputs, run the synthesis operator, clean up, write what was asked for."""
    from gait_analogy_extension.gait_analogy.gait.paws import parse_paws
    from gait_analogy_extension.scene import armature, captures, files, gaits, keys
    from gait_analogy_extension.scene.keys import INPUT_KEYS, RESULT_KEY, TARGET_FRAMES_KEY

    if args.preview and args.no_compare:
        raise BadInput("--preview renders the compare layout: leave out --no-compare")
    empty_scene()
    markers, roles = {}, {}
    for role in ("healthy", "affected", "target"):
        roles[role] = []
        for path in getattr(args, role):
            obj, capture_markers = captures.import_motion_file(
                bpy.context, path, bvh_unit=args.bvh_unit, report=print)
            markers[obj.name] = capture_markers
            roles[role].append(obj.name)
    paws = parse_paws(args.paws) if args.paws.strip() else None
    before = set(bpy.data.objects)
    weights = {name: value for name, value in (("wa", args.wa), ("wb", args.wb))
               if value is not None}
    run_operator(bpy.ops.gait.synthesize,
                 **{role: [{"name": name} for name in roles[role]] for role in roles},
                 standard_healthy=args.standard_healthy,
                 standard_affected=args.standard_affected, paws=args.paws,
                 healthy_range=args.healthy_frames, affected_range=args.affected_frames,
                 target_range=args.target_frames, **weights)
    results = [obj for obj in bpy.data.objects if obj not in before and RESULT_KEY in obj]
    for index, obj in enumerate(results):
        first, last = keys.read(obj, TARGET_FRAMES_KEY)
        line = f"B' {index + 1}: {obj.name!r} ({obj[RESULT_KEY]}; B's frames {first}-{last})"
        if not args.no_cleanup:
            line += ", " + _clean_footskate(obj, args.paws)
        first, last = armature.frame_span(obj)
        frames, fps = last - first + 1, armature.frame_rate(obj)
        line += f", {frames} frames at {fps:g} fps"
        inputs = {role: bpy.data.objects.get(keys.read(obj, key))
                  for role, key in INPUT_KEYS.items()}
        if args.export_bvh:
            path = files.export_bvh(bpy.context, obj,
                                    _numbered(args.export_bvh, index, len(results)), fps, frames)
            line += f", BVH {path}"
        if args.export_c3d:
            path = captures.export_c3d(obj, _numbered(args.export_c3d, index, len(results)),
                                       target_obj=inputs["B"],
                                       markers=markers[keys.read(obj, INPUT_KEYS["B"])])
            line += f", C3D {path}"
        if args.report:
            roles_present = {r: o for r, o in inputs.items() if o is not None} | {"B'": obj}
            written = gaits.write_report(
                _numbered(args.report, index, len(results)), roles_present, paws=paws)
            line += ", report " + ", ".join(str(p) for p in written)
        print(line)
        if (args.out or args.preview) and not args.no_compare:
            _compare(obj, index, len(results), args, paws)
    if args.out:
        print(f"scene saved: {save_blend(args.out)}")
    return results


def _compare(obj, index, count, args, paws):
    """The compare layout of B' ``obj`` (moved across by its index), and its video if asked."""
    from gait_analogy_extension.operators.compare import roles_of_result
    from gait_analogy_extension.scene import compare, preview_video

    layout = compare.build_layout(bpy.context, roles_of_result(obj), paws=paws,
                                  offset_m=-index * 12.0)
    print(f"compare layout: collection {layout.collection.name!r}, frames {layout.frames[0]} "
          f"to {layout.frames[1]}")
    if args.preview:
        path, frames, per_frame = preview_video.render_preview(
            bpy.context, layout.collection, _numbered(args.preview, index, count),
            size=_preview_size(args.preview_size), frames=_preview_frames(args.preview_frames),
            report=print)
        print(f"preview video: {path} ({frames} frames, {per_frame:.2f} s a frame, "
              f"{path.stat().st_size / 1e6:.1f} MB)")


def _preview_size(text):
    try:
        width, height = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise BadInput(f"--preview-size must be WIDTHxHEIGHT, like 480x540; got {text!r}") from None
    return width, height


def _preview_frames(text):
    if not text.strip():
        return None
    try:
        first, last = (int(v) for v in text.split(":"))
    except ValueError:
        raise BadInput(f"--preview-frames must be FIRST:LAST, like 1:120; got {text!r}") from None
    return first, last


def _clean_footskate(obj, paws):
    """Run the footskate cleanup on ``obj`` (``paws``: "LH=bone,..." or empty); a sentence
    saying what it did."""
    view_layer = bpy.context.view_layer
    for other in view_layer.objects:
        other.select_set(other == obj)
    view_layer.objects.active = obj
    try:
        run_operator(bpy.ops.gait.clean_footskate, paws=paws)
    except BadInput as error:
        print(f"gait-analogy: warning: {obj.name}: footskate not cleaned: {error}",
              file=sys.stderr)
        return "footskate not cleaned"
    return "footskate cleaned"


def empty_scene():
    """Start from Blender's empty factory scene, keeping the preferences.

    Not ``read_factory_settings``: resetting the preferences makes Blender delete the wheels of
    the extensions they do not enable, which takes scipy, ezc3d and matplotlib away from an
    installed Gait Analogy that this session runs from its folder.
    """
    bpy.ops.wm.read_homefile(use_factory_startup=True, use_empty=True)
    load_extension_state()


def load_extension_state():
    """Re-register after a factory reset, which unregisters add-ons loaded by hand."""
    module = sys.modules[PACKAGE]
    if not hasattr(bpy.types, "GAIT_OT_synthesize"):
        module.register()


DEMO_INPUTS = ("labrador_healthy", "labrador_hip_dysplasia", "german_shepherd_healthy")


@command("demo", "the hip dysplasia case on the bundled sample dogs")
def configure_demo(parser):
    parser.add_argument("--out", default="out/demo", metavar="FOLDER",
                        help="folder for the results (default: out/demo)")
    return run_demo


def run_demo(args):
    """Healthy Labrador : Labrador with hip dysplasia :: healthy German Shepherd."""
    samples = ROOT / "samples"
    folder = Path(args.out).resolve()
    healthy, affected, target = (samples / f"{stem}.bvh" for stem in DEMO_INPUTS)
    result = folder / "german_shepherd_hip_dysplasia"
    demo_args = build_parser("synthesize").parse_args([
        "synthesize", "--healthy", str(healthy), "--affected", str(affected),
        "--target", str(target), "--out", f"{result}.blend", "--export-bvh", f"{result}.bvh",
        "--report", f"{result}.json", "--preview", f"{result}.mp4",
    ])
    run_synthesize(demo_args)
    print(f"demo results are in {folder}")


@command("import", "Import the markers of a C3D file as animated empties and save a .blend")
def configure_import(parser):
    parser.add_argument("file", type=Path, help="the .c3d file")
    parser.add_argument("--out", type=Path, required=True, help="the .blend file to write")
    parser.add_argument("--scale", type=float, default=1.0, help="scene units per metre")
    parser.add_argument("--up-axis", default="AUTO",
                        choices=["AUTO", "+Z", "+Y", "+X", "-Z", "-Y", "-X"],
                        help="the file's axis that becomes Blender's Z (AUTO: POINT:Y_SCREEN)")
    parser.add_argument("--frame-rate", default="KEEP", choices=["KEEP", "SET"],
                        help="KEEP the scene's rate (keys at the capture's times) or SET it "
                        "to the capture's")
    parser.add_argument("--keys", default="SAMPLES", choices=["SAMPLES", "CAPTURE", "SCENE"],
                        help="SAMPLES: sampled points per whole scene frame (the default; 16 "
                        "bytes each against about 72 for a key), or keys: a key per CAPTURE "
                        "frame or per whole SCENE frame")

    def run(args):
        empty_scene()
        run_operator(bpy.ops.gait.import_c3d, filepath=str(args.file.resolve()),
                     scale=args.scale, up_axis=args.up_axis, frame_rate=args.frame_rate,
                     keys=args.keys)
        print(f"gait-analogy: wrote {save_blend(args.out)}")

    return run


def build_parser(command=None):
    """The command line parser; with ``command`` (a subcommand's name) only that subcommand's
    arguments are added (the others are listed, unconfigured): 0.6 ms instead of 3.5 ms."""
    parser = argparse.ArgumentParser(prog="batch.py", description=__doc__.splitlines()[0])
    subparsers = parser.add_subparsers(dest="command", required=True)
    for name, (help_text, configure) in COMMANDS.items():
        sub = subparsers.add_parser(name, help=help_text)
        if command in (None, name):
            sub.set_defaults(run=configure(sub))
    return parser


def script_arguments(argv):
    """The arguments meant for this script: after ``--`` inside Blender, else argv[1:]."""
    return argv[argv.index("--") + 1 :] if "--" in argv else argv[1:]


def main(argv=None):
    arguments = script_arguments(sys.argv if argv is None else argv)
    command = arguments[0] if arguments and arguments[0] in COMMANDS else None
    args = build_parser(command).parse_args(arguments)
    load_extension()
    from gait_analogy_extension.gait_analogy import GaitAnalogyError

    try:
        args.run(args)
    except (BadInput, GaitAnalogyError, OSError) as error:
        print(f"gait-analogy: error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    return 0


if __name__ == "__main__":
    end_process(main())
