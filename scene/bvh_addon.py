"""Blender's BVH add-on (``io_anim_bvh``), which every BVH import and export goes through.

It ships with Blender and is on by default, but a user can turn it off; then the extension
says how to turn it on again instead of failing inside Blender's operator call.
"""

import bpy

MODULE = "io_anim_bvh"
OPERATORS = {"import": "IMPORT_ANIM_OT_bvh", "export": "EXPORT_ANIM_OT_bvh"}
HOW_TO_ENABLE = (f'enable "BioVision Motion Capture (BVH) format" in Edit > Preferences > '
                 f"Add-ons (or run bpy.ops.preferences.addon_enable(module=\"{MODULE}\"))")


def disabled(direction):
    """None if Blender's BVH ``direction`` ("import" or "export") is available, else a
    sentence saying that the add-on is off and how to enable it."""
    if hasattr(bpy.types, OPERATORS[direction]):
        return None
    return f"Blender's BVH add-on ({MODULE}) is disabled: {HOW_TO_ENABLE}"
