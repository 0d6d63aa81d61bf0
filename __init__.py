"""Gait Analogy: synthesize abnormal dog gaits by motion analogy (A : A' :: B : B').

The extension's root only registers; the work lives in ``gait_analogy`` (the bpy-free core),
``scene`` (core data to and from Blender objects), ``operators`` and ``panels``; ``properties``
holds what the panel remembers per scene.
"""

from . import operators, panels, properties

_modules = (properties, operators, panels)


def register():
    for module in _modules:
        module.register()


def unregister():
    for module in reversed(_modules):
        module.unregister()
