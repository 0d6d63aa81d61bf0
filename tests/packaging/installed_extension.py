"""Install the extension zip into this Blender and use it; writes what happened as JSON.

    python -S installed_extension.py install ZIP REPORT.json RUNS.json [CORPUS]
    python -S installed_extension.py uninstall REPORT.json

Run by test_install_extension.py in a subprocess whose Blender user folders are empty
temporary ones and whose Python sees only bpy and numpy, as in a Blender install: scipy,
ezc3d and matplotlib can come only from the wheels inside the zip. RUNS.json lists the
operators to call through the installed extension: ``[{"operator": "gait.x", "args": {...},
"adds": {"objects": 1}}]``; in a string argument ``{corpus}`` becomes the CORPUS folder and
``{samples}`` the installed extension's sample captures.
"""

import importlib
import json
import sys
from pathlib import Path

import bpy

REPO = "user_default"
MODULE = f"bl_ext.{REPO}.gait_analogy"
BUNDLED = ("scipy", "ezc3d", "matplotlib", "PIL")  # as imported
# Where Blender keeps the wheels of enabled extensions, for this Python.
SITE = Path(".local", "lib", f"python{sys.version_info[0]}.{sys.version_info[1]}",
            "site-packages")


def loaded(names):
    """Which of the top-level packages ``names`` this process has imported."""
    return sorted(name for name in names if name in sys.modules)


def run_operator(idname, args):
    """Call ``bpy.ops.<idname>(**args)``; returns its result set as a sorted list or the error."""
    category, name = idname.split(".")
    try:
        return sorted(getattr(getattr(bpy.ops, category), name)(**args))
    except (RuntimeError, TypeError, AttributeError) as error:
        return [f"error: {error}"]


def read_corpus(corpus):
    """Read real captures with the bundled ezc3d and the installed extension's own reader:
    marker counts, frames and a sample point (mm)."""
    import ezc3d

    integer_trial = ezc3d.c3d(str(corpus / "c3d-org" / "Eb015pi.c3d"))
    points = integer_trial["data"]["points"]  # (4, markers, frames), mm
    reader = importlib.import_module(f"{MODULE}.gait_analogy.capture.c3d_file")
    mips = reader.read_c3d(corpus / "c3d-org" / "Eb015sr.c3d")  # MIPS: ezc3d refuses it
    return {
        "ezc3d_points_shape": list(points.shape),
        "ezc3d_first_point": points[:3, 0, 0].tolist(),
        "mips_frames": int(mips.positions.shape[0]),
        "mips_first_point": (mips.positions[0, 0] * 1000.0).tolist(),
    }


def write_and_play(package):
    """Key a curve through the installed ``scene.animation`` and read it back at frame 3."""
    animation = importlib.import_module(f"{package.__name__}.scene.animation")
    import numpy as np
    import scipy.interpolate

    obj = bpy.data.objects.new("InstallCheck", None)
    bpy.context.scene.collection.objects.link(obj)
    action = animation.new_action(obj, "InstallCheck")
    frames = np.arange(1.0, 6.0)
    values = scipy.interpolate.CubicSpline([1.0, 3.0, 5.0], [0.0, 1.0, 0.0])(frames)
    animation.write_curve(action, obj, "location", 0, frames, values)
    bpy.context.scene.frame_set(3)
    played = obj.location.x
    bpy.data.objects.remove(obj)
    bpy.data.actions.remove(action)
    return {"written": values.tolist(), "played_at_frame_3": played}


def active_animation():
    """The active object's name and the frames of its action (0 if none); the scene's frame
    count and rate."""
    obj = bpy.context.view_layer.objects.active
    action = obj.animation_data.action if obj is not None and obj.animation_data else None
    start, end = action.frame_range if action is not None else (1, 0)
    scene = bpy.context.scene
    return {
        "active": obj.name if obj is not None else None,
        "frames": round(end - start) + 1,
        "scene_frames": scene.frame_end - scene.frame_start + 1,
        "scene_fps": scene.render.fps / scene.render.fps_base,
    }


def install(zip_path, report_path, runs_path, corpus=None):
    """Install and enable the zip, use it, disable it and enable it again."""
    report = {
        "blender": list(bpy.app.version),
        "python": list(sys.version_info[:2]),
        "user_extensions": bpy.utils.user_resource("EXTENSIONS"),
    }
    report["install"] = sorted(
        bpy.ops.extensions.package_install_files(
            filepath=zip_path, repo=REPO, enable_on_install=True
        )
    )
    report["enabled"] = MODULE in {addon.module for addon in bpy.context.preferences.addons}
    report["loaded_by_enabling"] = loaded(BUNDLED)
    site = Path(bpy.utils.user_resource("EXTENSIONS")) / SITE
    report["wheel_tags"] = {
        path.name: [line.split(":", 1)[1].strip() for line in
                    (path / "WHEEL").read_text().splitlines() if line.startswith("Tag:")]
        for path in sorted(site.glob("*.dist-info"))
    }
    package = sys.modules[MODULE]
    report["package_file"] = package.__file__
    root = Path(package.__file__).parent
    report["installed_files"] = sorted(
        path.relative_to(root).as_posix()
        for path in root.rglob("*")
        if path.is_file() and "__pycache__" not in path.parts
    )
    report["bundled"] = {name: importlib.import_module(name).__file__ for name in BUNDLED}
    report["numpy"] = importlib.import_module("numpy").__file__
    if corpus is not None:
        report["corpus"] = read_corpus(Path(corpus))
    report["animation"] = write_and_play(package)

    classes = [
        *importlib.import_module(f"{MODULE}.operators").classes,
        *importlib.import_module(f"{MODULE}.panels").classes,
    ]
    report["registered"] = {cls.__name__: cls.is_registered for cls in classes}
    report["runs"] = []
    folders = {"corpus": corpus, "samples": root / "samples"}
    for run in json.loads(Path(runs_path).read_text()):
        args = {
            key: value.format(**folders) if isinstance(value, str) else value
            for key, value in run["args"].items()
        }
        before = {kind: len(getattr(bpy.data, kind)) for kind in run["adds"]}
        result = run_operator(run["operator"], args)
        added = {kind: len(getattr(bpy.data, kind)) - count for kind, count in before.items()}
        report["runs"].append({"operator": run["operator"], "result": result, "added": added})
        report["runs"][-1].update(active_animation())

    bpy.ops.preferences.addon_disable(module=MODULE)
    report["disabled"] = MODULE not in {addon.module for addon in bpy.context.preferences.addons}
    report["registered_after_disable"] = [cls.__name__ for cls in classes if cls.is_registered]
    # Enabled again, as a user leaves it: Blender keeps the wheels of enabled extensions only.
    bpy.ops.preferences.addon_enable(module=MODULE)
    report["registered_again"] = all(cls.is_registered for cls in classes)
    Path(report_path).write_text(json.dumps(report, indent=1))
    # The installed batch.py knows how this session can end without the bpy 4.2 exit crash.
    importlib.import_module(f"{MODULE}.batch").skip_crashing_exit(0)


def uninstall(report_path):
    """Uninstall the extension installed by :func:`install` in an earlier process."""
    extensions = Path(bpy.utils.user_resource("EXTENSIONS"))
    root = extensions / REPO / "gait_analogy"
    result = bpy.ops.extensions.package_uninstall(
        repo_directory=str(root.parent), repo_index=-1, pkg_id="gait_analogy"
    )
    site = extensions / SITE
    report = {
        "uninstall": sorted(result),
        "left": root.exists(),
        "wheels_left": sorted(path.name for path in site.glob("*")) if site.exists() else [],
    }
    Path(report_path).write_text(json.dumps(report, indent=1))


if __name__ == "__main__":
    {"install": install, "uninstall": uninstall}[sys.argv[1]](*sys.argv[2:])
