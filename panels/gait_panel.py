"""The "Gait" tab of the 3D Viewport's sidebar."""

import bpy

from ..properties import ROLE_LABELS, ROLES, chosen


class VIEW3D_PT_gait_analogy(bpy.types.Panel):
    bl_label = "Gait Analogy"
    bl_idname = "VIEW3D_PT_gait_analogy"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Gait"

    def draw(self, context):
        layout = self.layout
        settings = context.scene.gait_analogy
        for role in ROLES:
            box = layout.box()
            header = box.row()
            header.label(text=ROLE_LABELS[role])
            header.operator("gait.role_add", text="", icon="ADD").role = role
            for index, item in enumerate(getattr(settings, role)):
                row = box.row(align=True)
                row.prop(item, "armature", text="")
                remove = row.operator("gait.role_remove", text="", icon="X")
                remove.role, remove.index = role, index
            box.prop(settings, f"{role}_range")
        options = layout.column(align=True)
        options.prop(settings, "standard_healthy")
        options.prop(settings, "standard_affected")
        options.prop(settings, "wa")
        options.prop(settings, "wb")
        names = {role: chosen(settings, role) for role in ROLES}
        row = layout.row()
        row.enabled = all(names.values())
        op = row.operator("gait.synthesize", icon="ARMATURE_DATA")
        op.healthy, op.affected, op.target = (",".join(names[r]) for r in ROLES)
        op.healthy_range, op.affected_range, op.target_range = (
            getattr(settings, f"{r}_range") for r in ROLES
        )
        op.standard_healthy, op.standard_affected = (settings.standard_healthy,
                                                     settings.standard_affected)
        op.wa, op.wb = settings.wa, settings.wb
        if not row.enabled:
            layout.label(text="Choose at least one armature for A, A' and B", icon="INFO")
        layout.operator("gait.export_bvh", icon="EXPORT")


classes = (VIEW3D_PT_gait_analogy,)
