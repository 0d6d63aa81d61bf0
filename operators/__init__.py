"""Blender operators: thin layers that gather inputs, call the core and write results."""

import bpy

from . import build_armature, export_bvh, roles, synthesize

classes = (*roles.classes, *synthesize.classes, *export_bvh.classes, *build_armature.classes)

register, unregister = bpy.utils.register_classes_factory(classes)
