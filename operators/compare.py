"""The compare layout and its video: A, A', B and B' side by side in step, and the preview
rendered to an MP4."""

from pathlib import Path

import bpy
from bpy.props import BoolProperty, IntProperty, IntVectorProperty, StringProperty

from ..gait_analogy.errors import GaitAnalogyError
from ..properties import paw_bones_property
from ..scene import keys
from ..scene.keys import INPUT_KEYS, PREVIEW_SIZE, RESULT_KEY, find_layout
from .guard import all_or_nothing


def roles_of_result(obj):
    """``{"A": obj, "A'": obj, "B": obj, "B'": obj}`` for a B' armature, the inputs it names
    that are objects of this file (a standard of several motions is none)."""
    roles = {role: bpy.data.objects.get(keys.read(obj, key, ""))
             for role, key in INPUT_KEYS.items()}
    return {role: o for role, o in roles.items() if o is not None} | {"B'": obj}


class GAIT_OT_compare(bpy.types.Operator):
    """Lay out A, A', B and the active B' side by side in step, in a new collection"""

    bl_idname = "gait.compare"
    bl_label = "Compare"
    bl_options = {"REGISTER", "UNDO"}

    bodies: BoolProperty(name="Preview Bodies", default=True,
                         description="Give each dog a simple body bound to its bones")
    motion_paths: BoolProperty(name="Paw Paths", default=False,
                               description="Draw the path of each paw tip")
    paws: paw_bones_property()

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        if obj is None or obj.type != "ARMATURE" or RESULT_KEY not in obj:
            cls.poll_message_set("Make a synthesized B' armature the active object")
            return False
        return True

    @all_or_nothing
    def execute(self, context):
        from ..gait_analogy.gait.paws import parse_paws
        from ..scene import compare

        try:
            paws = parse_paws(self.paws) if self.paws.strip() else None
            layout = compare.build_layout(context, roles_of_result(context.active_object),
                                          paws=paws, bodies=self.bodies,
                                          motion_paths=self.motion_paths)
        except GaitAnalogyError as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        self.report({"INFO"}, f"{layout.collection.name}: frames {layout.frames[0]} to "
                    f"{layout.frames[1]}")
        return {"FINISHED"}


class GAIT_OT_render_preview(bpy.types.Operator):
    """Render the compare layout from the side and from above to an MP4 video (Workbench)"""

    bl_idname = "gait.render_preview"
    bl_label = "Render Preview"
    bl_options = {"REGISTER"}

    filepath: StringProperty(subtype="FILE_PATH", default="//gait_preview.mp4")
    filter_glob: StringProperty(default="*.mp4", options={"HIDDEN"})
    size: IntVectorProperty(name="View Size", size=2, min=16, default=PREVIEW_SIZE,
                            description="Width and height of each view in pixels")
    frame_range: IntVectorProperty(name="Frames", size=2, default=(0, 0), min=0,
                                   description="First and last frame; 0, 0 for the layout's")
    batch: IntProperty(name="Report Every", default=20, min=1,
                       description="Frames between progress lines")

    @classmethod
    def poll(cls, context):
        if find_layout(context.scene) is None:
            cls.poll_message_set("Make a compare layout first (Compare)")
            return False
        return True

    def invoke(self, context, _event):
        context.window_manager.fileselect_add(self)
        return {"RUNNING_MODAL"}

    @all_or_nothing
    def execute(self, context):
        from ..scene import preview_video

        scene = context.scene
        frames = None if tuple(self.frame_range) == (0, 0) else tuple(self.frame_range)
        window = context.window_manager
        first, last = frames or (scene.frame_start, scene.frame_end)
        window.progress_begin(first, last)

        def progress(line):
            window.progress_update(scene.frame_current)
            self.report({"INFO"}, line)

        try:
            path, count, per_frame = preview_video.render_preview(
                context, find_layout(scene), Path(bpy.path.abspath(self.filepath)),
                size=tuple(self.size), frames=frames, batch=self.batch, report=progress)
        except GaitAnalogyError as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        finally:
            window.progress_end()
        self.report({"INFO"}, f"{path}: {count} frames, {per_frame:.2f} s a frame")
        return {"FINISHED"}


classes = (GAIT_OT_compare, GAIT_OT_render_preview)
