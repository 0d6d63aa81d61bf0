"""From the appendix-B markers to the 23-joint canine skeleton and its joint-angle motion.

Pipeline (:func:`rebuild`): protocol markers -> 12 Hz low-pass -> short gaps filled ->
measurements (capture, JSON, or estimated) -> joint centres (``joint_centres``) -> the frames
where every joint has a position -> bone lengths as medians over those frames -> a
``skeleton.canine`` of those lengths, whose world-aligned rest pose (limbs straight down,
spine along +X) defines zero rotation -> segment frames -> the whole skeleton fitted to all
markers at once (``kinematic_fit``) -> per-joint Euler angles (the skeleton's order,
continuous) and the root's (pelvis, mid-hip) translation.

The rebuilt Motion has exactly the DOFs of ``Skeleton.dof_names()`` (72: 3 root translations
and 3 rotations for each of the 23 joints), so it compares degree for degree with the
synthetic dogs' motions.
"""

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from .. import skeleton as sk
from ..errors import GaitAnalogyError
from ..motion import Motion
from ..runs import runs
from . import c3d_file, kinematic_fit
from . import gaps as gp
from . import joint_centres as jc
from . import protocol as mk

MAX_GAP_S = 0.1  # s; a spline through a longer gap of a swinging limb errs by degrees
CUTOFF_HZ = 12.0
MIN_FRAMES = 10
MIN_THIGH_M, MAX_THIGH_M = 0.03, 1.0  # trochanter to stifle, from a toy breed to a giant
# Proportions fields and the joint (offset from its parent) or end site that measures them.
_OFFSET_FIELDS = {"lumbar": "thorax", "thorax": "neck", "neck": "head", "femur": "shin",
                  "tibia": "hock", "metatarsus": "rear_paw", "scapula": "upper_arm",
                  "humerus": "forearm", "radius": "metacarpus", "metacarpus": "front_paw"}
_END_FIELDS = {"rear_paw": "rear_paw", "front_paw": "front_paw"}


@dataclass(frozen=True)
class Reconstruction:
    """A rebuilt capture.

    ``skeleton`` (offsets: median bone vectors in each parent's rest frame, m), ``motion``
    (DOFs of ``skeleton.dof_names()``), ``centres`` {joint or "<joint>.end": (frames, 3) m}
    over the kept frames, ``first`` the index of the first kept frame in the capture,
    ``measurements`` (mm) used, ``warnings`` sentences for the user.
    """

    skeleton: sk.Skeleton
    motion: Motion
    centres: dict
    first: int
    measurements: dict
    warnings: tuple


def rebuild(labels, positions: np.ndarray, rate: float, *, measurements=None,
            capture_path=None, source: str = "the capture", max_gap_s: float = MAX_GAP_S,
            cutoff_hz: float = CUTOFF_HZ, first_frame: int = 0) -> Reconstruction:
    """Rebuild the skeleton and motion from a capture's markers.

    Parameters
    ----------
    labels : (markers,) marker names; the protocol's are found in any case, with or
        without a subject prefix ("Rex:L_GRTRO").
    positions : (frames, markers, 3) metres, Z up, NaN where a marker is not seen.
    rate : frames per second.
    measurements : measurements (mm) found in the capture's parameters, if any.
    capture_path : the capture's file, to find ``<name>.json`` beside it.
    source : how messages name the capture (its file name).
    max_gap_s : gaps up to this long (s) are filled by a cubic spline.
    cutoff_hz : low-pass cutoff of the marker trajectories (Hz).
    first_frame : the number messages give the first frame (the capture's or the scene's).

    Raises
    ------
    GaitAnalogyError
        The capture lacks the protocol's markers, or no stretch of ``MIN_FRAMES`` frames has
        every joint; the message names what is missing.
    """
    positions = np.asarray(positions, dtype=np.float64)
    if positions.ndim != 3 or positions.shape[2] != 3 or positions.shape[1] != len(labels):
        raise GaitAnalogyError(f"{source}: marker positions must be (frames, {len(labels)}, "
                               f"3); got {positions.shape}")
    if not (np.isfinite(rate) and rate > 0):
        raise GaitAnalogyError(f"{source}: the frame rate must be positive; got {rate}")
    if positions.shape[0] < MIN_FRAMES:
        raise GaitAnalogyError(f"{source}: holds {positions.shape[0]} frames; the skeleton "
                               f"needs at least {MIN_FRAMES}")
    raw = mk.markers_by_name(labels, positions)
    warnings = []
    at_origin = {}
    for name, points in raw.items():
        zero = np.all(points == 0.0, axis=1)
        if zero.any():  # how many writers store a marker that is not seen
            raw[name] = np.where(zero[:, None], np.nan, points)
            at_origin[name] = int(zero.sum())
    if at_origin:
        warnings.append("positions exactly at the origin taken as not seen: " + ", ".join(
            f"{name} ({count} frames)" for name, count in sorted(at_origin.items())))
    jc.check_protocol(raw, labels, source)
    never = sorted(name for name, points in raw.items() if not np.isfinite(points).any())
    if never:
        warnings.append(f"markers never seen, left out: {', '.join(never)}")
        raw = {name: points for name, points in raw.items() if name not in never}
    _check_size(raw, source)
    smooth = {name: gp.lowpass(points, rate, cutoff_hz) for name, points in raw.items()}
    markers, done, left = gp.fill_gaps(smooth, max(1, int(round(max_gap_s * rate))))
    if done:
        warnings.append(_describe_gaps("filled short gaps by cubic spline", done, rate))
    values, notes = mk.resolve_measurements(markers, measurements or {}, capture_path)
    warnings += notes
    centres = jc.joint_centres(markers, values)
    first, stop = _complete_stretch(centres, left, rate, source, warnings, first_frame)
    centres = {name: c[first:stop] for name, c in centres.items()}
    markers = {name: m[first:stop] for name, m in markers.items()}
    radius = values["marker_diameter"] / 2000.0
    canonical = sk.canine(_proportions(centres, markers, radius))
    rotations = _frames(centres, markers, canonical, radius)
    # Second pass: medial axes from the fitted frames, then the frames again.
    centres = jc.joint_centres(markers, values, rotations)
    rotations = _frames(centres, markers, canonical, radius)
    skeleton = _measured_skeleton(canonical, centres, rotations)
    rotations, root = kinematic_fit.fit_pose(skeleton, rotations, centres[skeleton.root],
                                             markers, mk.segment_of())
    motion = _motion(skeleton, root, rotations, rate)
    return Reconstruction(skeleton, motion, centres, first, values, tuple(warnings))


def _frames(centres, markers, canonical, radius):
    """Segment rotations: from the markers (:func:`joint_centres.segment_axes`), fitted to
    each segment's points, each limb segment's twist set by its hinge."""
    rotations = jc.refine_frames(jc.segment_axes(centres, markers, canonical, radius),
                                 centres, markers)
    return jc.hinge_twist(rotations, centres, canonical)


def _check_size(markers, source):
    """Raise if the thigh (trochanter to lateral epicondyle) is not dog-sized in metres."""
    spans = np.concatenate([np.linalg.norm(markers[f"{s}_GRTRO"] - markers[f"{s}_LEPIF"], axis=1)
                            for s in mk.SIDES])
    spans = spans[np.isfinite(spans)]
    thigh = float(np.median(spans)) if len(spans) else None
    if thigh is not None and not MIN_THIGH_M <= thigh <= MAX_THIGH_M:
        raise GaitAnalogyError(
            f"{source}: the markers L_GRTRO and L_LEPIF are {thigh:.4g} apart, a thigh of a dog "
            f"is {MIN_THIGH_M}-{MAX_THIGH_M} m: give the markers in metres (Z up)"
        )


def _describe_gaps(what, gaps, rate):
    per_marker = {}
    for gap in gaps:
        per_marker.setdefault(gap.marker, []).append(gap.length)
    parts = [f"{name} ({len(lengths)} gap{'s' if len(lengths) > 1 else ''}, longest "
             f"{max(lengths)} frames = {max(lengths) / rate:.2f} s)"
             for name, lengths in sorted(per_marker.items())]
    return f"{what}: " + ", ".join(parts)


def _complete_stretch(centres, left, rate, source, warnings, number):
    """The longest run of frames where every joint has a position: (start, stop)."""
    frames = len(next(iter(centres.values())))
    missing = {name: ~np.isfinite(c).all(axis=1) for name, c in centres.items()}
    incomplete = np.any(list(missing.values()), axis=0)
    if not incomplete.any():
        return 0, frames
    complete_runs = runs(~incomplete)
    for name, gone in sorted(missing.items()):
        if gone.any():
            spans = runs(gone)
            where = ", ".join(f"{number + a}-{number + b - 1}" for a, b in spans[:4])
            culprits = sorted({g.marker for g in left
                               if any(g.start < b and a < g.start + g.length
                                      for a, b in spans)})
            warnings.append(f"joint {name} has no position on {int(gone.sum())} frames "
                            f"({gone.sum() / rate:.2f} s; frames {where}): markers "
                            f"{', '.join(culprits) or 'unknown'} are missing there")
    if not complete_runs or max(b - a for a, b in complete_runs) < MIN_FRAMES:
        absent = sorted(name for name, gone in missing.items() if gone.mean() > 0.5)
        raise GaitAnalogyError(
            f"{source}: no {MIN_FRAMES} consecutive frames have every joint of the skeleton; "
            f"missing most of the time: {', '.join(absent) or 'several joints in turn'}"
        )
    start, stop = max(complete_runs, key=lambda run: run[1] - run[0])
    warnings.append(f"kept frames {number + start}-{number + stop - 1} of "
                    f"{number}-{number + frames - 1}, the longest stretch where every joint "
                    f"has a position")
    return start, stop


def _median_length(centres, joint, parent):
    return float(np.median(np.linalg.norm(centres[joint] - centres[parent], axis=1)))


def _proportions(centres, markers, radius) -> sk.Proportions:
    """The Proportions whose ``canine`` skeleton has the capture's median bone lengths
    (left and right averaged), found by fixed-point iteration on canine()'s offsets."""
    reference = sk.canine()
    wanted = {}
    for field_name, joint in {**_OFFSET_FIELDS, **_END_FIELDS}.items():
        sided = [f"{joint}_{s}" for s in mk.SIDES] if f"{joint}_L" in reference.joints \
            else [joint]
        lengths = []
        for name in sided:
            if field_name in _END_FIELDS:
                lengths.append(_median_length(centres, f"{name}.end", name))
            else:
                parent = reference.joints[reference.parents[reference.index(name)]]
                lengths.append(_median_length(centres, name, parent))
        wanted[field_name] = float(np.mean(lengths))
    values = {
        "hip_width": _median_length(centres, "thigh_L", "thigh_R") / 2,
        "shoulder_width": _median_length(centres, "scapula_L", "scapula_R") / 2,
        "head": jc.head_frame(markers, radius)[2],
        **wanted,
    }
    for _ in range(8):
        skeleton = sk.canine(sk.Proportions(**values))
        for field_name, joint in _OFFSET_FIELDS.items():
            name = f"{joint}_L" if f"{joint}_L" in skeleton.joints else joint
            have = np.linalg.norm(skeleton.offsets[skeleton.index(name)])
            values[field_name] *= wanted[field_name] / have
        for field_name, joint in _END_FIELDS.items():
            have = np.linalg.norm(skeleton.end_sites[f"{joint}_L"])
            values[field_name] *= wanted[field_name] / have
    return sk.Proportions(**values)


def _local(rotation, vector):
    """Vectors (frames, 3) in the frames ``rotation`` (frames, 3, 3): R^T v."""
    return np.einsum("fji,fj->fi", rotation, vector)


def _measured_skeleton(canonical, centres, rotations) -> sk.Skeleton:
    """``canonical``'s topology with each bone the median of its vector in the parent's
    segment frame over the trial, and each end site likewise."""
    offsets = np.zeros_like(canonical.offsets)
    for j, joint in enumerate(canonical.joints):
        parent = canonical.parents[j]
        if parent >= 0:
            name = canonical.joints[parent]
            offsets[j] = np.median(_local(rotations[name], centres[joint] - centres[name]),
                                   axis=0)
    end_sites = {
        joint: np.median(_local(rotations[joint], centres[f"{joint}.end"] - centres[joint]),
                         axis=0)
        for joint in canonical.end_sites
    }
    return sk.Skeleton(canonical.joints, canonical.parents, offsets, end_sites)


def _motion(skeleton, root, rotations, rate) -> Motion:
    """The Motion of ``skeleton`` with the root at ``root`` (frames, 3) m and the segments'
    world ``rotations`` ({joint: (frames, 3, 3)})."""
    columns = [root]
    for j, joint in enumerate(skeleton.joints):
        parent = skeleton.parents[j]
        local = rotations[joint]
        if parent >= 0:
            local = np.einsum("fji,fjk->fik", rotations[skeleton.joints[parent]], local)
        columns.append(sk.euler_from_rotations(Rotation.from_matrix(local)))
    return Motion(np.concatenate(columns, axis=1), skeleton.dof_names(), fps=float(rate),
                  root=skeleton.root, joint_parents=skeleton.joint_parents(),
                  size=skeleton.reach())


def read_markers(path) -> tuple:
    """Labels, positions (frames, markers, 3) m Z-up with NaN gaps, rate (Hz), measurements
    (mm, from the capture's parameters) and the reader's warnings, from a C3D file.

    Read by :func:`gait_analogy.capture.c3d_file.read_c3d` (in a child process, so a corrupted
    file cannot take the host down); positions are turned Z-up when POINT:Y_SCREEN says another axis
    points up.
    """
    capture = c3d_file.read_c3d(path)
    positions = capture.positions.astype(np.float64)  # the analysis works in float64
    if capture.up_axis not in (None, "+Z"):
        positions = positions @ c3d_file.up_axis_rotation(capture.up_axis).T
    return (list(capture.labels), positions, capture.rate, dict(capture.measurements),
            tuple(capture.warnings))


def motion_from_c3d(path, **options) -> tuple:
    """Skeleton, Motion and warnings from a canine C3D capture, for batch use.

    ``path`` is a C3D file with the appendix-B markers (any subject prefix, any case; gaps
    allowed); measurements come from its PROCESSING / SUBJECT parameters, else from the
    JSON file beside it (``walk.c3d`` -> ``walk.json``, keys in mm), else they are estimated
    with a warning. ``options`` go to :func:`rebuild` (``max_gap_s``, ``cutoff_hz``).

    Returns ``(skeleton, motion, warnings)``: a ``skeleton.canine``-topology Skeleton with
    the dog's median bone lengths, a Motion with its ``dof_names()`` at the capture's rate
    (over the longest stretch where every joint is seen), and a tuple of sentences.

    Raises GaitAnalogyError naming the file when it cannot be read, lacks the protocol's
    markers, or has no stretch where every joint is seen.
    """
    labels, positions, rate, measurements, notes = read_markers(path)
    result = rebuild(labels, positions, rate, measurements=measurements, capture_path=path,
                     source=str(path), **options)
    return result.skeleton, result.motion, notes + result.warnings
