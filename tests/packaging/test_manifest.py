"""The manifest passes Blender's own validation, and each platform zip holds what it needs."""

import subprocess
import sys
import tomllib
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PLATFORMS = {"linux-x64", "windows-x64", "macos-arm64", "macos-x64"}
PRODUCT = ("gait_analogy", "scene", "operators", "panels")  # folders of the extension's code


def validate(build_tool, path):
    return subprocess.run(
        [sys.executable, str(build_tool.extension_cli()), "validate", str(path)],
        capture_output=True,
        text=True,
    )


def test_manifest_passes_the_extension_cli_validate(build_tool):
    result = validate(build_tool, ROOT)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "Success" in result.stdout


def test_validate_rejects_a_broken_manifest(build_tool, tmp_path):
    text = (ROOT / "blender_manifest.toml").read_text()
    (tmp_path / "blender_manifest.toml").write_text(text.replace('"4.2.0"', '"4.2"'))
    (tmp_path / "__init__.py").write_text("")
    result = validate(build_tool, tmp_path)
    assert result.returncode != 0
    assert "blender_version_min" in result.stdout + result.stderr


def test_manifest_fields(manifest):
    assert manifest["id"] == "gait_analogy"
    assert manifest["type"] == "add-on"
    assert manifest["license"] == ["SPDX:GPL-3.0-or-later"]
    assert manifest["blender_version_min"] == "4.2.0"
    assert len(manifest["permissions"]["files"]) > 10  # a reason, not just a flag
    assert set(manifest["platforms"]) == PLATFORMS
    excluded = manifest["build"]["paths_exclude_pattern"]
    for dev_path in ("/tests/", "/tools/", "/benchmarks/", "/.venv*/", "/wheels/", "/build/"):
        assert dev_path in excluded


def test_manifest_wheels_are_the_pinned_bundle_for_every_platform_and_python(
        build_tool, manifest):
    pins = build_tool.bundled_pins()
    assert {"scipy", "ezc3d", "matplotlib"} <= set(pins) == set(build_tool.BUNDLED)
    assert set(build_tool.PYTHON_VERSIONS) == {"3.11", "3.13"}  # Blender 4.2-5.0, 5.1+
    wheels = [Path(entry).name for entry in manifest["wheels"]]
    assert not [name for name in wheels if name.lower().startswith("numpy")]  # Blender's own
    for platform in PLATFORMS:
        for python in build_tool.PYTHON_VERSIONS:
            fitting = [name for name in wheels if platform in build_tool.wheel_platforms(name)
                       and python in build_tool.wheel_pythons(name)]
            assert sorted(build_tool.wheel_name_version(name) for name in fitting) == sorted(
                pins.items()
            ), (platform, python)


def test_wheel_pythons_reads_python_and_abi_tags(build_tool):
    assert build_tool.wheel_pythons("x-1-cp311-cp311-win_amd64.whl") == {"3.11"}
    assert build_tool.wheel_pythons("x-1-cp313-cp313-win_amd64.whl") == {"3.13"}
    assert build_tool.wheel_pythons("x-1-py3-none-any.whl") == {"3.11", "3.13"}
    assert build_tool.wheel_pythons("x-1-py2.py3-none-any.whl") == {"3.11", "3.13"}
    assert build_tool.wheel_pythons("x-1-cp312-abi3-win_amd64.whl") == {"3.13"}
    assert build_tool.wheel_pythons("x-1-cp310-cp310-win_amd64.whl") == set()


def test_wheel_platforms_reads_wheel_tags(build_tool):
    assert build_tool.wheel_platforms(
        "x-1-cp311-cp311-manylinux_2_17_x86_64.manylinux2014_x86_64.whl"
    ) == {"linux-x64"}
    assert build_tool.wheel_platforms("x-1-cp311-cp311-macosx_10_9_universal2.whl") == {
        "macos-arm64",
        "macos-x64",
    }
    assert build_tool.wheel_platforms("x-1-py3-none-any.whl") == PLATFORMS
    assert build_tool.wheel_platforms("x-1-cp311-cp311-win32.whl") == set()


@pytest.mark.parametrize("platform", sorted(PLATFORMS))
def test_platform_zip_holds_its_wheels_and_no_development_files(
    build_tool, manifest, built_zips, platform
):
    path = built_zips[platform]
    with zipfile.ZipFile(path) as archive:
        names = archive.namelist()
        packed = tomllib.loads(archive.read("blender_manifest.toml").decode())
    wheels = sorted(name for name in names if name.startswith("wheels/"))
    expected = sorted(
        entry.removeprefix("./")
        for entry in manifest["wheels"]
        if platform in build_tool.wheel_platforms(entry)
    )
    assert wheels == expected
    assert packed["build"]["generated"]["platforms"] == [platform]
    for needed in ("__init__.py", "operators/__init__.py", "panels/__init__.py", "batch.py"):
        assert needed in names
    assert "scene/animation.py" in names and "gait_analogy/errors.py" in names
    samples = sorted(path.relative_to(ROOT).as_posix() for path in ROOT.glob("samples/*.bvh"))
    assert samples and set(samples) <= set(names)  # the sample dogs ship with the extension
    development = [
        name
        for name in names
        if name.split("/")[0] in ("tests", "tools", "benchmarks", "conftest.py", "Makefile")
        or name.startswith(".")
        or "__pycache__" in name
    ]
    assert development == []
    product = [path.relative_to(ROOT).as_posix() for folder in PRODUCT
               for path in (ROOT / folder).rglob("*.py")]
    assert product and set(product) <= set(names)  # no pattern leaves out a module it needs
    made_up = {path.name for path in (ROOT / "tools" / "made_up_dogs").glob("*.py")}
    assert {"synthetic.py", "synthetic_markers.py"} <= made_up
    assert not [name for name in names if name.rsplit("/", 1)[-1] in made_up - {"__init__.py"}]
    result = validate(build_tool, path)
    assert result.returncode == 0, result.stdout + result.stderr


def test_build_refuses_a_manifest_out_of_step_with_the_pins_until_updated(tmp_path):
    for name in ("blender_manifest.toml", "requirements.txt", "__init__.py"):
        (tmp_path / name).write_text((ROOT / name).read_text())
    (tmp_path / "tools").mkdir()
    (tmp_path / "tools" / "build_extension.py").write_text(
        (ROOT / "tools" / "build_extension.py").read_text()
    )
    (ROOT / "wheels").mkdir(exist_ok=True)
    (tmp_path / "wheels").symlink_to(ROOT / "wheels")
    manifest = tmp_path / "blender_manifest.toml"
    text = manifest.read_text()
    dropped = next(line for line in text.splitlines() if "scipy-" in line and "win_amd64" in line)
    manifest.write_text(text.replace(dropped + "\n", ""))
    script = [sys.executable, str(tmp_path / "tools" / "build_extension.py")]

    refused = subprocess.run(script, capture_output=True, text=True)
    assert refused.returncode == 1
    assert "--update-manifest" in refused.stderr and "win_amd64" in refused.stderr

    updated = subprocess.run([*script, "--update-manifest"], capture_output=True, text=True)
    assert updated.returncode == 0, updated.stdout + updated.stderr
    assert manifest.read_text() == text
    assert len(list((tmp_path / "build").glob("gait_analogy-*.zip"))) == 4
