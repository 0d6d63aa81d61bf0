"""Blender tests: the extension loaded into the bpy module, a factory-fresh empty scene each."""

import pytest

import batch

batch.load_extension()  # test modules import from gait_analogy_extension


@pytest.fixture
def scene():
    import bpy

    bpy.ops.wm.read_factory_settings(use_empty=True)
    batch.load_extension_state()
    return bpy.context.scene
