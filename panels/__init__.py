"""The sidebar panels of the 3D Viewport's "Gait" tab."""

import bpy

from . import gait_panel

classes = (*gait_panel.classes,)

register, unregister = bpy.utils.register_classes_factory(classes)
