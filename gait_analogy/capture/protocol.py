"""The canine marker protocol of the thesis (appendix B) and the subject's measurements.

63 skin markers of 9.5 mm diameter: 9 on the midline and head, 12 pairs on the pelvic limbs
and 15 pairs on the thoracic limbs, each pair as ``L_NAME`` / ``R_NAME`` (the dog's left and
right). The abbreviations are read as in ``shared/notes/method.md`` (EOP external occipital
protuberance, GRTRO greater trochanter, LEPIF lateral femoral epicondyle, ...).

:func:`skin_layout` says where each marker sits on which segment of
``skeleton.canine``: the joint it moves with and its offset from that joint in the joint's
rest frame. The synthetic captures place markers with it and ``joint_centres`` inverts it,
so the two share the constants below.

Measurements (mm) come from the capture's own parameters, else from ``capture.json`` beside
``capture.c3d``, else they are estimated from the markers (:func:`resolve_measurements`). The
widths place the limb joints (``joint_centres``); the paw lengths are read and kept with the
others, but no rule needs them, since the digit markers place the toe tips.
"""

import json
from pathlib import Path

import numpy as np

from ..errors import GaitAnalogyError
from ..skeleton import Proportions

MARKER_DIAMETER_MM = 9.5
MIDLINE = ("EOP", "CRAN", "L_EYE", "R_EYE", "WITH", "TL", "SCRM", "ASYM", "MANU")
PELVIC_LIMB = ("ILI", "GRTRO", "ISCH", "MFEM", "LEPIF", "TIBCR", "MTIB", "LMAL", "MTAR",
               "L5MT", "DRPAW", "LRDIG")
THORACIC_LIMB = ("DSCAP", "CLAV", "MSCAP", "TRIC", "ACRO", "GRTUB", "MHUM", "LEPIH", "OLE",
                 "MRAD", "STYL", "MCARP", "L5MC", "DFPAW", "LFDIG")
SIDES = ("L", "R")
MEASUREMENTS = ("marker_diameter", "elbow_width", "carpus_width", "paw_width_front",
                "paw_width_back", "stifle_width", "tarsus_width", "paw_length_front",
                "paw_length_back")

# A Labrador's measurements (mm), those of the default Proportions.
LABRADOR_MEASUREMENTS = {"marker_diameter": MARKER_DIAMETER_MM, "elbow_width": 58.0,
                         "carpus_width": 38.0, "paw_width_front": 46.0, "paw_width_back": 41.0,
                         "stifle_width": 68.0, "tarsus_width": 41.0, "paw_length_front": 62.0,
                         "paw_length_back": 68.0}
# Hip and shoulder centres lie medial of the trochanter / acromion markers by this fraction
# of the distance between the left and right markers (see joint_centres.paired_centres).
PAIRED_CENTRE_FRACTION = 0.15
# Head markers in the head's rest frame: eyes at (EYE_FORWARD * head, +-EYE_HALF_SPACING,
# EYE_HEIGHT) from the occiput; the nose (end site) is canine()'s (head, 0, -0.03).
EYE_FORWARD = 0.55
EYE_HALF_SPACING = 0.03
EYE_HEIGHT = 0.02
NOSE_DROP = 0.03
# Midline markers sit one marker radius above their joint (on the skin over the spine).

# What each measurement is estimated from when neither the capture nor a JSON file gives it:
# (marker a, marker b, ratio): width = ratio * median distance between L_a and L_b (and R).
_ESTIMATES = {
    "stifle_width": ("GRTRO", "LEPIF", 0.35),
    "tarsus_width": ("LEPIF", "LMAL", 0.19),
    "paw_width_back": ("LMAL", "L5MT", 0.47),
    "elbow_width": ("ACRO", "LEPIH", 0.35),
    "carpus_width": ("LEPIH", "STYL", 0.22),
    "paw_width_front": ("STYL", "L5MC", 0.69),
    "paw_length_back": ("L5MT", "LRDIG", 1.2),
    "paw_length_front": ("L5MC", "LFDIG", 1.2),
}


def marker_names() -> tuple:
    """The 63 labels of the protocol: midline first, then the left and right limbs."""
    limbs = PELVIC_LIMB + THORACIC_LIMB
    return MIDLINE + tuple(f"{side}_{name}" for side in SIDES for name in limbs)


def normal_label(label: str) -> str:
    """A label as the protocol spells it: subject prefix ("Rex:") and spaces removed, upper case.

    >>> normal_label("Rex:l_dfp aw")
    'L_DFPAW'
    """
    return label.rsplit(":", 1)[-1].replace(" ", "").upper()


def markers_by_name(labels, positions: np.ndarray) -> dict:
    """The protocol's markers of a capture, {protocol label: (frames, 3) metres}.

    ``labels`` (markers,) as stored, ``positions`` (frames, markers, 3). Labels outside the
    protocol are left out; a label found twice raises.
    """
    found, stored = {}, {}
    protocol = set(marker_names())
    for i, label in enumerate(labels):
        name = normal_label(label)
        if name in protocol:
            if name in found:
                raise GaitAnalogyError(
                    f"marker {name} appears twice in the capture (as {stored[name]!r} and "
                    f"{label!r}); one dog per capture: remove the other subject's markers")
            found[name], stored[name] = positions[:, i], label
    return found


def skin_layout(proportions, measurements: dict) -> dict:
    """Where each marker sits: {label: (joint, offset (3,) metres in the joint's rest frame)}.

    ``proportions`` is a ``skeleton.Proportions``; ``measurements`` the subject's widths in
    mm (keys of :data:`MEASUREMENTS`). Lateral limb markers sit at a joint (or mid-segment)
    half the limb's width plus a marker radius out from the bone's axis; midline markers one
    radius above the spine; the head markers as set by the EYE_* constants.
    """
    p = proportions
    m = {key: value / 1000.0 for key, value in measurements.items()}
    r = m["marker_diameter"] / 2
    lumbar = np.array([0.04, 0.0, 0.05])
    neck = np.array([p.thorax, 0.0, 0.03])
    f = PAIRED_CENTRE_FRACTION
    trochanter = 2 * f * p.hip_width / (1 - 2 * f)
    acromion = 2 * f * p.shoulder_width / (1 - 2 * f)
    layout = {
        "SCRM": ("pelvis", lumbar + [0, 0, r]),
        "ASYM": ("pelvis", np.array([-0.03, -0.35 * p.hip_width, 0.05])),
        "TL": ("thorax", np.array([0, 0, r])),
        "WITH": ("thorax", neck + [0, 0, r]),
        "MANU": ("thorax", neck + [0.06, 0, -(p.scapula + 0.03)]),
        "EOP": ("head", np.array([0, 0, r])),
        "CRAN": ("head", np.array([0.35 * p.head, 0, 0.045 + r])),
        "L_EYE": ("head", np.array([EYE_FORWARD * p.head, EYE_HALF_SPACING, EYE_HEIGHT])),
        "R_EYE": ("head", np.array([EYE_FORWARD * p.head, -EYE_HALF_SPACING, EYE_HEIGHT])),
    }
    rear_toe = np.array([p.rear_paw, 0.0, -0.02])
    front_toe = np.array([p.front_paw, 0.0, -0.015])
    for side, s in (("L", 1.0), ("R", -1.0)):
        def lat(width_key, extra=r, s=s):
            return s * (m[width_key] / 2 + extra)

        spec = {
            "ILI": ("pelvis", (0.06, s * 0.6 * p.hip_width, 0.045)),
            "ISCH": ("pelvis", (-0.07, s * 0.55 * p.hip_width, 0.0)),
            "GRTRO": ("thigh", (0, s * trochanter, 0)),
            "MFEM": ("thigh", (0, lat("stifle_width", 0.02), -0.5 * p.femur)),
            "LEPIF": ("thigh", (0, lat("stifle_width"), -p.femur)),
            "TIBCR": ("shin", (0.03, 0, -0.2 * p.tibia)),
            "MTIB": ("shin", (0, lat("tarsus_width", 0.012), -0.5 * p.tibia)),
            "LMAL": ("shin", (0, lat("tarsus_width"), -p.tibia)),
            "MTAR": ("hock", (0, lat("paw_width_back", 0.005), -0.5 * p.metatarsus)),
            "L5MT": ("hock", (0, lat("paw_width_back"), -p.metatarsus)),
            "DRPAW": ("rear_paw", 0.5 * rear_toe + (0.02 + r) * _dorsal(rear_toe)),
            "LRDIG": ("rear_paw", rear_toe + (0, lat("paw_width_back"), 0)),
            "DSCAP": ("scapula", (0, s * r, 0)),
            "CLAV": ("scapula", (0.08, -s * 0.4 * p.shoulder_width, -p.scapula)),
            "MSCAP": ("scapula", (0.02, s * (0.015 + r), -0.5 * p.scapula)),
            "ACRO": ("scapula", (0.04, s * acromion, -p.scapula)),
            "TRIC": ("upper_arm", (-0.04, s * 0.02, -0.3 * p.humerus)),
            "GRTUB": ("upper_arm", (0.025, s * 0.8 * acromion, -0.01)),
            "MHUM": ("upper_arm", (0, lat("elbow_width", 0.012), -0.5 * p.humerus)),
            "LEPIH": ("upper_arm", (0, lat("elbow_width"), -p.humerus)),
            "OLE": ("forearm", (-0.025, s * 0.01, 0.01)),
            "MRAD": ("forearm", (0, lat("carpus_width", 0.01), -0.5 * p.radius)),
            "STYL": ("forearm", (0, lat("carpus_width"), -p.radius)),
            "MCARP": ("metacarpus", (0, lat("paw_width_front", 0.004), -0.5 * p.metacarpus)),
            "L5MC": ("metacarpus", (0, lat("paw_width_front"), -p.metacarpus)),
            "DFPAW": ("front_paw", 0.5 * front_toe + (0.018 + r) * _dorsal(front_toe)),
            "LFDIG": ("front_paw", front_toe + (0, lat("paw_width_front"), 0)),
        }
        for name, (segment, offset) in spec.items():
            joint = segment if segment == "pelvis" else f"{segment}_{side}"
            layout[f"{side}_{name}"] = (joint, np.asarray(offset, float))
    return layout


def segment_of() -> dict:
    """{marker label: the joint of ``skeleton.canine`` whose segment carries it}."""
    return {label: joint
            for label, (joint, _) in skin_layout(Proportions(), LABRADOR_MEASUREMENTS).items()}


def _dorsal(direction):
    """The unit vector in the sagittal (x, z) plane at right angles to ``direction``, upwards."""
    x, _, z = direction / np.linalg.norm(direction)
    return np.array([-z, 0.0, x]) if x >= 0 else np.array([z, 0.0, -x])


def json_path(capture_path) -> Path:
    """The measurement file beside a capture: ``walk.c3d`` -> ``walk.json``."""
    return Path(capture_path).with_suffix(".json")


def read_measurements_json(path) -> dict:
    """Measurements in mm from a JSON object with keys of :data:`MEASUREMENTS`.

    Unknown keys raise (a misspelt key would otherwise be silently estimated); values must be
    positive numbers.
    """
    path = Path(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as error:
        raise GaitAnalogyError(f"{path}: not a readable measurement file ({error})") from None
    if not isinstance(data, dict):
        raise GaitAnalogyError(f"{path}: expected a JSON object of measurements in mm")
    unknown = sorted(set(data) - set(MEASUREMENTS))
    if unknown:
        raise GaitAnalogyError(
            f"{path}: unknown measurement keys {', '.join(unknown)}; "
            f"known keys (mm): {', '.join(MEASUREMENTS)}"
        )
    result = {}
    for key, value in data.items():
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0:
            raise GaitAnalogyError(f"{path}: {key} must be a positive number of mm; got {value!r}")
        result[key] = float(value)
    return result


def write_measurements_json(path, measurements: dict) -> None:
    """Write measurements (mm) as the JSON file :func:`read_measurements_json` reads."""
    rounded = {key: round(float(measurements[key]), 2) for key in MEASUREMENTS}
    Path(path).write_text(json.dumps(rounded, indent=2) + "\n", encoding="utf-8")


def estimate_measurements(markers: dict, keys) -> dict:
    """Rough widths and lengths (mm) for ``keys`` from the markers' median spacing.

    Each is a fixed ratio of a distance between two markers of the same limb (see
    ``_ESTIMATES``), averaged over both sides; the marker diameter is the protocol's 9.5 mm.
    A key whose markers are missing is left out.
    """
    result = {}
    for key in keys:
        if key == "marker_diameter":
            result[key] = MARKER_DIAMETER_MM
            continue
        a, b, ratio = _ESTIMATES[key]
        spans = []
        for side in SIDES:
            pa, pb = markers.get(f"{side}_{a}"), markers.get(f"{side}_{b}")
            if pa is not None and pb is not None:
                distance = np.linalg.norm(pa - pb, axis=1)
                if np.isfinite(distance).any():
                    spans.append(np.nanmedian(distance))
        if spans:
            result[key] = float(ratio * np.mean(spans) * 1000.0)
    return result


def resolve_measurements(markers: dict, from_capture: dict, capture_path=None) -> tuple:
    """The subject's measurements (mm) and the warnings about where they came from.

    Order: ``from_capture`` (the C3D's own parameters), then the JSON file beside
    ``capture_path`` for the keys still missing, then :func:`estimate_measurements` with a
    warning that names each estimate. Raises if a width cannot be had at all.
    """
    result = {k: float(v) for k, v in from_capture.items() if k in MEASUREMENTS and v > 0}
    warnings = []
    if capture_path is not None and json_path(capture_path).is_file():
        for key, value in read_measurements_json(json_path(capture_path)).items():
            result.setdefault(key, value)
    missing = [key for key in MEASUREMENTS if key not in result]
    if missing:
        estimates = estimate_measurements(markers, missing)
        result.update(estimates)
        if estimates:
            named = ", ".join(f"{k} {v:.1f} mm" for k, v in estimates.items())
            warnings.append(f"measurements estimated from the markers (no value in the "
                            f"capture or its JSON file): {named}")
    still = [key for key in MEASUREMENTS if key not in result]
    if still:
        where = f" or {json_path(capture_path).name}" if capture_path is not None else ""
        raise GaitAnalogyError(
            f"measurements {', '.join(still)} are missing and cannot be estimated (their "
            f"markers are missing); give them in mm in the capture's parameters{where}"
        )
    return result, warnings
