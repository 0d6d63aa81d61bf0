"""Blender sessions as a user's, in subprocesses of this Python's ``bpy`` module.

Each session has its own user folders (``BLENDER_USER_*`` and ``HOME`` inside one folder, so
the developer's own preferences and extensions are never read or touched) and a Python that
sees only bpy and numpy, as in a Blender install: anything else (scipy, ezc3d, c3d,
matplotlib) can come only from the wheels of an installed extension. Used by the packaging
tests and ``benchmarks/startup.py``.
"""

import importlib.util
import os
import subprocess
import sys
from pathlib import Path


def blender_like_path(folder):
    """``folder``/site, holding only links to this Python's bpy and numpy (with numpy's own
    libraries); made if missing. Returns it."""
    site = Path(folder) / "site"
    site.mkdir(parents=True, exist_ok=True)
    for name in ("bpy", "numpy"):
        package = Path(importlib.util.find_spec(name).origin).parent
        for entry in (package, package.with_name(f"{name}.libs")):
            if entry.exists() and not (site / entry.name).exists():
                (site / entry.name).symlink_to(entry)
    return site


def session_env(user, site):
    """The environment of a session whose user folders are in ``user`` and whose Python path
    is ``site`` (see :func:`blender_like_path`)."""
    env = {key: value for key, value in os.environ.items() if not key.startswith("PYTHON")}
    env.update(HOME=str(user), PYTHONPATH=str(site))
    for kind in ("RESOURCES", "CONFIG", "SCRIPTS", "DATAFILES", "EXTENSIONS"):
        env[f"BLENDER_USER_{kind}"] = str(Path(user) / kind.lower())
    return env


def run(args, *, user, site, cwd, timeout=300):
    """Run ``python -S ARGS`` (a script and its arguments) as a session; returns the
    CompletedProcess, with its output as text."""
    return subprocess.run([sys.executable, "-S", *map(str, args)], cwd=cwd,
                          env=session_env(user, site), capture_output=True, text=True,
                          timeout=timeout)
