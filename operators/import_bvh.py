"""``gait.import_bvh``: BVH captures through Blender's importer, in metres whatever their unit."""

from pathlib import Path

import bpy
from bpy.props import CollectionProperty, EnumProperty, StringProperty
from bpy_extras.io_utils import ImportHelper

from ..gait_analogy import GaitAnalogyError
from ..gait_analogy.units import UNIT_NAMES
from .guard import all_or_nothing

UNITS = (
    ("auto", "From Size", "Metres, unless the skeleton is implausible for a dog in metres: "
     "then centimetres or millimetres, with a note"),
    *((key, name.title(), f"The file's lengths are in {name}") for key, name in
      UNIT_NAMES.items()),
)


class GAIT_OT_import_bvh(bpy.types.Operator, ImportHelper):
    """Import BVH motion captures as armatures in metres, whatever the file's unit"""

    bl_idname = "gait.import_bvh"
    bl_label = "Import BVH Capture"
    bl_options = {"REGISTER", "UNDO"}

    filename_ext = ".bvh"
    filter_glob: StringProperty(default="*.bvh", options={"HIDDEN"})
    files: CollectionProperty(type=bpy.types.OperatorFileListElement,
                              options={"HIDDEN", "SKIP_SAVE"})
    directory: StringProperty(subtype="DIR_PATH", options={"HIDDEN", "SKIP_SAVE"})
    unit: EnumProperty(name="Unit", items=UNITS, default="auto",
                       description="The unit of the file's lengths (BVH files do not say)")

    @all_or_nothing
    def execute(self, context):
        from ..scene import files

        folder = Path(self.directory) if self.directory else Path(self.filepath).parent
        paths = [folder / f.name for f in self.files if f.name] or [Path(self.filepath)]
        made = []
        try:
            for path in paths:
                made.append(files.import_bvh(context, path, unit=self.unit,
                                             report=lambda note: self.report({"INFO"}, note)))
        except GaitAnalogyError as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        self.report({"INFO"}, "Imported " + ", ".join(obj.name for obj in made))
        return {"FINISHED"}


classes = (GAIT_OT_import_bvh,)
