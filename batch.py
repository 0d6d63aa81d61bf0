"""Headless entry of Gait Analogy.

Runs the same operators as the sidebar panel, either inside Blender::

    blender -b --factory-startup --python batch.py -- SUBCOMMAND ARGS

or with the ``bpy`` module from PyPI::

    python batch.py SUBCOMMAND ARGS

Exit status 0 on success; on bad input one line on stderr and a non-zero status.
"""

import argparse
import importlib.util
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


class BadInput(Exception):
    """Raised by a subcommand for input it cannot use; its message is the one stderr line."""


def run_operator(operator, **options):
    """Call a ``bpy.ops`` operator; an error it reports becomes :class:`BadInput`."""
    try:
        result = operator(**options)
    except RuntimeError as error:
        message = str(error).strip()
        message = message.removeprefix("Error:").strip().splitlines()[0]
        raise BadInput(message) from None
    if "FINISHED" not in result:
        raise BadInput(f"{operator.idname_py()} did not finish: {sorted(result)}")
    return result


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

    def run(args):
        run_operator(bpy.ops.gait.import_c3d, filepath=str(args.file.resolve()),
                     scale=args.scale, up_axis=args.up_axis, frame_rate=args.frame_rate)
        print(f"gait-analogy: wrote {save_blend(args.out)}")

    return run


def build_parser():
    parser = argparse.ArgumentParser(prog="batch.py", description=__doc__.splitlines()[0])
    subparsers = parser.add_subparsers(dest="command", required=True)
    for name, (help_text, configure) in COMMANDS.items():
        sub = subparsers.add_parser(name, help=help_text)
        sub.set_defaults(run=configure(sub))
    return parser


def script_arguments(argv):
    """The arguments meant for this script: after ``--`` inside Blender, else argv[1:]."""
    return argv[argv.index("--") + 1 :] if "--" in argv else argv[1:]


def main(argv=None):
    args = build_parser().parse_args(script_arguments(sys.argv if argv is None else argv))
    load_extension()
    from gait_analogy_extension.gait_analogy import GaitAnalogyError

    try:
        args.run(args)
    except (BadInput, GaitAnalogyError, OSError) as error:
        print(f"gait-analogy: error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    return 0


if __name__ == "__main__":
    sys.exit(main())
