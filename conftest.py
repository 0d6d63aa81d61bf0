"""pytest set-up shared by all test folders."""

import atexit
import sys

import pytest


class _RootAsFolder:
    """Collect the project root as a plain folder, not as a package.

    The root is the extension itself: its ``__init__.py`` uses relative imports and only works
    when Blender (or ``batch.load_extension``) imports it as a package. Registered as a global
    plugin because a conftest's own hooks do not apply to the folder it lives in.
    """

    @staticmethod
    def pytest_collect_directory(path, parent):
        if path == parent.config.rootpath:
            return pytest.Dir.from_parent(parent, path=path)
        return None


def pytest_configure(config):
    config.pluginmanager.register(_RootAsFolder(), "gait-root-as-folder")


def pytest_sessionfinish(session, exitstatus):
    """Keep pytest's exit status where the bpy module would crash on exit (see batch.py)."""
    batch = sys.modules.get("batch")
    if batch is not None:
        atexit.register(batch.skip_crashing_exit, int(exitstatus))
