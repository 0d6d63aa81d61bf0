"""Joint centres and segment frames of the canine skeleton from the appendix-B markers.

Every function works frame by frame on arrays of shape (frames, 3) in metres; a NaN input
frame gives a NaN output frame (never a position at the origin). :func:`joint_centres` applies
the rules below to a whole capture; :func:`segment_axes` gives, per joint of
``skeleton.canine``, the two vectors that orient its segment.

The rules, each with its source:

- Knee-style rule (Davis et al. 1991, "A gait analysis data collection and reduction
  technique", Human Movement Science 10:575-587; Vicon Plug-in Gait): a joint lies medial of
  its lateral skin marker by half the measured joint width plus the marker radius, along the
  segment's medial axis (:func:`lateral_marker_centre`). Stifle from LEPIF with the stifle
  width, hock from LMAL with the tarsus width, the metatarsophalangeal joint from L5MT and the
  rear paw width, the rear toe tip from LRDIG and the rear paw width; elbow from LEPIH with
  the elbow width, carpus from STYL with the carpus width, metacarpophalangeal joint from L5MC
  and the front toe tip from LFDIG with the front paw width.
- Hip and shoulder from the pelvic and scapular markers (:func:`paired_centres`): medial of
  the greater trochanter (GRTRO) and acromion (ACRO) markers by a fixed fraction
  (``protocol.PAIRED_CENTRE_FRACTION``, this project's assumption, the regression idea of
  Davis et al. 1991) of the distance between the left and right markers, first along the
  line between them, then, once the segment frames are known, along the thigh's and the
  scapula's lateral axes (which stays right when the limb is abducted); then held rigid in
  the pelvis's (ILI, ISCH, SCRM) or the scapula's (DSCAP, MSCAP, ACRO, CLAV) marker cluster by a
  least-squares rigid fit (Soderkvist & Wedin 1993, "Determining the movements of the skeleton
  using well-configured markers", J Biomech 26:1473-1477), which removes most skin motion.
- Spine and head joints lie one marker radius under their midline marker: lumbosacral under
  SCRM, thoracolumbar under TL, cervicothoracic under WITH (along the trunk's dorsal axis),
  atlanto-occipital under EOP (along the head's); the scapula's dorsal point one radius
  medial of DSCAP. The nose, which the protocol does not mark, sits at the skeleton's nose
  offset scaled by the measured occiput-to-eyes distance.
- Segment frames (Cappozzo et al. 1995, "Position and orientation in space of bones during
  movement: anatomical frame definition and determination", Clin Biomech 10:171-178): the
  long axis from a joint to its child (or toe tip), the second axis from a marker off that
  axis (lateral: MFEM, MTAR, MSCAP, MHUM, MRAD, MCARP; cranial: TIBCR; dorsal: DRPAW, DFPAW;
  eyes for the head); the lumbar and neck segments, which carry no such marker, take the mean
  lateral axis of their neighbours.
"""

import numpy as np

from ..errors import GaitAnalogyError
from ..skeleton import canine
from . import protocol as mk

X, Y, Z = np.eye(3)
_REFERENCE = canine()
_PARENT = {joint: _REFERENCE.joints[parent] if parent >= 0 else None
           for joint, parent in zip(_REFERENCE.joints, _REFERENCE.parents, strict=True)}


def unit(v: np.ndarray) -> np.ndarray:
    """Vectors (..., 3) scaled to length 1 (NaN where the length is 0 or NaN)."""
    length = np.linalg.norm(v, axis=-1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(length > 1e-12, v / np.where(length > 0, length, 1.0), np.nan)


def basis(v: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Orthonormal frames (..., 3, 3) with columns e1 = v, e2 = u made normal to v, e1 x e2."""
    e1 = unit(v)
    e2 = unit(u - np.sum(u * e1, axis=-1, keepdims=True) * e1)
    return np.stack([e1, e2, np.cross(e1, e2)], axis=-1)


def frame(v: np.ndarray, u: np.ndarray, v0: np.ndarray, u0: np.ndarray) -> np.ndarray:
    """World rotations (frames, 3, 3) of a segment whose vectors ``v``, ``u`` (frames, 3) are
    ``v0``, ``u0`` (3,) at rest: identity when the segment is posed as at rest."""
    return basis(v, u) @ basis(np.asarray(v0, float), np.asarray(u0, float)).T


def lateral_marker_centre(marker, lateral_axis, width_mm, radius_m):
    """Joint centre medial of a lateral marker: ``marker - (width / 2 + radius) * lateral``.

    ``marker`` (frames, 3) m; ``lateral_axis`` (frames, 3) unit vectors pointing out of the
    limb; ``width_mm`` the joint's measured width; ``radius_m`` the marker radius.
    """
    return marker - (width_mm / 2000.0 + radius_m) * lateral_axis


def paired_centres(left, right, fraction, outward=None):
    """Left and right centres medial of a pair of markers (frames, 3) by ``fraction`` of the
    distance between them (hips from GRTRO, shoulders from ACRO): along the line between the
    markers, or along ``outward`` (the left and right segments' lateral unit axes, (frames, 3)
    each), which follows the bone when the limb is abducted."""
    between = left - right
    if outward is None:
        return left - fraction * between, right + fraction * between
    distance = fraction * np.linalg.norm(between, axis=-1, keepdims=True)
    return left - distance * outward[0], right - distance * outward[1]


def rigid_attach(cluster: list, point: np.ndarray) -> np.ndarray:
    """``point`` (frames, 3) held rigid in the marker ``cluster`` (list of (frames, 3)).

    The cluster's pose in each frame is the least-squares rigid fit (Kabsch / Soderkvist &
    Wedin 1993) of its median shape to the markers seen in that frame; the point's position in
    the cluster is its median over the frames where both are seen. Every frame where 3 or more
    cluster markers are seen gets the rigid point (also where ``point`` itself is missing);
    the other frames keep ``point`` as it is.
    """
    points = np.stack(cluster, axis=1)  # (frames, k, 3)
    seen = np.isfinite(points).all(axis=2)
    usable = seen.sum(axis=1) >= 3
    both = usable & np.isfinite(point).all(axis=1)
    complete = np.flatnonzero(seen.all(axis=1))
    if both.sum() < 3 or len(complete) == 0:
        return point.copy()
    shape = points[complete[0]]
    for _ in range(3):
        rotation, origin = _fit(shape, points, seen)
        local = np.einsum("fji,fkj->fki", rotation, points - origin[:, None])
        local[~seen] = np.nan
        shape = np.nanmedian(local[usable], axis=0)
    rotation, origin = _fit(shape, points, seen)
    local_point = np.einsum("fji,fj->fi", rotation[both], point[both] - origin[both])
    fixed = np.median(local_point, axis=0)
    out = point.copy()
    out[usable] = np.einsum("fij,j->fi", rotation[usable], fixed) + origin[usable]
    return out


def _fit(shape, points, seen):
    """Per frame, rotation (frames, 3, 3) and origin (frames, 3): points ~ R shape + origin."""
    w = seen.astype(float)[..., None]
    count = np.maximum(w.sum(axis=1), 1.0)
    centre_x = np.nansum(np.where(seen[..., None], points, 0.0) * w, axis=1) / count
    centre_s = (shape[None] * w).sum(axis=1) / count
    x = np.where(seen[..., None], points - centre_x[:, None], 0.0)
    s = (shape[None] - centre_s[:, None]) * w
    h = np.einsum("fki,fkj->fij", s, x)
    u, _, vt = np.linalg.svd(h)
    d = np.sign(np.linalg.det(np.einsum("fij,fjk->fik", u, vt)))
    fix = np.tile(np.eye(3), (len(points), 1, 1))
    fix[:, 2, 2] = d
    rotation = np.einsum("fji,fjk,fkl->fil", vt, fix, np.transpose(u, (0, 2, 1)))
    origin = centre_x - np.einsum("fij,fj->fi", rotation, centre_s)
    return rotation, origin


def _lateral(v, u, role, side_sign):
    """Unit axis out of the limb (frames, 3), from the long axis ``v`` and a marker vector
    ``u`` that points laterally, cranially or dorsally from the axis."""
    b = basis(v, u)
    if role == "lateral":
        return b[..., 1]
    return side_sign * np.cross(b[..., 1], b[..., 0])


def _limb_joint(proximal, marker, orient, role, width_mm, radius, side_sign):
    """A distal joint from its lateral marker, the segment's long axis found by iterating."""
    centre = marker.copy()
    for _ in range(4):
        lateral = _lateral(centre - proximal, orient - proximal, role, side_sign)
        centre = lateral_marker_centre(marker, lateral, width_mm, radius)
    return centre


# Limb chains, proximal to distal: (joint placed, lateral marker, width key, segment marker
# that orients the proximal segment, its role).
_HIND = (("shin", "LEPIF", "stifle_width", "MFEM", "lateral"),
         ("hock", "LMAL", "tarsus_width", "TIBCR", "cranial"),
         ("rear_paw", "L5MT", "paw_width_back", "MTAR", "lateral"),
         ("rear_paw.end", "LRDIG", "paw_width_back", "DRPAW", "dorsal"))
_FORE = (("forearm", "LEPIH", "elbow_width", "MHUM", "lateral"),
         ("metacarpus", "STYL", "carpus_width", "MRAD", "lateral"),
         ("front_paw", "L5MC", "paw_width_front", "MCARP", "lateral"),
         ("front_paw.end", "LFDIG", "paw_width_front", "DFPAW", "dorsal"))
REQUIRED = ("SCRM", "TL", "WITH", "EOP", "L_EYE", "R_EYE") + tuple(
    f"{side}_{name}" for side in mk.SIDES
    for name in ("GRTRO", "DSCAP", "MSCAP", "ACRO")
    + tuple(m for chain in (_HIND, _FORE) for _, lateral, _, orient, _ in chain
            for m in (lateral, orient))
)


def check_protocol(markers: dict, labels, source: str = "the capture") -> None:
    """Raise unless the capture holds the protocol's markers (at least one frame each)."""
    if not markers:
        shown = ", ".join(str(label) for label in list(labels)[:12])
        raise GaitAnalogyError(
            f"{source} has none of the canine protocol's markers (thesis appendix B: "
            f"L_GRTRO, L_LEPIF, WITH, ...); its labels are: {shown or 'none'}"
            f"{', ...' if len(labels) > 12 else ''}"
        )
    absent = [name for name in REQUIRED
              if name not in markers or not np.isfinite(markers[name]).all(axis=1).any()]
    if absent:
        raise GaitAnalogyError(
            f"{source} lacks {len(absent)} of the canine protocol's markers needed for the "
            f"skeleton: {', '.join(absent)}"
        )


def trunk_axes(markers: dict) -> tuple:
    """Per frame, the trunk's lateral (+Y, to the left) and dorsal (+Z) unit axes (frames, 3)
    from the left-right marker pairs and the SCRM-to-WITH line."""
    lateral = unit(unit(markers["L_GRTRO"] - markers["R_GRTRO"])
                   + unit(markers["L_ACRO"] - markers["R_ACRO"]))
    forward = unit(markers["WITH"] - markers["SCRM"])
    return lateral, unit(np.cross(forward, lateral))


def head_frame(markers: dict, radius: float) -> tuple:
    """The head's world rotation (frames, 3, 3) from EOP and the eyes, the rest direction of
    the occiput-to-eyes vector (3,) and the head length (m) it implies."""
    eyes = 0.5 * (markers["L_EYE"] + markers["R_EYE"])
    to_eyes = eyes - markers["EOP"]
    distance = np.nanmedian(np.linalg.norm(to_eyes, axis=1))
    drop = mk.EYE_HEIGHT - radius
    head = np.sqrt(max(distance**2 - drop**2, (0.5 * distance) ** 2)) / mk.EYE_FORWARD
    v0 = np.array([mk.EYE_FORWARD * head, 0.0, drop])
    return frame(to_eyes, markers["L_EYE"] - markers["R_EYE"], v0, Y), v0, head


def joint_centres(markers: dict, measurements: dict, rotations=None) -> dict:
    """Joint centres {joint or "<joint>.end": (frames, 3) m} of ``skeleton.canine``'s joints
    and end sites, from the protocol's markers (m) and the measurements (mm).

    The medial axis of each limb segment comes from its long axis and orienting marker, or,
    given ``rotations`` (segment frames from an earlier pass, see :func:`refine_frames`),
    from those frames; then the hips and shoulders also move medially along the thigh's and
    scapula's lateral axes rather than along the line between the left and right markers.
    """
    radius = measurements["marker_diameter"] / 2000.0
    lateral, dorsal = trunk_axes(markers)
    def outward(segment):
        if rotations is None:
            return None
        return rotations[f"{segment}_L"][..., 1], -rotations[f"{segment}_R"][..., 1]

    hips = paired_centres(markers["L_GRTRO"], markers["R_GRTRO"], mk.PAIRED_CENTRE_FRACTION,
                          outward("thigh"))
    shoulders = paired_centres(markers["L_ACRO"], markers["R_ACRO"],
                               mk.PAIRED_CENTRE_FRACTION, outward("scapula"))
    pelvic_cluster = [markers[name] for name in ("SCRM", "L_ILI", "R_ILI", "L_ISCH", "R_ISCH")
                      if name in markers]
    centres = {
        "lumbar": markers["SCRM"] - radius * dorsal,
        "thorax": markers["TL"] - radius * dorsal,
        "neck": markers["WITH"] - radius * dorsal,
    }
    rotation, _, head_length = head_frame(markers, radius)
    centres["head"] = markers["EOP"] - radius * rotation[..., 2]
    centres["head.end"] = centres["head"] + rotation @ np.array(
        [head_length, 0.0, -mk.NOSE_DROP])
    for side, sign, hip, shoulder in zip(mk.SIDES, (1.0, -1.0), hips, shoulders, strict=True):
        def marker(name, side=side):
            return markers[f"{side}_{name}"]

        centres[f"thigh_{side}"] = rigid_attach(pelvic_cluster, hip)
        scapular = [markers[f"{side}_{n}"] for n in ("DSCAP", "MSCAP", "ACRO", "CLAV")
                    if f"{side}_{n}" in markers]
        centres[f"upper_arm_{side}"] = rigid_attach(scapular, shoulder)
        centres[f"scapula_{side}"] = marker("DSCAP") - sign * radius * lateral
        for first, chain in ((f"thigh_{side}", _HIND), (f"upper_arm_{side}", _FORE)):
            segment, proximal = first, centres[first]
            for joint, lateral_marker, width, orient, role in chain:
                if rotations is None:
                    centre = _limb_joint(proximal, marker(lateral_marker), marker(orient),
                                         role, measurements[width], radius, sign)
                else:
                    centre = lateral_marker_centre(marker(lateral_marker),
                                                   sign * rotations[segment][..., 1],
                                                   measurements[width], radius)
                segment = _sided(joint, side)
                proximal = centres[segment] = centre
    centres["pelvis"] = 0.5 * (centres["thigh_L"] + centres["thigh_R"])
    return centres


def rest_vector(skeleton, joint: str, child: str) -> np.ndarray:
    """The rest offset (3,) of ``child`` (a joint, or "<joint>.end" for an end site) from
    ``joint`` in ``skeleton``."""
    if child.endswith(".end"):
        return skeleton.end_sites[joint]
    return skeleton.offsets[skeleton.index(child)]


def segment_axes(centres: dict, markers: dict, skeleton, radius: float) -> dict:
    """World rotations (frames, 3, 3) of every segment, {joint: R}, identity where the
    segment is posed as in ``skeleton``'s rest (a ``skeleton.canine`` of the dog's lengths).

    ``centres`` from :func:`joint_centres`, ``markers`` (m), ``radius`` the marker radius (m).
    """
    rotations = {
        "pelvis": frame(centres["thigh_L"] - centres["thigh_R"],
                        centres["lumbar"] - centres["pelvis"], Y,
                        rest_vector(skeleton, "pelvis", "lumbar")),
        "thorax": frame(centres["neck"] - centres["thorax"],
                        centres["scapula_L"] - centres["scapula_R"],
                        rest_vector(skeleton, "thorax", "neck"), Y),
        "head": head_frame(markers, radius)[0],
    }
    between = {"lumbar": ("pelvis", "thorax", "thorax"), "neck": ("thorax", "head", "head")}
    for joint, (before, after, child) in between.items():
        mean_lateral = rotations[before][..., 1] + rotations[after][..., 1]
        rotations[joint] = frame(centres[child] - centres[joint], mean_lateral,
                                 rest_vector(skeleton, joint, child), Y)
    for side, sign in zip(mk.SIDES, (1.0, -1.0), strict=True):
        scapula, shoulder = f"scapula_{side}", f"upper_arm_{side}"
        rotations[scapula] = frame(
            centres[shoulder] - centres[scapula], markers[f"{side}_MSCAP"] - centres[scapula],
            rest_vector(skeleton, scapula, shoulder), sign * Y)
        for first, chain in ((f"thigh_{side}", _HIND), (shoulder, _FORE)):
            joint = first
            for child, _, _, orient, role in chain:
                child_name = _sided(child, side)
                u0 = {"lateral": sign * Y, "cranial": X, "dorsal": Z}[role]
                rotations[joint] = frame(centres[child_name] - centres[joint],
                                         markers[f"{side}_{orient}"] - centres[joint],
                                         rest_vector(skeleton, joint, child_name), u0)
                joint = child_name
    return rotations


def refine_frames(rotations: dict, centres: dict, markers: dict) -> dict:
    """Segment rotations fitted to all of each segment's points (Cappozzo et al. 1995 CAST
    calibration, Soderkvist & Wedin 1993 least-squares fit).

    The points of a segment are its joint centre, its child centres and end site, and the
    markers it carries (``protocol.segment_of``). Their positions in the segment's frame are
    calibrated as medians over the trial with ``rotations``; each frame's rotation is then the
    rigid fit of those positions to the points, which averages the noise of every marker
    instead of resting on one. Segments with fewer than 3 points keep their rotation.
    """
    owners = mk.segment_of()
    refined = {}
    for joint, rotation in rotations.items():
        names = [joint] + [c for c in centres if c != joint and (
            c == f"{joint}.end" or _parent_of(c) == joint)]
        points = [centres[n] for n in names]
        points += [m for label, m in markers.items() if owners.get(label) == joint]
        if len(points) < 3:
            refined[joint] = rotation
            continue
        stacked = np.stack(points, axis=1) - centres[joint][:, None]
        local = np.einsum("fji,fkj->fki", rotation, stacked)
        shape = np.nanmedian(local, axis=0)
        seen = np.isfinite(stacked).all(axis=2)
        fitted, _ = _fit(shape, stacked, seen)
        usable = seen.sum(axis=1) >= 3
        refined[joint] = np.where(usable[:, None, None], fitted, rotation)
    return refined


# Each limb segment and the three joint centres of the hinge that sets its twist: the hinge
# at its lower end for the long bones, at its upper end for the metatarsus, the metacarpus
# and the paws (whose lower hinge is the toe, a few centimetres long).
_HINGES = {"thigh": ("thigh", "shin", "hock"), "shin": ("shin", "hock", "rear_paw"),
           "hock": ("shin", "hock", "rear_paw"),
           "rear_paw": ("hock", "rear_paw", "rear_paw.end"),
           "scapula": ("scapula", "upper_arm", "forearm"),
           "upper_arm": ("upper_arm", "forearm", "metacarpus"),
           "forearm": ("forearm", "metacarpus", "front_paw"),
           "metacarpus": ("forearm", "metacarpus", "front_paw"),
           "front_paw": ("metacarpus", "front_paw", "front_paw.end")}
_LONG_AXIS = {"thigh": "shin", "shin": "hock", "hock": "rear_paw", "rear_paw": "rear_paw.end",
              "scapula": "upper_arm", "upper_arm": "forearm", "forearm": "metacarpus",
              "metacarpus": "front_paw", "front_paw": "front_paw.end"}
_BENT = 0.05  # mean squared sine of a hinge's angle under which it sets no twist (straight)


def hinge_twist(rotations: dict, centres: dict, skeleton) -> dict:
    """``rotations`` with each limb segment turned about its long axis by the constant angle
    that puts the mean axis of its hinge along the segment's lateral axis.

    A segment's twist rests on markers a few centimetres off its long axis, so a marker stuck
    3 mm elsewhere in another session turns it by 5 to 20 degrees, and every joint angle
    below it with it; its hinge (stifle, hock, elbow, carpus, digits: three joint centres 10
    to 20 cm apart, each a few millimetres off at most) flexes about the lateral axis. The
    hinge axis of each frame (the normal of the three centres' plane) is weighted by the
    squared sine of the hinge's angle (a straight hinge has no plane); the frames' twist
    from frame to frame stays the markers'. ``skeleton`` gives the rest directions.
    """
    out = dict(rotations)
    for side in mk.SIDES:
        for segment, points in _HINGES.items():
            joint = _sided(segment, side)
            if joint not in rotations or not all(_sided(p, side) in centres for p in points):
                continue
            c0, c1, c2 = (centres[_sided(p, side)] for p in points)
            normal = np.cross(c1 - c0, c2 - c1)
            sine = np.linalg.norm(normal, axis=1) / (np.linalg.norm(c1 - c0, axis=1)
                                                      * np.linalg.norm(c2 - c1, axis=1))
            local = np.einsum("fji,fj->fi", rotations[joint], unit(normal))
            local *= np.sign(local[:, 1:2])
            along = unit(rest_vector(skeleton, joint, _sided(_LONG_AXIS[segment], side)))
            lateral = unit(Y - (Y @ along) * along)
            weights = np.where(np.isfinite(local).all(axis=1), sine**2, 0.0)
            if not np.mean(weights) > _BENT:
                continue
            mean = np.nansum(weights[:, None] * local, axis=0)
            angle = np.arctan2(mean @ np.cross(along, lateral), mean @ lateral)
            out[joint] = rotations[joint] @ _turn(along, angle)
    return out


def _turn(axis, angle):
    """The rotation matrix (3, 3) by ``angle`` (radians) about the unit ``axis``."""
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k


def _parent_of(name: str):
    """The parent joint of a ``skeleton.canine`` joint name (None for the root or an end)."""
    return _PARENT.get(name)


def _sided(name: str, side: str) -> str:
    """"shin" -> "shin_L"; "rear_paw.end" -> "rear_paw_L.end"."""
    joint, _, end = name.partition(".")
    return f"{joint}_{side}" + (f".{end}" if end else "")
