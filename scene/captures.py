"""C3D captures as armatures, and B' written back as a C3D marker file."""

from pathlib import Path

import numpy as np

from ..gait_analogy.capture.protocol import normal_label, segment_of
from ..gait_analogy.errors import GaitAnalogyError
from . import armature, files


def import_c3d_armature(context, path, *, report):
    """Rebuild the dog of a C3D capture (appendix-B markers) as an armature in ``context``'s
    scene; each warning of the reading and the rebuild goes to ``report`` (one line, the file's
    name first).

    Returns ``(obj, markers)``: ``markers`` is ``(labels, positions)``, positions (frames,
    markers, 3) in metres with NaN where a marker is not seen, frame for frame with the
    armature's action.
    """
    from ..gait_analogy.capture import (
        skeleton_from_markers,  # scipy.signal: only C3D inputs need it
    )

    path = Path(path)
    if not path.is_file():
        raise GaitAnalogyError(f"{path}: no such file")
    labels, positions, rate, measurements, notes = skeleton_from_markers.read_markers(path)
    result = skeleton_from_markers.rebuild(labels, positions, rate, measurements=measurements,
                                       capture_path=path, source=str(path))
    obj = armature.create_armature(context, context.scene.collection, path.stem, result.skeleton,
                                   result.motion)
    obj[armature.FPS_KEY] = result.motion.fps
    kept = positions[result.first : result.first + result.motion.frames]
    for warning in (*notes, *result.warnings):
        report(f"{path.name}: {warning}")
    return obj, (list(labels), kept)


def export_c3d(result_obj, path, *, target_obj, markers=None):
    """Write B' as C3D markers through ezc3d.

    With ``markers`` (the target's capture, see :func:`import_c3d_armature`) each marker is
    attached to its segment of the target and carried onto B' by forward kinematics; without,
    the markers are B''s joint positions (bone heads, and the tips of chain-ending bones).
    """
    from ..gait_analogy.capture import attached_markers, c3d_file

    start, end = armature.frame_span(result_obj)
    if markers is None:
        names, heads, tails = armature.joint_positions(result_obj, start, end)
        ends = [i for i, n in enumerate(names) if not result_obj.data.bones[n].children]
        labels = names + [f"{names[i]}_end" for i in ends]
        positions = np.concatenate([heads, tails[:, ends]], axis=1)
    else:
        labels, captured = markers
        joint_of = segment_of()
        kept = [i for i, label in enumerate(labels) if normal_label(label) in joint_of]
        bone_names, target_bones = armature.bone_matrices(
            target_obj, *armature.frame_span(target_obj))
        segment = np.array([bone_names.index(joint_of[normal_label(labels[i])]) for i in kept])
        local = attached_markers.attach(captured[:, kept], target_bones, segment)
        _, result_bones = armature.bone_matrices(result_obj, start, end)
        labels = [labels[i] for i in kept]
        positions = attached_markers.place(local, result_bones, segment)
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    c3d_file.write_c3d(path, labels, positions, armature.frame_rate(result_obj))
    return Path(path)


def import_motion_file(context, path, *, report, bvh_unit="auto"):
    """An armature from a .bvh (Blender's importer, in metres: ``bvh_unit`` as
    :func:`files.import_bvh` takes it) or .c3d (markers) file; its notes go to ``report``.

    Returns ``(obj, markers)``; markers as :func:`import_c3d_armature` gives, None for BVH.
    """
    suffix = Path(path).suffix.lower()
    if suffix == ".bvh":
        return files.import_bvh(context, path, unit=bvh_unit, report=report), None
    if suffix == ".c3d":
        return import_c3d_armature(context, path, report=report)
    raise GaitAnalogyError(f"{path}: not a motion file this reads (.bvh or .c3d)")
