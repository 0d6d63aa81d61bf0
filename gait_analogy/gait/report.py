"""The report of an analogy's motions (A, A', B, B'): gait figures as JSON, curves as a PNG.

A report is a JSON-serialisable dict::

    {"format": "gait-analogy report", "version": 2,
     "motions": [{"role": "A", "name": ..., **gait figures, "range_of_motion": {...},
                  **gait_lab.analyse_motion(...) entries}, ...],
     "changes": {"A -> A'": {...}, "B -> B'": {...}},
     "notes": [sentences]}

``changes`` puts side by side what the condition did to A and what the analogy did to B:
ratios of speed, stride length, cadence and duration, differences of duty factor, the
difference (degrees) and ratio of each rotation DOF's range of motion, and the difference of
each joint's range in the sagittal plane (``joint_range_difference_deg``). ``report_pdf`` draws
the same dict as a PDF. The figure draws chosen DOF
curves of the motions on a time axis in seconds, one panel per DOF, with the reference paw's
touchdowns marked, like the thesis's figures 6 (left femur twist) and 8 (left femur
flexion/extension).
"""

import json
import math
from pathlib import Path

import numpy as np

from ..errors import GaitAnalogyError

REPORT_FORMAT = "gait-analogy report"
FIGURE_DOFS = ("thigh_L.rot_z", "thigh_L.rot_y")
DOF_TITLES = {
    "thigh_L.rot_z": "Left femur twist (thigh_L.rot_z)",
    "thigh_L.rot_y": "Left femur flexion / extension (thigh_L.rot_y)",
}
PAIRS = (("A", "A'"), ("B", "B'"))
ROLE_COLOURS = {"A": "#1f77b4", "A'": "#d62728", "B": "#2ca02c", "B'": "#ff7f0e"}


def make_report(motions: list, notes=(), pairs=PAIRS) -> dict:
    """The report of ``motions``: a list of dicts ``{"role": "A", "name": "...",
    **metrics.gait_figures(...), "range_of_motion": metrics.range_of_motion(...)}`` (the
    range of motion may be left out). ``pairs`` of roles get a ``changes`` entry when both
    roles are present."""
    by_role = {}
    for entry in motions:
        if "role" not in entry or "name" not in entry:
            raise GaitAnalogyError("each motion of a report needs a role and a name")
        by_role[entry["role"]] = entry
    changes = {
        f"{a} -> {b}": _change(by_role[a], by_role[b])
        for a, b in pairs
        if a in by_role and b in by_role
    }
    return {
        "format": REPORT_FORMAT,
        "version": 2,
        "motions": [_plain(entry) for entry in motions],
        "changes": _plain(changes),
        "notes": [str(note) for note in notes],
    }


def _ratio(before, after):
    if before is None or after is None or before == 0:
        return None
    return after / before


def _difference(before, after):
    return None if before is None or after is None else after - before


_RATIOS = {
    "speed_ratio": "speed_m_s", "stride_length_ratio": "stride_length_m",
    "cadence_ratio": "cadence_strides_per_min", "duration_ratio": "duration_s",
}


def _change(before, after):
    """What changed from one motion to another: ratios and differences."""
    change = {name: _ratio(before.get(key), after.get(key)) for name, key in _RATIOS.items()}
    change["stance_duty_factor_difference"] = {
        paw: _difference(before["paws"][paw]["stance_duty_factor"],
                         after["paws"][paw]["stance_duty_factor"])
        for paw in before.get("paws", {})
        if paw in after.get("paws", {})
    }
    rom_a, rom_b = before.get("range_of_motion", {}), after.get("range_of_motion", {})
    shared = [joint for joint in rom_a if joint in rom_b]
    change["range_of_motion_difference_deg"] = {
        joint: rom_b[joint]["range_deg"] - rom_a[joint]["range_deg"] for joint in shared
    }
    change["range_of_motion_ratio"] = {
        joint: _ratio(rom_a[joint]["range_deg"], rom_b[joint]["range_deg"]) for joint in shared
    }
    angles_a, angles_b = before.get("joint_angles", {}), after.get("joint_angles", {})
    change["joint_range_difference_deg"] = {
        joint: _difference(angles_a[joint]["range_deg"], angles_b[joint]["range_deg"])
        for joint in angles_a if joint in angles_b
    }
    return change


def _plain(value):
    """``value`` with numpy scalars and arrays as Python numbers and lists, NaN as None."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return _plain(value.tolist())
    if isinstance(value, (np.bool_, bool)):
        return bool(value)
    if isinstance(value, (np.integer, int)):
        return int(value)
    if isinstance(value, (np.floating, float)):
        return None if not math.isfinite(value) else float(value)
    return value


def write_report_json(path, report: dict) -> Path:
    """Write ``report`` as indented JSON to ``path``; returns the path."""
    path = Path(path)
    try:
        text = json.dumps(_plain(report), indent=2, allow_nan=False)
    except (TypeError, ValueError) as error:
        raise GaitAnalogyError(f"the report cannot be written as JSON: {error}") from None
    try:
        path.write_text(text + "\n", encoding="utf-8")
    except OSError as error:
        raise GaitAnalogyError(f"cannot write the report {path}: {error.strerror}") from None
    return path


def write_figure(
    path,
    curves: dict,
    strides: dict,
    *,
    fps,
    dofs=FIGURE_DOFS,
    titles: dict | None = None,
    title: str | None = None,
    emphasis=(),
    reference: str = "left hind",
) -> Path:
    """Draw DOF curves of several motions side by side and write them as a PNG.

    Parameters
    ----------
    path : str or Path
        The PNG to write.
    curves : dict
        ``{label: {dof name: (frames,) array}}``, one entry per motion (e.g. "A: Labrador,
        healthy"), in the order of the legend.
    strides : dict
        ``{label: touchdown frames (int array)}`` of the reference paw, marked on the curves.
    fps : float or dict
        Frames per second, one for all motions or ``{label: fps}``.
    dofs : sequence of str
        The DOFs to draw, one panel each (default: left femur twist and flexion/extension).
    titles : dict, optional
        Panel titles by DOF (default ``DOF_TITLES``, else the DOF name).
    title : str, optional
        The figure's title.
    emphasis : sequence of str
        Labels drawn with a thicker line (e.g. the synthesized B').
    reference : str
        The paw whose touchdowns ``strides`` holds, named in the legend.
    """
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError:
        raise GaitAnalogyError(
            "the report figure needs matplotlib, which is not installed here; "
            "the JSON report does not"
        ) from None
    if not curves:
        raise GaitAnalogyError("the figure needs at least one motion")
    for label, dof_curves in curves.items():
        missing = [d for d in dofs if d not in dof_curves]
        if missing:
            raise GaitAnalogyError(f"{label} has no curve for {', '.join(missing)}")
    titles = {**DOF_TITLES, **(titles or {})}
    figure = Figure(figsize=(6.4 * len(dofs), 4.6), dpi=110, layout="constrained")
    FigureCanvasAgg(figure)
    axes = figure.subplots(1, len(dofs), squeeze=False)[0]
    colours = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2")
    for axis, dof in zip(axes, dofs, strict=True):
        for k, (label, dof_curves) in enumerate(curves.items()):
            rate = fps[label] if isinstance(fps, dict) else fps
            values = np.asarray(dof_curves[dof], dtype=np.float64)
            time = np.arange(values.size) / rate
            colour = colours[k % len(colours)]
            width = 2.6 if label in emphasis else 1.5
            axis.plot(time, values, color=colour, linewidth=width, label=label)
            down = np.asarray(strides.get(label, ()), dtype=int)
            down = down[(down >= 0) & (down < values.size)]
            axis.plot(time[down], values[down], linestyle="none", marker="v", markersize=7,
                      color=colour, markeredgecolor="black", markeredgewidth=0.6)
        axis.set_title(titles.get(dof, dof), fontsize=12)
        axis.set_xlabel("time (s)")
        unit = "m" if dof.rsplit(".", 1)[-1].startswith("loc") else "degrees"
        axis.set_ylabel(unit)
        axis.grid(True, alpha=0.3)
    handles, labels = axes[0].get_legend_handles_labels()
    handles.append(axes[0].plot([], [], linestyle="none", marker="v", color="grey",
                                markeredgecolor="black")[0])
    labels.append(f"{reference} touchdown")
    figure.legend(handles, labels, loc="outside lower center", ncol=min(len(labels), 3),
                  frameon=False, fontsize=10)
    if title:
        figure.suptitle(title, fontsize=13)
    path = Path(path)
    try:
        figure.savefig(path, format="png")
    except OSError as error:
        raise GaitAnalogyError(f"cannot write the figure {path}: {error.strerror}") from None
    return path
