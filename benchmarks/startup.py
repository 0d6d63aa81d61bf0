"""What the enabled extension adds to every Blender start: loading the preferences.

Every start of Blender loads the preferences, which registers every enabled extension. Two
empty user folders are made: in one the linux-x64 zip is installed and enabled (as from
Edit > Preferences > Get Extensions > Install from Disk), the other stays clean. Then, in
fresh processes taking turns (the machine may be busy with other work, so each figure is the
median of its runs), ``bpy.ops.wm.read_userpref()`` is timed in each. Goal: at most 0.05 s
added.

Usage: ``python benchmarks/startup.py [--zip gait_analogy-...-linux_x64.zip] [--repeat 9]``;
without ``--zip`` the zips are built first (tools/build_extension.py).
"""

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tools import blender_session  # noqa: E402

GOAL_S = 0.05

INSTALL = """
import sys, bpy
result = bpy.ops.extensions.package_install_files(filepath=sys.argv[1], repo="user_default",
                                                  enable_on_install=True)
assert result == {"FINISHED"}, result
bpy.ops.wm.save_userpref()
"""
CLEAN = "import bpy; bpy.ops.wm.save_userpref()"
LOAD = """
import json, sys, time
import bpy
start = time.perf_counter()
bpy.ops.wm.read_userpref()
seconds = time.perf_counter() - start
enabled = [addon.module for addon in bpy.context.preferences.addons
           if addon.module.startswith("bl_ext.")]
print(json.dumps({"seconds": seconds, "enabled": enabled, "blender": bpy.app.version_string}))
"""


def build_zip(out):
    done = subprocess.run([sys.executable, str(ROOT / "tools" / "build_extension.py"),
                           "--out", str(out)], capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(done.stdout + done.stderr)
    return next(Path(out).glob("*-linux_x64.zip"))


def session(code, *args, user, site, cwd):
    """Run ``code`` in a session of ``user``; returns its last printed line."""
    script = Path(cwd) / "script.py"
    script.write_text(code)
    done = blender_session.run([script, *args], user=user, site=site, cwd=cwd)
    if done.returncode != 0:
        sys.exit(done.stdout + done.stderr)
    lines = done.stdout.strip().splitlines()
    return lines[-1] if lines else ""


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--zip", type=Path, help="the linux-x64 zip (default: build it)")
    parser.add_argument("--repeat", type=int, default=9, help="runs per user folder")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        zip_path = args.zip.resolve() if args.zip else build_zip(tmp / "build")
        site = blender_session.blender_like_path(tmp)
        users = {"clean": tmp / "clean", "with the extension": tmp / "extension"}
        session(CLEAN, user=users["clean"], site=site, cwd=tmp)
        session(INSTALL, zip_path, user=users["with the extension"], site=site, cwd=tmp)
        times = {name: [] for name in users}
        enabled = {}
        for _ in range(args.repeat):
            for name, user in users.items():
                run = json.loads(session(LOAD, user=user, site=site, cwd=tmp))
                times[name].append(run["seconds"])
                enabled[name] = run["enabled"]
    print(f"Blender {run['blender']} (bpy module, Python {sys.version.split()[0]}), "
          f"{zip_path.name}, {args.repeat} runs each")
    for name, seconds in times.items():
        print(f"  loading the preferences, {name:<18}: median {statistics.median(seconds):.3f} s"
              f" (min {min(seconds):.3f}, max {max(seconds):.3f}); enabled: "
              f"{', '.join(enabled[name]) or 'no extension'}")
    added = statistics.median(times["with the extension"]) - statistics.median(times["clean"])
    verdict = "within" if added <= GOAL_S else "OVER"
    print(f"  added by the extension: {added:+.3f} s ({verdict} the goal of {GOAL_S} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
