"""The sidebar panels of the 3D Viewport's "Gait" tab."""

import bpy

classes = ()

register, unregister = bpy.utils.register_classes_factory(classes)
