"""Fixtures of the packaging tests: the build tool and the zips it builds."""

import importlib.util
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
    """``{platform: zip path}`` made by the build tool exactly as ``make package`` runs it."""
    out = tmp_path_factory.mktemp("build")
    result = subprocess.run(
        [sys.executable, str(ROOT / "tools" / "build_extension.py"), "--out", str(out)],
        capture_output=True,
        text=True,
    )
    assert result.returncode == 0, result.stdout + result.stderr
    stem = f"{manifest['id']}-{manifest['version']}"
    return {
        platform: out / f"{stem}-{platform.replace('-', '_')}.zip"
        for platform in manifest["platforms"]
    }
