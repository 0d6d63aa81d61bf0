"""Test setup: the project root on sys.path, so the core imports as ``gait_analogy``; the
shared data (``../shared``) that some tests need, which they fail without, never skip."""

import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))
SHARED = ROOT.parent / "shared"


def shared_path(*parts) -> Path:
    """A path under ``../shared``; the calling test fails, with the path, when it is missing."""
    path = SHARED.joinpath(*parts)
    if not path.exists():
        pytest.fail(f"the shared data is missing: {path} (this test needs ../shared beside the "
                    "project; see the README)", pytrace=False)
    return path


def pytest_configure(config):
    config.addinivalue_line("markers", "shared_data(*parts): the test needs ../shared/<parts> "
                            "and fails when it is missing")


def pytest_runtest_setup(item):
    for mark in item.iter_markers("shared_data"):
        shared_path(*mark.args)
