"""Blender operators: thin layers that gather inputs, call the core and write results."""

import bpy

from . import export_bvh, footskate, roles, synthesize

classes = (*roles.classes, *synthesize.classes, *export_bvh.classes, *footskate.classes)

register, unregister = bpy.utils.register_classes_factory(classes)
