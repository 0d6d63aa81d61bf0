"""Blender tests: the extension loaded into the bpy module, a factory-fresh empty scene each."""

import pytest

import batch

batch.load_extension()  # test modules import from gait_analogy_extension


@pytest.fixture
def scene():
    import bpy

    batch.empty_scene()
    return bpy.context.scene
