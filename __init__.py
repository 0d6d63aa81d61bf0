"""Gait Analogy: synthesize abnormal dog gaits by motion analogy (A : A' :: B : B').

The extension's root only registers; the work lives in ``gait_analogy`` (the bpy-free core),
``scene`` (core data to and from Blender objects), ``operators`` and ``panels``.
"""

from . import operators, panels


def register():
    operators.register()
    panels.register()


def unregister():
    panels.unregister()
    operators.unregister()
