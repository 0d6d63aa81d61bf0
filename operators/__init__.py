"""Blender operators: thin layers that gather inputs, call the core and write results."""

import bpy

from . import (
    build_armature,
    compare,
    export_bvh,
    footskate,
    import_bvh,
    import_c3d,
    roles,
    synthesize,
)

classes = (*roles.classes, *synthesize.classes, *export_bvh.classes, *import_c3d.classes,
           *import_bvh.classes, *build_armature.classes, *footskate.classes, *compare.classes)

_register_classes, _unregister_classes = bpy.utils.register_classes_factory(classes)


def register():
    _register_classes()
    import_c3d.register_menu()


def unregister():
    import_c3d.unregister_menu()
    _unregister_classes()
