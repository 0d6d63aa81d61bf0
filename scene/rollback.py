"""Put the file back as it was before a failed operation: what it added is removed again.

An operator that fails half-way (a bad capture, an error in Blender's API) must not leave half
a result behind: no lone empty of a C3D import, no armature of a synthesis that stopped.
:class:`Snapshot` records which datablocks the file holds and the scene's timing before the
work; :meth:`Snapshot.restore` removes every datablock of those kinds made since (with what
Blender's own importers made on the way) and the timeline markers added, and sets the frame
rate and range back.
"""

import bpy

# The kinds of datablock that the extension's operators and Blender's BVH importer create.
KINDS = ("objects", "armatures", "actions", "collections", "meshes", "materials")
_TIMING = (("render", "fps"), ("render", "fps_base"), (None, "frame_start"),
           (None, "frame_end"), (None, "frame_current"))


class Snapshot:
    """The datablocks of :data:`KINDS` in the file and ``scene``'s timing, at creation."""

    def __init__(self, scene):
        self.scene = scene
        self.datablocks = {kind: set(getattr(bpy.data, kind)) for kind in KINDS}
        self.markers = {marker.as_pointer() for marker in scene.timeline_markers}
        self.timing = [getattr(self._owner(part), name) for part, name in _TIMING]

    def _owner(self, part):
        return getattr(self.scene, part) if part else self.scene

    def added(self):
        """The datablocks made since the snapshot, of the kinds it records."""
        return [block for kind in KINDS for block in getattr(bpy.data, kind)
                if block not in self.datablocks[kind]]

    def restore(self):
        """Remove what was added since the snapshot and set the scene's timing back."""
        added = self.added()
        if added:
            bpy.data.batch_remove(added)
        scene = self.scene
        for marker in [m for m in scene.timeline_markers if m.as_pointer() not in self.markers]:
            scene.timeline_markers.remove(marker)
        for (part, name), value in zip(_TIMING, self.timing, strict=True):
            if getattr(self._owner(part), name) != value:
                setattr(self._owner(part), name, value)
