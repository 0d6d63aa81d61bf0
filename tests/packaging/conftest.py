"""Fixtures of the packaging tests: the build tool and the zips it builds."""

import importlib.util
import os
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def build_tool():
    """``tools/build_extension.py`` as a module."""
    spec = importlib.util.spec_from_file_location(
        "build_extension", ROOT / "tools" / "build_extension.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="session")
def manifest():
    return tomllib.loads((ROOT / "blender_manifest.toml").read_text())


@pytest.fixture(scope="session")
def built_zips(tmp_path_factory, manifest):
    """``{platform: zip path}`` made by the build tool as ``make package`` runs it.

    The build runs with ``$GAIT_BUILD_PYTHON`` if set (``make test`` sets it to the 5.0 venv's
    Python for the 4.2, 4.5 and 5.3 runs, so every Blender installs the very zips that ``make
    package`` ships), else with this Python.
    """
    out = tmp_path_factory.mktemp("build")
    python = os.environ.get("GAIT_BUILD_PYTHON", sys.executable)
    result = subprocess.run(
        [python, str(ROOT / "tools" / "build_extension.py"), "--out", str(out)],
        capture_output=True,
        text=True,
    )
    assert result.returncode == 0, result.stdout + result.stderr
    stem = f"{manifest['id']}-{manifest['version']}"
    return {
        platform: out / f"{stem}-{platform.replace('-', '_')}.zip"
        for platform in manifest["platforms"]
    }
