"""The synthesis settings, declared once, and what the Gait panel remembers per scene.

:func:`synthesis_settings` gives every setting of ``gait.synthesize`` (frame ranges,
standards, smoothness, slope limit, paws) with its one name, default, limits and description;
the panel's :class:`GaitSettings` and the operator both declare them from it.
"""

import bpy
from bpy.props import (
    BoolProperty,
    CollectionProperty,
    FloatProperty,
    IntProperty,
    IntVectorProperty,
    PointerProperty,
    StringProperty,
)

ROLES = ("healthy", "affected", "target")
ROLE_LABELS = {"healthy": "Healthy (A)", "affected": "Affected (A')", "target": "Target (B)"}


def _is_armature(_self, obj):
    return obj.type == "ARMATURE"


def _range_property(label):
    return IntVectorProperty(name=label, size=2, default=(0, 0), min=0,
                             description="First and last frame; 0, 0 for the whole action")


def synthesis_settings():
    """Fresh ``bpy.props`` definitions of the synthesis settings, by attribute name (one set
    per class that declares them: Blender binds each definition to one class)."""
    return {
        "healthy_range": _range_property("A Frames"),
        "affected_range": _range_property("A' Frames"),
        "target_range": _range_property("B Frames"),
        "standard_healthy": BoolProperty(name="Standard of Healthy",
                                         description="Average several healthy motions into one"),
        "standard_affected": BoolProperty(
            name="Standard of Affected", description="Average several affected motions into one"),
        "wa": FloatProperty(name="Smoothness of a", default=2e6, min=0.0,
                            description="Unit-free smoothness weight of the scale curve a(t)"),
        "wb": FloatProperty(name="Smoothness of b", default=2.0, min=0.0,
                            description="Unit-free smoothness weight of the offset curve b(t)"),
        "max_slope": IntProperty(name="Slope Limit", default=2, min=2, max=4,
                                 description="Largest local speed ratio of the time alignment"),
        "paws": paw_bones_property(),
    }


def paw_bones_property():
    """A fresh definition of the optional paw bones override (Blender binds each to one
    class)."""
    return StringProperty(name="Paw Bones", description="Optional: LH=bone,LF=bone,RH=bone,"
                          "RF=bone; by default the four chain ends that are slow when low and "
                          "fast when lifted, paired at the pelvis and the shoulders")


SETTINGS = tuple(synthesis_settings())
"""The settings' attribute names, in the order the panel shows them."""


def with_synthesis_settings(cls):
    """Class decorator: declare the synthesis settings on a PropertyGroup or Operator."""
    cls.__annotations__.update(synthesis_settings())
    return cls


class GaitRoleItem(bpy.types.PropertyGroup):
    """One armature chosen for a role."""

    armature: PointerProperty(type=bpy.types.Object, poll=_is_armature)
    gait: StringProperty(name="Gait", description="Footfall pattern and strides found")


class GaitArmatureName(bpy.types.PropertyGroup):
    """One armature named (its ``name``) for a role by a script or batch.py."""


@with_synthesis_settings
class GaitSettings(bpy.types.PropertyGroup):
    """The panel's analogy: the armatures of each role and every synthesis setting."""

    healthy: CollectionProperty(type=GaitRoleItem)
    affected: CollectionProperty(type=GaitRoleItem)
    target: CollectionProperty(type=GaitRoleItem)
    healthy_index: IntProperty()
    affected_index: IntProperty()
    target_index: IntProperty()


def chosen(settings, role):
    """Names of the armatures chosen for ``role`` that still exist."""
    return [item.armature.name for item in getattr(settings, role) if item.armature is not None]


classes = (GaitRoleItem, GaitArmatureName, GaitSettings)
_register_classes, _unregister_classes = bpy.utils.register_classes_factory(classes)


def register():
    _register_classes()
    bpy.types.Scene.gait_analogy = PointerProperty(type=GaitSettings)


def unregister():
    del bpy.types.Scene.gait_analogy
    _unregister_classes()
