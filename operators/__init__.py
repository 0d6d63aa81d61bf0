"""Blender operators: thin layers that gather inputs, call the core and write results."""

import bpy

from . import synthesize

classes = (*synthesize.classes,)

register, unregister = bpy.utils.register_classes_factory(classes)
