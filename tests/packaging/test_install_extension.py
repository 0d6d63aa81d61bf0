"""The linux-x64 zip installs into a fresh Blender user folder and works from there.

Three Blender sessions (subprocesses) share one empty temporary user folder, so the developer's
own preferences and extensions are never read or touched, and their Python sees only bpy and
numpy (as in a Blender install): scipy, ezc3d, c3d and matplotlib must come from the wheels in
the zip.
The first installs the zip and uses it (installed_extension.py install), the second runs the
installed batch.py, the third uninstalls.
"""

import json
import sys
from pathlib import Path

import pytest

from tests.conftest import SHARED
from tools import blender_session

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
CORPUS = SHARED / "c3d-corpus"
BUNDLED = ("scipy", "ezc3d", "matplotlib", "PIL")  # as imported
SITE = Path(".local", "lib", f"python{sys.version_info[0]}.{sys.version_info[1]}",
            "site-packages")  # Blender's folder for the wheels of enabled extensions

# Operators called through the installed extension, in order: bl_idname, keyword arguments
# ({samples} = the installed extension's sample captures, {corpus} = the shared C3D corpus) and
# how many datablocks of each kind the call adds. The hip dysplasia case of `make demo`.
CASE = ("labrador_healthy", "labrador_hip_dysplasia", "german_shepherd_healthy")
ARMATURE = {"objects": 1, "armatures": 1, "actions": 1}
OPERATOR_RUNS = [
    *(
        {"operator": "import_anim.bvh", "adds": ARMATURE,
         "args": {"filepath": f"{{samples}}/{stem}.bvh", "update_scene_fps": True}}
        for stem in CASE
    ),
    {"operator": "gait.synthesize", "adds": ARMATURE,
     "args": {role: [{"name": stem}] for role, stem in zip(("healthy", "affected", "target"),
                                                            CASE, strict=True)}},
]  # fmt: skip
# A real capture of the shared corpus: Eb015pi has 26 markers; one collection with an empty each.
C3D_RUN = {"operator": "gait.import_c3d", "adds": {"collections": 1, "objects": 26},
           "args": {"filepath": "{corpus}/c3d-org/Eb015pi.c3d"}}  # fmt: skip
OPERATOR_RUNS.append(C3D_RUN)


@pytest.fixture(scope="module")
def installed(built_zips, tmp_path_factory):
    """What happened, in three Blender sessions on one fresh user folder: install the
    linux-x64 zip and use it; run the installed batch.py demo; uninstall."""
    tmp = tmp_path_factory.mktemp("install")
    user = tmp / "user"
    site = blender_session.blender_like_path(tmp)

    def blender(*args):
        result = blender_session.run(args, user=user, site=site, cwd=tmp)
        assert result.returncode == 0, result.stdout + result.stderr
        return result

    assert CORPUS.is_dir(), f"the shared C3D corpus is not at {CORPUS} (../shared)"
    runs = tmp / "runs.json"
    runs.write_text(json.dumps(OPERATOR_RUNS))
    check = HERE / "installed_extension.py"
    blender(check, "install", built_zips["linux-x64"], tmp / "report.json", runs, CORPUS)
    report = json.loads((tmp / "report.json").read_text())
    batch = Path(report["package_file"]).with_name("batch.py")
    report["demo"] = blender(batch, "demo", "--out", tmp / "demo").stdout
    report["demo_files"] = sorted(path.name for path in (tmp / "demo").iterdir())
    wheels = user / "extensions" / SITE
    report["site_after_demo"] = sorted(path.name for path in wheels.iterdir())
    blender(check, "uninstall", tmp / "uninstall.json")
    report["uninstalled"] = json.loads((tmp / "uninstall.json").read_text())
    return report | {"user": str(user)}


def test_installs_and_enables_in_the_empty_user_folder(installed):
    assert installed["install"] == ["FINISHED"]
    assert installed["enabled"]
    extensions = Path(installed["user"]) / "extensions"
    assert installed["user_extensions"] == str(extensions)
    package = Path(installed["package_file"]).parent
    assert package == extensions / "user_default" / "gait_analogy"
    files = installed["installed_files"]
    assert {"__init__.py", "blender_manifest.toml", "scene/animation.py"} <= set(files)
    assert not [name for name in files if name.startswith(("tests/", "tools/"))]
    made_up = {path.name for path in (ROOT / "tools" / "made_up_dogs").glob("*.py")}
    assert "synthetic.py" in made_up and not set(made_up - {"__init__.py"}) & {
        name.rsplit("/", 1)[-1] for name in files}  # no made-up dog ships


def test_this_pythons_wheels_are_installed_and_enabling_imports_none(installed):
    assert installed["python"] == list(sys.version_info[:2])
    this_python = f"cp{sys.version_info[0]}{sys.version_info[1]}"
    tags = {name: {tag.split("-")[0] for tag in found}
            for name, found in installed["wheel_tags"].items()}
    assert {name.split("-")[0].lower() for name in tags} >= {"scipy", "ezc3d"}
    for name, pythons in tags.items():
        assert pythons <= {this_python, "py2", "py3"}, name  # no other Python's wheels
    assert tags[next(name for name in tags if name.startswith("scipy-"))] == {this_python}
    # Registering (enabling) the extension imported none of the bundled packages.
    assert installed["loaded_by_enabling"] == []


def test_bundled_wheels_are_the_ones_imported(installed):
    site = Path(installed["user"]) / "extensions" / SITE
    for name in BUNDLED:
        assert Path(installed["bundled"][name]).is_relative_to(site), name
    assert not Path(installed["numpy"]).is_relative_to(site)  # numpy stays Blender's own


def test_installed_code_keys_animation(installed):
    animation = installed["animation"]
    assert animation["written"][2] == pytest.approx(1.0)  # the spline's peak at frame 3
    assert animation["played_at_frame_3"] == pytest.approx(1.0, abs=1e-6)


def test_bundled_readers_read_real_captures(installed):
    corpus = installed["corpus"]
    assert corpus["ezc3d_points_shape"] == [4, 26, 450]  # Eb015pi: 26 markers, 450 frames
    assert corpus["mips_frames"] == 450  # Eb015sr, the same trial on a MIPS processor
    # Same trial, same first marker position, within the integer file's scale (mm).
    assert corpus["mips_first_point"] == pytest.approx(corpus["ezc3d_first_point"], abs=0.5)


def test_operators_and_panels_register_and_unregister(installed):
    assert all(installed["registered"].values()), installed["registered"]
    assert installed["disabled"]
    assert installed["registered_after_disable"] == []
    assert installed["registered_again"]


def test_installed_batch_runs_the_demo_with_the_bundled_wheels(installed):
    # A new session on the same user folder, the extension not enabled (as with
    # --factory-startup): batch.py loads it from its own folder; scipy and ezc3d come from the
    # extensions' site-packages.
    # The same B' as the in-session gait.synthesize run on the same samples.
    assert f"{installed['runs'][3]['frames']} frames" in installed["demo"]
    # The run leaves the installed extension's wheels in place for the next session.
    assert set(BUNDLED) <= set(installed["site_after_demo"])
    # The report figure and PDF are drawn by the bundled matplotlib; the preview video too.
    assert installed["demo_files"] == [
        f"german_shepherd_hip_dysplasia.{suffix}"
        for suffix in ("blend", "bvh", "json", "mp4", "pdf", "png")
    ]


def test_uninstalls_without_leftovers(installed):
    uninstalled = installed["uninstalled"]
    assert uninstalled["uninstall"] == ["FINISHED"]
    assert not uninstalled["left"]
    assert not [name for name in uninstalled["wheels_left"] if name.startswith(BUNDLED)]
    assert uninstalled["wheels_left"] == []


def test_operators_run_through_the_installed_extension(installed):
    assert [run["operator"] for run in installed["runs"]] == [
        run["operator"] for run in OPERATOR_RUNS
    ]
    for run, expected in zip(installed["runs"], OPERATOR_RUNS, strict=True):
        assert run["result"] == ["FINISHED"], run
        assert run["added"] == expected["adds"], run


def test_synthesis_from_the_bundled_samples_takes_the_condition_timing(installed):
    target, result = installed["runs"][2], installed["runs"][3]
    assert result["active"] == "german_shepherd_healthy as labrador_hip_dysplasia"
    # Hip dysplasia walks 10 % slower: B' lasts about 1.1 times as long as B.
    assert result["frames"] / target["frames"] == pytest.approx(1.10, abs=0.03)


def test_c3d_import_through_the_installed_extension(installed):
    run = installed["runs"][OPERATOR_RUNS.index(C3D_RUN)]
    assert run["operator"] == "gait.import_c3d"
    assert run["result"] == ["FINISHED"], run
    # 450 frames at 50 Hz keep their times in the scene's rate (the BVH imports set ~60 fps).
    assert run["scene_frames"] == pytest.approx(450 * run["scene_fps"] / 50, abs=2)
