"""The "Gait" tab of the 3D Viewport's sidebar: captures, the analogy, the result."""

import bpy

from ..properties import ROLE_LABELS, ROLES, SETTINGS, chosen


class VIEW3D_PT_gait_analogy(bpy.types.Panel):
    bl_label = "Gait Analogy"
    bl_idname = "VIEW3D_PT_gait_analogy"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Gait"

    def draw(self, context):
        layout = self.layout
        captures = layout.column(align=True)
        captures.label(text="Captures")
        captures.operator("gait.import_c3d", icon="IMPORT")
        captures.operator("gait.import_bvh", icon="IMPORT")
        captures.operator("gait.build_armature", icon="OUTLINER_OB_ARMATURE")
        self._draw_analogy(layout, context.scene.gait_analogy)
        result = layout.column(align=True)
        result.label(text="Result")
        result.operator("gait.clean_footskate", icon="CON_KINEMATIC")
        result.operator("gait.export_bvh", icon="EXPORT")
        result.operator("gait.compare", icon="MOD_ARRAY")
        result.operator("gait.render_preview", icon="RENDER_ANIMATION")

    @staticmethod
    def _draw_analogy(layout, settings):
        header = layout.row()
        header.label(text="Analogy  A : A' :: B : B'")
        header.operator("gait.analyse_gaits", text="", icon="FILE_REFRESH")
        for role in ROLES:
            box = layout.box()
            row = box.row()
            row.label(text=ROLE_LABELS[role])
            row.operator("gait.role_add", text="", icon="ADD").role = role
            for index, item in enumerate(getattr(settings, role)):
                row = box.row(align=True)
                row.prop(item, "armature", text="")
                remove = row.operator("gait.role_remove", text="", icon="X")
                remove.role, remove.index = role, index
                if item.gait:
                    box.label(text=item.gait)
            box.prop(settings, f"{role}_range")
        options = layout.column(align=True)
        for name in SETTINGS:
            if not name.endswith("_range"):
                options.prop(settings, name)
        row = layout.row()
        row.enabled = all(chosen(settings, role) for role in ROLES)
        row.operator("gait.synthesize", icon="ARMATURE_DATA").from_panel = True
        if not row.enabled:
            layout.label(text="Choose at least one armature for A, A' and B", icon="INFO")


classes = (VIEW3D_PT_gait_analogy,)
