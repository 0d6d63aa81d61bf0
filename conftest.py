"""pytest set-up shared by all test folders."""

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
