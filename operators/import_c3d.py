"""File > Import > Motion capture markers (.c3d), and drag and drop of .c3d files.

``gait.import_c3d`` reads each file with :func:`gait_analogy.capture.c3d_file.read_c3d`
(its own pure Python reader, and ezc3d in a child process, so a corrupted file gives an error,
never a crash) and builds one collection per file with one animated empty per marker
(:mod:`scene.marker_empties`); events become timeline markers. Warnings about a file (frames
declared and found, markers never seen, missing units) are reported, not hidden.
"""

from pathlib import Path

import bpy
from bpy.props import BoolProperty, CollectionProperty, EnumProperty, FloatProperty, StringProperty
from bpy_extras.io_utils import ImportHelper

from ..gait_analogy import GaitAnalogyError
from .guard import all_or_nothing

UP_AXES = (
    ("AUTO", "From File", "Use POINT:Y_SCREEN, the axis the capture software shows upward "
     "(Z up when the file does not say)"),
    ("+Z", "Z Up", "The file's Z axis points up"),
    ("+Y", "Y Up", "The file's Y axis points up"),
    ("+X", "X Up", "The file's X axis points up"),
    ("-Z", "-Z Up", "The file's -Z axis points up"),
    ("-Y", "-Y Up", "The file's -Y axis points up"),
    ("-X", "-X Up", "The file's -X axis points up"),
)


class GAIT_OT_import_c3d(bpy.types.Operator, ImportHelper):
    """Import the markers of C3D motion capture files as animated empties"""

    bl_idname = "gait.import_c3d"
    bl_label = "Import C3D Markers"
    bl_options = {"REGISTER", "UNDO", "PRESET"}

    filename_ext = ".c3d"
    filter_glob: StringProperty(default="*.c3d", options={"HIDDEN"})
    files: CollectionProperty(type=bpy.types.OperatorFileListElement,
                              options={"HIDDEN", "SKIP_SAVE"})
    directory: StringProperty(subtype="DIR_PATH", options={"HIDDEN", "SKIP_SAVE"})

    scale: FloatProperty(
        name="Scale", description="Scene units per metre of capture", default=1.0,
        min=1e-6, soft_min=0.001, soft_max=1000.0,
    )
    up_axis: EnumProperty(name="Up Axis", items=UP_AXES, default="AUTO",
                          description="The file's axis that becomes Blender's Z")
    frame_rate: EnumProperty(
        name="Frame Rate",
        items=(
            ("KEEP", "Keep Scene Rate", "Keep the scene's frame rate and place keys at the "
             "scene frames of the capture's times (sub-frame keys when the rates differ)"),
            ("SET", "Set Scene Rate", "Set the scene's frame rate to the capture's (the first "
             "file's when several are imported), one key per scene frame"),
        ),
        default="KEEP",
    )
    frame_start: EnumProperty(
        name="Start",
        items=(
            ("CAPTURE", "Capture Frames", "Keep the capture's own timing: capture frame n at "
             "(n - 1) / rate seconds, scene frame 1 at 0 s"),
            ("SCENE", "Scene Start", "Shift the capture so its first frame is the scene's "
             "start frame"),
        ),
        default="CAPTURE",
    )
    keys: EnumProperty(
        name="Keys",
        items=(
            ("SAMPLES", "Sampled Points", "Baked samples at each whole scene frame (16 bytes "
             "each): what playing the capture back, constraining to the markers and Build "
             "Armature need, the lightest and fastest to import; not editable as keys (Graph "
             "Editor: Channel > Samples to Keys makes keys of the channels chosen)"),
            ("CAPTURE", "Capture Frames", "A key at each capture frame where the marker is "
             "seen, at sub-frame times when the rates differ (about 72 bytes per key and axis)"),
            ("SCENE", "Scene Frames", "A key at each whole scene frame, interpolated from the "
             "capture: fewer keys when the capture's rate is above the scene's"),
        ),
        default="SAMPLES",
    )
    set_frame_range: BoolProperty(
        name="Set Frame Range", default=True,
        description="Set the scene's start and end frames to the imported capture",
    )

    @classmethod
    def poll(cls, context):
        if context.scene is None:
            cls.poll_message_set("There is no scene to import into.")
            return False
        return True

    def invoke(self, context, event):
        # dropped files come with the file path set: ask for the options only; from the menu,
        # the file browser opens
        return self.invoke_popup(context)

    def paths(self):
        if self.files and self.directory:
            return [Path(self.directory) / item.name for item in self.files if item.name]
        return [Path(self.filepath)]

    @all_or_nothing
    def execute(self, context):
        from ..gait_analogy.capture.c3d_file import read_c3d  # numpy: imported when first used
        from ..scene import marker_empties

        paths = self.paths()
        wm = context.window_manager
        captures, failures = [], []
        for path in paths:
            try:
                capture = read_c3d(path)
            except GaitAnalogyError as error:
                failures.append(str(error))
                continue
            captures.append(capture)
            for warning in capture.warnings:
                self.report({"WARNING"}, f"{path.name}: {warning}")
        if not captures:  # one bad file, or only bad files: an error, nothing changed
            self.report({"ERROR"}, " ".join(failures))
            return {"CANCELLED"}
        for failure in failures:  # the other files are imported
            self.report({"WARNING"}, f"Not imported: {failure}")
        wm.progress_begin(0, max(sum(len(c.labels) for c in captures), 1))
        try:
            marker_empties.import_captures(
                context, captures, up_axis=self.up_axis, scale=self.scale, keys=self.keys,
                set_rate=self.frame_rate == "SET", from_scene_start=self.frame_start == "SCENE",
                set_frame_range=self.set_frame_range, progress=wm.progress_update)
        finally:
            wm.progress_end()
        for capture in captures:
            self.report({"INFO"}, f"{Path(capture.source).name}: {len(capture.labels)} markers, "
                        f"{capture.frame_count} frames at {capture.rate:g} Hz, "
                        f"{len(capture.events)} events")
        return {"FINISHED"}

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        for name in ("scale", "up_axis", "frame_rate", "frame_start", "keys",
                     "set_frame_range"):
            layout.prop(self, name)


class GAIT_FH_import_c3d(bpy.types.FileHandler):
    """Drag and drop of .c3d files onto the 3D Viewport or the Outliner."""

    bl_idname = "GAIT_FH_import_c3d"
    bl_label = "C3D motion capture markers"
    bl_import_operator = GAIT_OT_import_c3d.bl_idname
    bl_file_extensions = ".c3d"

    @classmethod
    def poll_drop(cls, context):
        return context.area is not None and context.area.type in {"VIEW_3D", "OUTLINER"}


def menu_import(self, context):
    self.layout.operator(GAIT_OT_import_c3d.bl_idname, text="Motion capture markers (.c3d)")


def register_menu():
    bpy.types.TOPBAR_MT_file_import.append(menu_import)


def unregister_menu():
    bpy.types.TOPBAR_MT_file_import.remove(menu_import)


classes = (GAIT_OT_import_c3d, GAIT_FH_import_c3d)
