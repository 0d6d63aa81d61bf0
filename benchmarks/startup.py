"""What the enabled extension adds to every Blender start: loading the preferences.

Every start of Blender loads the preferences, which registers every enabled extension. Two
empty user folders are made: in one the linux-x64 zip is installed and enabled (as from
Edit > Preferences > Get Extensions > Install from Disk), the other stays clean. Then, in
fresh processes taking turns, ``bpy.ops.wm.read_userpref()`` is timed in each: the CPU time
the process spends in it (what the start costs on an otherwise idle machine; other work on a
shared machine barely changes it) and the wall-clock time, each as the median of the runs.
Goal: at most 0.05 s of CPU time added. Blender 4.2's bpy module crashes in
``read_userpref``; there the extensions that the preferences enable are registered as its
start does (``addon_utils.enable``), which is the extension's part of the start.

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

# Each session ends with os._exit: the bpy module of Blender 4.2 crashes on a normal exit once
# Python classes were registered (see batch.skip_crashing_exit).
INSTALL = """
import os, sys, bpy
result = bpy.ops.extensions.package_install_files(filepath=sys.argv[1], repo="user_default",
                                                  enable_on_install=True)
assert result == {"FINISHED"}, result
bpy.ops.wm.save_userpref()
sys.stdout.flush()
os._exit(0)
"""
CLEAN = "import os, bpy; bpy.ops.wm.save_userpref(); os._exit(0)"
LOAD = """
import json, os, sys, time
import bpy
wall, cpu = time.perf_counter(), time.process_time()
what = "loading the preferences"
if bpy.app.version[:2] != (4, 2):
    bpy.ops.wm.read_userpref()
else:  # 4.2's bpy module crashes in read_userpref: register what the preferences enable
    what = "registering the enabled"
    import addon_utils
    for module in sys.argv[1:]:
        addon_utils.enable(module, default_set=False, handle_error=None)
wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
enabled = [addon.module for addon in bpy.context.preferences.addons
           if addon.module.startswith("bl_ext.")] or [m for m in sys.argv[1:] if m in sys.modules]
print(json.dumps({"cpu": cpu, "wall": wall, "enabled": enabled, "what": what,
                  "blender": bpy.app.version_string}))
sys.stdout.flush()
os._exit(0)
"""
MODULE = "bl_ext.user_default.gait_analogy"


def build_zip(out):
    done = subprocess.run([sys.executable, str(ROOT / "tools" / "build_extension.py"),
                           "--out", str(out)], capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"the build failed:\n{done.stdout}{done.stderr}")
    return next(Path(out).glob("*-linux_x64.zip"))


def session(code, *args, user, site, cwd):
    """Run ``code`` in a session of ``user``; returns its last printed line."""
    script = Path(cwd) / "script.py"
    script.write_text(code)
    done = blender_session.run([script, *args], user=user, site=site, cwd=cwd)
    if done.returncode != 0:
        sys.exit(f"a Blender session failed (exit {done.returncode}):\n{done.stdout}{done.stderr}")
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
        modules = {"clean": [], "with the extension": [MODULE]}  # what each one enables
        session(CLEAN, user=users["clean"], site=site, cwd=tmp)
        session(INSTALL, zip_path, user=users["with the extension"], site=site, cwd=tmp)
        runs = {name: [] for name in users}
        for _ in range(args.repeat):
            for name, user in users.items():
                runs[name].append(json.loads(session(LOAD, *modules[name], user=user, site=site,
                                                     cwd=tmp)))
    print(f"Blender {runs['clean'][0]['blender']} (bpy module, Python "
          f"{sys.version.split()[0]}), {zip_path.name}, {args.repeat} runs each")
    median = {name: {clock: statistics.median(run[clock] for run in found)
                     for clock in ("cpu", "wall")} for name, found in runs.items()}
    for name, found in runs.items():
        print(f"  {found[0]['what']}, {name:<18}: CPU {median[name]['cpu']:.3f} s, wall "
              f"{median[name]['wall']:.3f} s (min {min(run['wall'] for run in found):.3f}); "
              f"enabled: {', '.join(found[-1]['enabled']) or 'no extension'}")
    added = {clock: median["with the extension"][clock] - median["clean"][clock]
             for clock in ("cpu", "wall")}
    verdict = "within" if added["cpu"] <= GOAL_S else "OVER"
    print(f"  added by the extension: CPU {added['cpu']:+.3f} s ({verdict} the goal of "
          f"{GOAL_S} s), wall {added['wall']:+.3f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
