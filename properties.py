"""What the Gait panel remembers per scene: the chosen A, A', B armatures and the options."""

import bpy
from bpy.props import (
    BoolProperty,
    CollectionProperty,
    FloatProperty,
    IntProperty,
    IntVectorProperty,
    PointerProperty,
)

ROLES = ("healthy", "affected", "target")
ROLE_LABELS = {"healthy": "Healthy (A)", "affected": "Affected (A')", "target": "Target (B)"}


def _is_armature(_self, obj):
    return obj.type == "ARMATURE"


class GaitRoleItem(bpy.types.PropertyGroup):
    """One armature chosen for a role."""

    armature: PointerProperty(type=bpy.types.Object, poll=_is_armature)


def _range_property(label):
    return IntVectorProperty(name=label, size=2, default=(0, 0), min=0,
                             description="First and last frame; 0, 0 for the whole action")


class GaitSettings(bpy.types.PropertyGroup):
    healthy: CollectionProperty(type=GaitRoleItem)
    affected: CollectionProperty(type=GaitRoleItem)
    target: CollectionProperty(type=GaitRoleItem)
    healthy_index: IntProperty()
    affected_index: IntProperty()
    target_index: IntProperty()
    healthy_range: _range_property("A Frames")
    affected_range: _range_property("A' Frames")
    target_range: _range_property("B Frames")
    standard_healthy: BoolProperty(name="Standard of Healthy",
                                   description="Average several healthy motions into one")
    standard_affected: BoolProperty(name="Standard of Affected",
                                    description="Average several affected motions into one")
    wa: FloatProperty(name="Smoothness of a", default=2e6, min=0.0)
    wb: FloatProperty(name="Smoothness of b", default=2.0, min=0.0)


def chosen(settings, role):
    """Names of the armatures chosen for ``role`` that still exist."""
    return [item.armature.name for item in getattr(settings, role) if item.armature is not None]


classes = (GaitRoleItem, GaitSettings)
_register_classes, _unregister_classes = bpy.utils.register_classes_factory(classes)


def register():
    _register_classes()
    bpy.types.Scene.gait_analogy = PointerProperty(type=GaitSettings)


def unregister():
    del bpy.types.Scene.gait_analogy
    _unregister_classes()
