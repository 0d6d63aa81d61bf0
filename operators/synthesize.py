"""The synthesis operator: B' armatures from healthy (A), affected (A') and target (B) armatures.

Run from the Gait panel (``from_panel``) it reads the armatures and every setting from the
scene's :class:`properties.GaitSettings`; a script or batch.py passes them as the operator's
properties instead, declared from the same definitions, with each role's armatures as a
collection of names (``healthy=[{"name": "Dog, left"}]``).

The work is :func:`scene.synthesis.synthesize`, imported when the operator runs (it brings
scipy), so that registering the extension imports none of it.
"""

import bpy
from bpy.props import BoolProperty, CollectionProperty

from ..properties import (
    ROLE_LABELS,
    ROLES,
    SETTINGS,
    GaitArmatureName,
    chosen,
    with_synthesis_settings,
)
from .guard import all_or_nothing


def _names_property(role):
    return CollectionProperty(type=GaitArmatureName, name=ROLE_LABELS[role],
                              description="Armatures, one name each (not used from the panel)")


@with_synthesis_settings
class GAIT_OT_synthesize(bpy.types.Operator):
    """Make B' (a new armature) from healthy A, affected A' and target B armatures"""

    bl_idname = "gait.synthesize"
    bl_label = "Synthesize Affected Gait"
    bl_options = {"REGISTER", "UNDO"}

    healthy: _names_property("healthy")
    affected: _names_property("affected")
    target: _names_property("target")
    from_panel: BoolProperty(
        name="From the Panel", options={"HIDDEN", "SKIP_SAVE"},
        description="Read the armatures and settings from the scene's Gait panel")

    def draw(self, context):
        if self.from_panel:
            self.layout.label(text="Settings in the Gait panel")
            return
        for name in SETTINGS:
            self.layout.prop(self, name)

    @all_or_nothing
    def execute(self, context):
        from ..gait_analogy.analogy.fit import Weights
        from ..scene import blas_threads, synthesis

        if self.from_panel:
            settings = context.scene.gait_analogy
            names = {role: chosen(settings, role) for role in ROLES}
        else:
            settings = self
            names = {role: [item.name for item in getattr(self, role)] for role in ROLES}
        notes = []
        window = context.window_manager
        window.progress_begin(0, 1)
        try:
            with blas_threads.one_thread():  # see scene/blas_threads.py
                results = synthesis.synthesize(
                    context, names,
                    ranges={role: tuple(getattr(settings, f"{role}_range")) for role in ROLES},
                    standards={"healthy": settings.standard_healthy,
                               "affected": settings.standard_affected},
                    weights=Weights(settings.wa, settings.wb), max_slope=settings.max_slope,
                    paws=settings.paws, report=notes.append,
                    progress=lambda done, total: window.progress_update(done / total))
        finally:
            window.progress_end()
        for note in dict.fromkeys(notes):
            self.report({"INFO"}, note)
        for obj in context.view_layer.objects:
            obj.select_set(obj in results)
        context.view_layer.objects.active = results[-1]
        self.report({"INFO"}, "Made " + ", ".join(obj.name for obj in results))
        return {"FINISHED"}


classes = (GAIT_OT_synthesize,)
