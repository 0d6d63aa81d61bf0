"""C3D in and out: marker positions in metres, labels, frame rate, gaps, events, measurements.

The header and parameter section are parsed in pure Python (:mod:`c3d_parameters`), in this
process: 0.1 to 0.2 ms, and no C code runs over the file's bytes. Where they agree the points
are decoded here with numpy (:mod:`c3d_points`). That reader reads any length, MIPS files and
float ``ANALOG:OFFSET``, which ezc3d 1.7.2 refuses. A file whose header and parameters disagree
goes to ezc3d (which insists they agree), in a child process (``c3d_child.py``, run with the
host's own Python), so that a corrupted file that makes the C++ reader die with a signal gives a
:class:`GaitAnalogyError` here instead of taking Blender down. Both give the same
:class:`MarkerCapture` for the same file.

>>> capture = read_c3d("walk.c3d")                              # doctest: +SKIP
>>> capture.positions.shape, capture.rate                        # doctest: +SKIP
((580, 51, 3), 100.0)
"""

import marshal
import os
import re
import signal
import subprocess
import sys
from pathlib import Path
from typing import NamedTuple

import numpy as np

from ..errors import GaitAnalogyError
from .c3d_parameters import Unreadable, data_layout, parameter_section, read_header
from .c3d_points import all_finite, decode_points

CHILD = Path(__file__).with_name("c3d_child.py")
# What the child runs: CHILD imported by name (from its bytecode cache, where running it by path
# would compile it each time: 2.3 ms of the child's 12), its folder on sys.path only meanwhile,
# then its run(SOURCE). Arguments: CHILD's folder, its module name, SOURCE.
CHILD_START = ("import sys; sys.path.append(sys.argv[1]); child = __import__(sys.argv[2]); "
               "sys.path.pop(); child.run(sys.argv[3:])")
EXIT_UNREADABLE = 3
EZC3D_MAX_FRAMES = 65535
BACKENDS = {"auto": ("python", "ezc3d"), "python": ("python",), "ezc3d": ("ezc3d",)}
UNITS_TO_METRES = {"mm": 1e-3, "cm": 1e-2, "dm": 1e-1, "m": 1.0, "in": 0.0254, "ft": 0.3048}
# The subject measurements (mm) the skeleton needs, as snake_case keys.
MEASUREMENTS = (
    "marker_diameter",
    "elbow_width",
    "carpus_width",
    "paw_width_front",
    "paw_width_back",
    "stifle_width",
    "tarsus_width",
    "paw_length_front",
    "paw_length_back",
)
# Groups whose numeric parameters may hold subject measurements, in order of preference.
MEASUREMENT_GROUPS = ("PROCESSING", "SUBJECT", "SUBJECTS")


class Event(NamedTuple):
    """A C3D event: ``label`` ("Foot Strike"), ``context`` ("Left", "" if none), ``time`` in s.

    Times are as stored in the file: capture frame ``n`` is at ``(n - 1) / rate`` seconds.
    (Named tuples, not dataclasses, here: making a frozen dataclass takes 0.5 to 1 ms of the
    import's start.)
    """

    label: str
    context: str
    time: float


class MarkerCapture(NamedTuple):
    """The markers of one C3D file.

    Attributes
    ----------
    positions : (frames, markers, 3) float32, metres; NaN where the marker is not seen
        (float32 is what the file stores and what Blender keys hold).
    labels : marker names with any subject prefix ("boite:") removed.
    subjects : per marker, the subject whose prefix was removed ("" for none).
    rate : frames per second (POINT:RATE).
    first_frame : the capture's own number of the first frame (1-based, as in the header).
    units : POINT:UNITS as found in the file ("" when missing).
    measurements : subject measurements in mm found in the parameters (keys of MEASUREMENTS).
    events : the file's events, in time order.
    screen : (POINT:X_SCREEN, POINT:Y_SCREEN), e.g. ("+X", "+Z"); "" where missing.
    warnings : sentences about what the file holds that a user should know.
    source : the file read; reader : "python" or "ezc3d" (the backend that read it).
    """

    positions: np.ndarray
    labels: tuple
    subjects: tuple
    rate: float
    first_frame: int
    units: str
    measurements: dict
    events: tuple = ()
    screen: tuple = ("", "")
    warnings: tuple = ()
    source: str = ""
    reader: str = ""

    @property
    def valid(self):
        """(frames, markers) bool: True where the marker was seen."""
        return all_finite(self.positions)

    @property
    def frame_count(self):
        return self.positions.shape[0]

    @property
    def times(self):
        """(frames,) seconds of each frame, on the same clock as the events."""
        return (self.first_frame - 1 + np.arange(self.frame_count)) / self.rate

    @property
    def full_labels(self):
        """The labels as stored, subject prefix included ("boite:gauche_ext")."""
        pairs = zip(self.subjects, self.labels, strict=True)
        return tuple(f"{subject}:{label}" if subject else label for subject, label in pairs)

    @property
    def up_axis(self):
        """The axis the file says points up ("+Z", "-Y", ...) from POINT:Y_SCREEN, or None."""
        axis = self.screen[1].strip().upper()
        if re.fullmatch(r"[+-]?[XYZ]", axis):
            return axis if axis[0] in "+-" else "+" + axis
        return None


def up_axis_rotation(up):
    """The (3, 3) rotation that takes the axis ``up`` ("+Y", "-Z", ...) to +Z.

    The rotation is about X for a Y or Z up axis (X stays X), and about Y for an X up axis.
    Apply as ``positions @ rotation.T``.
    """
    sign = -1.0 if up.startswith("-") else 1.0
    axis = up[-1].upper()
    if axis == "Z":
        return np.diag([1.0, sign, sign])
    if axis == "Y":  # +Y up: (x, y, z) -> (x, -z, y)
        return np.array([[1.0, 0, 0], [0, 0, -sign], [0, sign, 0]])
    if axis == "X":  # +X up: (x, y, z) -> (-z, y, x)
        return np.array([[0, 0, -sign], [0, 1.0, 0], [sign, 0, 0]])
    raise GaitAnalogyError(f"Up axis {up!r} is not one of +X, -X, +Y, -Y, +Z, -Z.")


def _bytecode_options():
    """The interpreter options that give the child this process's bytecode cache settings."""
    options = ["-B"] if sys.dont_write_bytecode else []
    if sys.pycache_prefix:
        options += ["-X", f"pycache_prefix={sys.pycache_prefix}"]
    return options


def _run_child(path, timeout, refusals):
    """Read ``path`` with ezc3d in the reader child; returns (points, parameters) or raises
    GaitAnalogyError (also when the child is killed by a signal or runs past ``timeout``
    seconds). ``refusals`` are the reasons the other reader gave, said with ezc3d's.

    The child runs isolated and without ``site`` (``-I -S``), its imports found in the standard
    library at once; the host's ``sys.path`` (``GAIT_C3D_SYS_PATH``) gives it ezc3d, from the
    extension's wheels. It keeps its bytecode where the host keeps its own (``-I`` ignores the
    environment that says where: ``-X pycache_prefix``, ``-B``). Its answer comes back on its
    stdout through :mod:`marshal`, written by the same Python and read only when the child
    succeeded: no temporary file."""
    env = dict(os.environ)
    env["GAIT_C3D_SYS_PATH"] = os.pathsep.join(p for p in sys.path if p)
    # the child does no linear algebra: one BLAS thread keeps its address space (capped by the
    # child) small on machines with many cores
    env["OPENBLAS_NUM_THREADS"] = env["OMP_NUM_THREADS"] = "1"
    try:
        done = subprocess.run(
            [sys.executable, "-I", "-S", *_bytecode_options(), "-c", CHILD_START,
             str(CHILD.parent), CHILD.stem, str(path)],
            capture_output=True,
            timeout=timeout,
            env=env,
            stdin=subprocess.DEVNULL,
        )
    except subprocess.TimeoutExpired:
        raise GaitAnalogyError(
            f"{path}: reading took longer than {timeout:.0f} s and was stopped; "
            "the file is probably corrupted."
        ) from None
    said = [*refusals, *done.stderr.decode("utf-8", errors="replace").strip().splitlines()]
    if done.returncode < 0:
        try:
            name = signal.Signals(-done.returncode).name
        except ValueError:
            name = f"signal {-done.returncode}"
        after = f" after {'; '.join(said)}" if said else ""
        raise GaitAnalogyError(f"{path}: the reader process was killed by {name}{after}; "
                               "the file is probably corrupted.")
    if done.returncode != 0:
        if done.returncode == EXIT_UNREADABLE:
            raise GaitAnalogyError(f"{path}: not a readable C3D file: {'; '.join(said)}.")
        reason = said[-1] if said else f"exit status {done.returncode}"
        raise GaitAnalogyError(f"{path}: the C3D reader failed: {reason}.")
    try:
        answer = marshal.loads(done.stdout)
        shape, data = answer["points"]
        points = np.frombuffer(data, dtype=np.float32).reshape(shape).copy()
        return points, answer["parameters"]
    except (EOFError, KeyError, TypeError, ValueError) as error:
        raise GaitAnalogyError(f"{path}: the C3D reader failed: {error}.") from None


def _header_and_parameters(path):
    """The raw header and the parameters of ``path`` (:mod:`c3d_parameters`), or
    GaitAnalogyError naming the file and what is wrong."""
    try:
        header = read_header(path)
        return header, parameter_section(path, header)
    except (Unreadable, OSError, MemoryError) as error:
        raise GaitAnalogyError(f"{path}: not a readable C3D file: {error}.") from None
    except Exception as error:  # any bytes may stand anywhere: an error, never a crash
        raise GaitAnalogyError(
            f"{path}: the C3D reader failed: {type(error).__name__}: {error}.") from None


def _read_points(path, backend, timeout):
    """(points (frames, markers, 3) float32 in the file's units, header, parameters, reader)."""
    if backend not in BACKENDS:
        raise ValueError(f"backend must be one of {', '.join(BACKENDS)}; got {backend!r}")
    header, parameters = _header_and_parameters(path)
    refusals = []
    if "python" in BACKENDS[backend]:
        try:
            layout = data_layout(header, parameters)
        except Unreadable as error:
            refusals.append(str(error))
        else:
            declared, _ = _declared_frames(parameters, header)
            layout["frames"] = max(min(layout["frames"], declared), 0)
            try:
                return decode_points(path, layout), header, parameters, "python"
            except (ValueError, OSError, MemoryError) as error:
                raise GaitAnalogyError(f"{path}: the C3D reader failed: {error}.") from None
    if "ezc3d" not in BACKENDS[backend]:
        raise GaitAnalogyError(f"{path}: not a readable C3D file: {'; '.join(refusals)}.")
    points, parameters = _run_child(path, timeout, refusals)
    if len(points) >= EZC3D_MAX_FRAMES and header["data_frames"] > len(points):
        refusals.append(f"ezc3d: it reads at most {EZC3D_MAX_FRAMES} frames")
        raise GaitAnalogyError(f"{path}: not a readable C3D file: {'; '.join(refusals)}.")
    return points, header, parameters, "ezc3d"


def _values(parameters, group, name):
    return parameters.get(group, {}).get(name, [])


def _number(parameters, group, name):
    values = [v for v in _values(parameters, group, name) if isinstance(v, (int, float))]
    return float(values[0]) if values and np.isfinite(values[0]) else None


def _text(parameters, group, name):
    values = [v for v in _values(parameters, group, name) if isinstance(v, str)]
    return values[0].strip() if values else ""


def _labels(parameters, markers, warnings):
    """Marker labels from POINT:LABELS, LABELS2, ... (one per marker, unique, non-empty)."""
    found = []
    for suffix in ("", *(str(i) for i in range(2, 100))):
        name = "LABELS" + suffix
        if name not in parameters.get("POINT", {}):
            break
        found.extend(str(v).strip() for v in _values(parameters, "POINT", name))
    if len(found) < markers:
        warnings.append(
            f"POINT:LABELS names {len(found)} of the {markers} markers; "
            "the others are called Marker_<number>."
        )
    labels = [found[i] if i < len(found) and found[i] else f"Marker_{i + 1}"
              for i in range(markers)]
    seen = {}
    for i, label in enumerate(labels):
        if label in seen:
            seen[label] += 1
            labels[i] = f"{label}_{seen[label]}"
        else:
            seen[label] = 1
    repeated = sorted(label for label, count in seen.items() if count > 1)
    if repeated:
        warnings.append(
            f"Marker labels used more than once were numbered: {', '.join(repeated)}."
        )
    return labels


def _split_prefixes(labels, parameters, warnings):
    """Remove subject prefixes ("Subject:LASI"); returns (labels, subjects).

    Prefixes are those of SUBJECTS:LABEL_PREFIXES, else any text before a ':'. If removing
    them would give two markers the same label, every label keeps its prefix.
    """
    listed = [p for p in _values(parameters, "SUBJECTS", "LABEL_PREFIXES") if p and p.strip()]
    subjects, names = [], []
    for label in labels:
        prefix = next((p for p in listed if label.startswith(p) and len(label) > len(p)), None)
        if prefix is None and ":" in label[1:-1]:
            prefix = label[: label.index(":", 1) + 1]
        if prefix is None:
            subjects.append("")
            names.append(label)
        else:
            subjects.append(prefix.rstrip(":"))
            names.append(label[len(prefix):])
    if len(set(names)) < len(names):
        warnings.append(
            "Two subjects have markers with the same label, so labels keep their subject prefix."
        )
        return list(labels), [""] * len(labels)
    return names, subjects


def _units(parameters, warnings):
    """(units as found, metres per unit)."""
    found = [u.strip() for u in _values(parameters, "POINT", "UNITS") if u.strip()]
    if not found:
        warnings.append("POINT:UNITS is missing; positions are taken to be in millimetres.")
        return "", 1e-3
    units = found[0]
    if len(set(found)) > 1:
        warnings.append(f"POINT:UNITS lists several units ({', '.join(sorted(set(found)))}); "
                        f"{units!r} is used.")
    factor = UNITS_TO_METRES.get(units.lower())
    if factor is None:
        warnings.append(f"POINT:UNITS is {units!r}, which is not a length unit this importer "
                        "knows; positions are taken to be in millimetres.")
        return units, 1e-3
    return units, factor


def _events(parameters, header):
    """Events from the EVENT group, else from the header's event table."""
    times = [float(v) for v in _values(parameters, "EVENT", "TIMES")]
    labels = [str(v).strip() for v in _values(parameters, "EVENT", "LABELS")]
    contexts = [str(v).strip() for v in _values(parameters, "EVENT", "CONTEXTS")]
    used = _number(parameters, "EVENT", "USED")
    count = min(int(used) if used is not None else len(labels), len(labels), len(times) // 2)
    events = [
        Event(labels[i], contexts[i] if i < len(contexts) else "",
              60.0 * times[2 * i] + times[2 * i + 1])
        for i in range(max(count, 0))
    ]
    if not events:
        events = [Event(label, "", time) for label, time in header["events"]]
    events = [e for e in events if np.isfinite(e.time)]
    return tuple(sorted(events, key=lambda e: e.time))


def _normal(name):
    return name.upper().replace("_", "")


def _measurements(parameters):
    """Subject measurements in mm: parameters named like the keys ("ElbowWidth",
    "ELBOW_WIDTH"), or the mean of the Left/Right pair ("LeftElbowWidth", "RightElbowWidth")."""
    result = {}
    for key in MEASUREMENTS:
        wanted = _normal(key)
        for group in MEASUREMENT_GROUPS:
            numbers = {_normal(n): v for n, v in parameters.get(group, {}).items()
                       if v and all(isinstance(x, (int, float)) for x in v)}
            if wanted in numbers:
                value = float(numbers[wanted][0])
            elif "LEFT" + wanted in numbers and "RIGHT" + wanted in numbers:
                value = 0.5 * (numbers["LEFT" + wanted][0] + numbers["RIGHT" + wanted][0])
            else:
                continue
            if np.isfinite(value) and value > 0:
                result[key] = value
                break
    return result


def _declared_frames(parameters, header):
    """The frame count the header and POINT:FRAMES declare (header last frame saturates at
    65535 for long captures, which then use TRIAL:ACTUAL_END_FIELD)."""
    counts = [header["last_frame"] - header["first_frame"] + 1]
    end = [int(v) for v in _values(parameters, "TRIAL", "ACTUAL_END_FIELD")]
    start = [int(v) for v in _values(parameters, "TRIAL", "ACTUAL_START_FIELD")]
    if len(end) == 2 and len(start) == 2 and header["last_frame"] >= 65535:
        counts = [(end[0] % 65536 + 65536 * end[1]) - (start[0] % 65536 + 65536 * start[1]) + 1]
    frames = _number(parameters, "POINT", "FRAMES")
    return counts[0], (int(frames) % 65536 if frames is not None else None)


def _capture(path, points, header, parameters, reader):
    warnings = []
    frames, markers = points.shape[:2]
    rate = _number(parameters, "POINT", "RATE") or header["rate"]
    if not (np.isfinite(rate) and rate > 0):
        raise GaitAnalogyError(f"{path}: the file gives no usable frame rate (POINT:RATE).")
    declared, point_frames = _declared_frames(parameters, header)
    if frames != declared:
        stated = f"The header declares {declared} frames"
        if point_frames is not None and point_frames != declared:
            stated += f" and POINT:FRAMES {point_frames}"
        warnings.append(f"{stated}, but the data section holds {frames}; "
                        f"the {frames} frames found are imported.")
    units, factor = _units(parameters, warnings)
    labels = _labels(parameters, markers, warnings)
    labels, subjects = _split_prefixes(labels, parameters, warnings)
    # float32, 12 bytes per marker and frame; the product is rounded once, from float64
    positions = np.asarray(points, dtype=np.float32)
    np.multiply(positions, factor, out=positions, dtype=np.float64, casting="same_kind")
    valid = all_finite(positions)
    positions[~valid] = np.nan
    if markers and frames and not valid.any():
        warnings.append("No point in the file is valid (every residual is negative): "
                        "the markers are imported without positions.")
    elif markers and frames:
        empty = [labels[i] for i in np.flatnonzero(~valid.any(axis=0))]
        if empty:
            warnings.append(f"{len(empty)} of the {markers} markers are never seen: "
                            f"{', '.join(empty)}.")
    if markers == 0 or frames == 0:
        warnings.append(f"The file holds {markers} markers over {frames} frames.")
    return MarkerCapture(
        positions=positions,
        labels=tuple(labels),
        subjects=tuple(subjects),
        rate=float(rate),
        first_frame=int(header["first_frame"]),
        units=units,
        events=_events(parameters, header),
        measurements=_measurements(parameters),
        screen=(_text(parameters, "POINT", "X_SCREEN"), _text(parameters, "POINT", "Y_SCREEN")),
        warnings=tuple(warnings),
        source=str(path),
        reader=reader,
    )


def read_c3d(path, *, backend="auto", timeout=None):
    """Read the markers of the C3D file ``path``.

    Parameters
    ----------
    path : the .c3d file.
    backend : "auto" (the own reader, then ezc3d), "python" or "ezc3d".
    timeout : seconds before the ezc3d child is stopped; default 60 s plus 1 s per MB.

    Returns
    -------
    MarkerCapture
        With its ``warnings``: the sentences the caller reports to the user.

    Raises
    ------
    GaitAnalogyError
        The file is missing, is not C3D, or cannot be read; the message names the file.
    """
    path = Path(path)
    if not path.is_file():
        raise GaitAnalogyError(f"{path}: no such file.")
    if timeout is None:
        timeout = 60.0 + path.stat().st_size / 1e6
    return _capture(path, *_read_points(path, backend, timeout))


def write_c3d(path, labels, positions_m, rate, *, first_frame=1, events=(), measurements=None):
    """Write markers as a C3D file through ezc3d (Intel, float storage, millimetres, Z up).

    Parameters
    ----------
    path : the .c3d file to write (its folder must exist).
    labels : (markers,) marker names.
    positions_m : (frames, markers, 3) metres; NaN where a marker is not seen (residual -1).
    rate : frames per second.
    first_frame : the capture's number of the first frame (1-based).
    events : :class:`Event` objects (or (label, context, time s) tuples).
    measurements : {key of MEASUREMENTS: mm}, written to the PROCESSING group as "ElbowWidth"...
    """
    import ezc3d

    positions = np.asarray(positions_m, dtype=np.float64)
    labels = [str(label) for label in labels]
    if positions.ndim != 3 or positions.shape[2] != 3 or positions.shape[1] != len(labels):
        raise GaitAnalogyError(
            f"Positions must have shape (frames, {len(labels)}, 3); got {positions.shape}."
        )
    if not (np.isfinite(rate) and rate > 0):
        raise GaitAnalogyError(f"The frame rate must be positive; got {rate}.")
    frames, markers = positions.shape[:2]
    capture = ezc3d.c3d()
    point = capture["parameters"]["POINT"]
    point["RATE"]["value"] = np.array([float(rate)])
    point["LABELS"]["value"] = labels
    point["DESCRIPTIONS"]["value"] = [""] * markers
    point["UNITS"]["value"] = ["mm"]
    capture.add_parameter("POINT", "X_SCREEN", ["+X"])
    capture.add_parameter("POINT", "Y_SCREEN", ["+Z"])
    capture["header"]["points"]["first_frame"] = int(first_frame) - 1
    integer = point["USED"]["type"]
    if frames + first_frame - 1 > 65535:  # the header holds 16-bit frame numbers
        last = first_frame + frames - 1
        capture["parameters"]["TRIAL"] = {
            "__METADATA__": {"DESCRIPTION": "", "IS_LOCKED": False},
            **{
                name: {"type": integer, "description": "", "is_locked": False,
                       "value": np.array([value % 65536, value // 65536])}
                for name, value in (("ACTUAL_START_FIELD", first_frame),
                                    ("ACTUAL_END_FIELD", last))
            },
        }
    data = np.empty((4, markers, frames))
    data[:3] = positions.transpose(2, 1, 0) * 1000.0
    data[3] = 1.0
    valid = np.isfinite(positions).all(axis=2).T
    data[:3, ~valid] = 0.0
    capture["data"]["points"] = data
    capture["data"]["meta_points"] = {
        "residuals": np.where(valid, 0.0, -1.0)[np.newaxis],
        "camera_masks": np.zeros((7, markers, frames), dtype=bool),
    }
    events = [e if isinstance(e, Event) else Event(*e) for e in events]
    if events:
        capture.add_parameter("EVENT", "USED", len(events))
        capture.add_parameter("EVENT", "LABELS", [e.label for e in events])
        capture.add_parameter("EVENT", "CONTEXTS", [e.context for e in events])
        capture.add_parameter("EVENT", "TIMES", np.array(
            [[e.time // 60.0 for e in events], [e.time % 60.0 for e in events]]))
    for key, value in (measurements or {}).items():
        if key not in MEASUREMENTS:
            raise GaitAnalogyError(
                f"Unknown measurement {key!r}; expected one of {', '.join(MEASUREMENTS)}."
            )
        name = "".join(part.capitalize() for part in key.split("_"))
        capture.add_parameter("PROCESSING", name, float(value))
    capture.write(str(path))
