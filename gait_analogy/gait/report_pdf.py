"""The gait report as a PDF, drawn from the report dict (see :mod:`report`) with
matplotlib's PDF backend, one A4 page each:

1. the analogy, the inputs' frames, and the table of gait figures of A, A', B, B' with what
   changed from A to A' beside what changed from B to B';
2. footfall (Hildebrand) diagrams: each paw's stances over two strides, for the four;
3. joint angles of hip, stifle, hock, shoulder, elbow and carpus over the gait cycle
   (0..100 %), mean and spread (one standard deviation) over the strides, left and right;
4. symmetry: left-right symmetry indices and the vertical movement asymmetry of head and
   pelvis;
5. a side-view stick-figure film strip of B and B' at the same eight phases of a stride.
"""

from pathlib import Path

import numpy as np

from ..errors import GaitAnalogyError
from .joint_angles import JOINTS
from .paws import PAW_LABELS, PAW_NAMES
from .report import ROLE_COLOURS

A4 = (8.27, 11.69)  # inches, portrait
ROLES = ("A", "A'", "B", "B'")


def write_report_pdf(path, report: dict) -> Path:
    """Write ``report`` (as :func:`report.make_report` returns it) as a five-page PDF."""
    try:
        from matplotlib.backends.backend_pdf import PdfPages
        from matplotlib.figure import Figure
    except ImportError:
        raise GaitAnalogyError(
            "the PDF report needs matplotlib, which is not installed here; "
            "the JSON report does not"
        ) from None
    motions = {m["role"]: m for m in report["motions"]}
    path = Path(path)
    pages = (_summary_page, _footfall_page, _joint_angle_page, _symmetry_page, _film_page)
    try:
        with PdfPages(path) as pdf:
            for draw in pages:
                figure = Figure(figsize=A4)
                draw(figure, motions, report)
                pdf.savefig(figure)
    except OSError as error:
        raise GaitAnalogyError(f"cannot write the PDF report {path}: {error.strerror}") from None
    return path


def _roles(motions):
    return [role for role in ROLES if role in motions]


def _label(motion):
    return f"{motion['role']}: {motion['name']}"


def _number(value, digits=2, suffix=""):
    return "-" if value is None else f"{value:.{digits}f}{suffix}"


def _ratio(value):
    return "-" if value is None else f"x{value:.2f}"


def _signed(value, digits=2, suffix=""):
    return "-" if value is None else f"{value:+.{digits}f}{suffix}"


def _table(axis, rows, columns, *, colours=None, font=8):
    axis.axis("off")
    table = axis.table(cellText=[r[1:] for r in rows], rowLabels=[r[0] for r in rows],
                       colLabels=columns, loc="upper center", cellLoc="center")
    table.auto_set_font_size(False)
    table.set_fontsize(font)
    table.scale(1.0, 1.25)
    for k, colour in enumerate(colours or ()):
        if colour:
            table[0, k].set_text_props(color=colour, weight="bold")
    return table


def _analogy_line(motions):
    names = [motions[r]["name"] if r in motions else "?" for r in ROLES]
    return f"{names[0]}  :  {names[1]}  ::  {names[2]}  :  {names[3]}"


def _summary_page(figure, motions, report):
    roles = _roles(motions)
    figure.text(0.5, 0.965, "Gait report", ha="center", fontsize=18, weight="bold")
    figure.text(0.5, 0.94, "A : A' :: B : B'", ha="center", fontsize=11)
    figure.text(0.5, 0.92, _analogy_line(motions), ha="center", fontsize=9, wrap=True)
    y = 0.89
    for role in roles:
        m = motions[role]
        used = m.get("frames_used", {})
        figure.text(0.07, y, f"{role:3s} {m['name']}: frames {used.get('first', '?')}-"
                    f"{used.get('last', '?')} ({m['frames']} frames, {m['fps']:g} fps, "
                    f"{m['duration_s']:.2f} s); {m['pattern'] or 'pattern not found'}",
                    fontsize=7, color=ROLE_COLOURS[role], wrap=True)
        y -= 0.022
    changes = report.get("changes", {})
    pairs = [p for p in ("A -> A'", "B -> B'") if p in changes]
    columns = roles + pairs
    rows = [
        ["Speed (m/s)"] + [_number(motions[r]["speed_m_s"]) for r in roles]
        + [_ratio(changes[p]["speed_ratio"]) for p in pairs],
        ["Stride length (m)"] + [_number(motions[r]["stride_length_m"]) for r in roles]
        + [_ratio(changes[p]["stride_length_ratio"]) for p in pairs],
        ["Cadence (strides/min)"] + [_number(motions[r]["cadence_strides_per_min"], 1)
                                     for r in roles]
        + [_ratio(changes[p]["cadence_ratio"]) for p in pairs],
    ]
    for paw in PAW_LABELS:
        rows.append([f"Duty factor {paw}"]
                    + [_number(motions[r]["paws"][paw]["stance_duty_factor"]) for r in roles]
                    + [_signed(changes[p]["stance_duty_factor_difference"].get(paw))
                       for p in pairs])
    joints = list(motions[roles[0]]["joint_angles"])
    for joint in joints:
        kind, side = joint.rsplit("_", 1)
        rows.append([f"ROM {kind} {'left' if side == 'L' else 'right'} (deg)"]
                    + [_number(motions[r]["joint_angles"][joint]["range_deg"], 1)
                       for r in roles]
                    + [_signed(changes[p]["joint_range_difference_deg"].get(joint), 1)
                       for p in pairs])
    axis = figure.add_axes((0.3, 0.08, 0.66, 0.89 - 0.022 * len(roles) - 0.1))
    _table(axis, rows, columns, colours=[ROLE_COLOURS.get(c) for c in columns])
    figure.text(0.07, 0.06, "Changes: x ratio of the second motion to the first; duty factor "
                "and range of motion (ROM) as differences. ROM: range of the mean joint angle "
                "over the gait cycle, in the sagittal plane.", fontsize=7, wrap=True)
    notes = report.get("notes", [])
    if notes:
        figure.text(0.07, 0.035, "Notes: " + " ".join(notes), fontsize=6, wrap=True)


def _footfall_page(figure, motions, _report):
    roles = _roles(motions)
    figure.suptitle("Footfalls (Hildebrand diagrams): stance of each paw over two strides",
                    fontsize=12)
    axes = figure.subplots(len(roles), 1, squeeze=False)[:, 0]
    figure.subplots_adjust(left=0.14, right=0.95, top=0.93, bottom=0.06, hspace=0.45)
    for axis, role in zip(axes, roles, strict=True):
        m = motions[role]
        diagram = m.get("footfall_diagram")
        axis.set_title(_label(m), fontsize=9, color=ROLE_COLOURS[role], loc="left")
        if diagram is None:
            axis.text(0.5, 0.5, "fewer than two left hind touchdowns", ha="center",
                      transform=axis.transAxes)
            continue
        for row, paw in enumerate(PAW_LABELS):
            bars = [(a, b - a) for a, b in diagram["stances_percent"][paw]]
            axis.broken_barh(bars, (row - 0.35, 0.7), color=ROLE_COLOURS[role])
        axis.set_yticks(range(4), [f"{PAW_NAMES[p]} ({p})" for p in PAW_LABELS], fontsize=8)
        axis.invert_yaxis()
        axis.set_xlim(0, 100 * diagram["strides"])
        for k in range(1, int(diagram["strides"]) + 1):
            axis.axvline(100 * k, color="grey", linewidth=0.8, linestyle="--")
        axis.set_xlabel(f"% of the stride (stride {diagram['stride_s']:.2f} s; 0 % at frame "
                        f"{diagram['start_frame']} of the motion)", fontsize=8)
        axis.grid(True, axis="x", alpha=0.3)


def _joint_angle_page(figure, motions, _report):
    roles = _roles(motions)
    figure.suptitle("Joint angles over the gait cycle (sagittal plane): mean and one standard "
                    "deviation", fontsize=11)
    axes = figure.subplots(len(JOINTS), 2, sharex=True)
    figure.subplots_adjust(left=0.1, right=0.97, top=0.93, bottom=0.09, hspace=0.35,
                           wspace=0.25)
    for row, joint in enumerate(JOINTS):
        for col, (side, side_name) in enumerate((("L", "left"), ("R", "right"))):
            axis = axes[row, col]
            name = f"{joint}_{side}"
            for role in roles:
                entry = motions[role]["joint_angles"].get(name, {})
                if entry.get("mean_deg") is None:
                    continue
                mean, sd = np.asarray(entry["mean_deg"]), np.asarray(entry["sd_deg"])
                cycle = np.linspace(0.0, 100.0, mean.size)
                colour = ROLE_COLOURS[role]
                axis.plot(cycle, mean, color=colour, linewidth=1.8 if role == "B'" else 1.2,
                          label=_label(motions[role]))
                axis.fill_between(cycle, mean - sd, mean + sd, color=colour, alpha=0.18,
                                  linewidth=0)
            paw = motions[roles[0]]["joint_angles"].get(name, {}).get("paw", "")
            axis.set_title(f"{joint.capitalize()}, {side_name} ({paw} strides)", fontsize=8)
            axis.tick_params(labelsize=7)
            axis.grid(True, alpha=0.3)
            if col == 0:
                axis.set_ylabel("degrees", fontsize=7)
            if row == len(JOINTS) - 1:
                axis.set_xlabel("% of the gait cycle", fontsize=8)
    handles, labels = axes[0, 0].get_legend_handles_labels()
    figure.legend(handles, labels, loc="lower center", ncol=2, fontsize=7, frameon=False)


def _symmetry_page(figure, motions, _report):
    roles = _roles(motions)
    figure.suptitle("Symmetry: left against right", fontsize=12)
    rows = []
    names = {"stance_time_s": "Stance time", "step_time_s": "Step time",
             "step_length_m": "Step length"}
    for key, title in names.items():
        for pair in ("hind", "fore"):
            rows.append([f"{title} SI, {pair} (%)"] + [
                _signed(motions[r]["symmetry"]["pairs"][pair][key]["symmetry_index_percent"], 1)
                for r in roles])
    for joint in JOINTS:
        rows.append([f"ROM SI, {joint} (%)"] + [
            _signed(motions[r]["symmetry"]["range_of_motion"].get(joint, {}).get(
                "symmetry_index_percent"), 1) for r in roles])
    for part in ("head", "pelvis"):
        for key, title in (("min_diff_mm", "MinDiff"), ("max_diff_mm", "MaxDiff")):
            rows.append([f"{part.capitalize()} {title} (mm)"] + [
                _vertical(motions[r], part, key) for r in roles])
    axis = figure.add_axes((0.32, 0.42, 0.63, 0.5))
    _table(axis, rows, roles, colours=[ROLE_COLOURS[r] for r in roles])
    figure.text(0.07, 0.40, "SI = 100 (left - right) / mean of the two: 0 for a symmetric "
                "gait. Step: from the other paw's touchdown to this paw's. MinDiff, MaxDiff: "
                "the difference of the two minima (maxima) of the height within a stride, the "
                "left paw's half minus the right paw's (head: fore paws, pelvis: hind paws); "
                "measured on symmetric gaits only.", fontsize=7, wrap=True)
    bars = figure.add_axes((0.12, 0.07, 0.83, 0.27))
    width = 0.8 / max(len(roles), 1)
    groups = [("head", "min_diff_mm"), ("head", "max_diff_mm"), ("pelvis", "min_diff_mm"),
              ("pelvis", "max_diff_mm")]
    for k, role in enumerate(roles):
        values = [_vertical_value(motions[role], part, key) for part, key in groups]
        bars.bar(np.arange(len(groups)) + (k - (len(roles) - 1) / 2) * width,
                 [np.nan if v is None else v for v in values], width,
                 color=ROLE_COLOURS[role], label=_label(motions[role]))
    bars.axhline(0, color="black", linewidth=0.8)
    bars.set_xticks(range(len(groups)), ["head MinDiff", "head MaxDiff", "pelvis MinDiff",
                                         "pelvis MaxDiff"], fontsize=8)
    bars.set_ylabel("mm", fontsize=8)
    bars.legend(fontsize=7, frameon=False)
    bars.grid(True, axis="y", alpha=0.3)


def _vertical_value(motion, part, key):
    vertical = motion["symmetry"]["vertical"]
    return None if vertical is None else vertical[part][key]


def _vertical(motion, part, key):
    if motion["symmetry"]["vertical"] is None:
        return "asym. gait"
    return _signed(_vertical_value(motion, part, key), 1)


def _film_page(figure, motions, _report):
    roles = [r for r in ("B", "B'") if r in motions and motions[r].get("stick_figure")]
    figure.suptitle("Film strip: B and B' seen from the left at eight phases of a stride",
                    fontsize=11)
    if not roles:
        figure.text(0.5, 0.5, "no complete left hind stride in B or B'", ha="center")
        return
    strips = {r: motions[r]["stick_figure"] for r in roles}
    points = np.concatenate([np.asarray(s["points_m"]).reshape(-1, 2) for s in strips.values()])
    low, high = np.nanmin(points, axis=0), np.nanmax(points, axis=0)
    margin = 0.05 * (high - low).max()
    phases = len(strips[roles[0]]["phases_percent"])
    axes = figure.subplots(phases, len(roles), squeeze=False)
    figure.subplots_adjust(left=0.08, right=0.97, top=0.93, bottom=0.03, hspace=0.25,
                           wspace=0.05)
    for col, role in enumerate(roles):
        strip = strips[role]
        xy = np.asarray(strip["points_m"])
        parents = strip["parents"]
        for row in range(phases):
            axis = axes[row, col]
            for j, p in enumerate(parents):
                if p >= 0:
                    axis.plot(xy[row, [p, j], 0], xy[row, [p, j], 1],
                              color=ROLE_COLOURS[role], linewidth=1.6)
            axis.plot(xy[row, :, 0], xy[row, :, 1], "o", color="black", markersize=1.5)
            axis.axhline(0, color="grey", linewidth=0.6)
            axis.set_xlim(low[0] - margin, high[0] + margin)
            axis.set_ylim(min(low[1], 0) - margin, high[1] + margin)
            axis.set_aspect("equal")
            axis.set_xticks([])
            axis.set_yticks([])
            if row == 0:
                axis.set_title(_label(motions[role]), fontsize=8, color=ROLE_COLOURS[role])
            if col == 0:
                axis.set_ylabel(f"{strip['phases_percent'][row]:.1f} %", fontsize=8)
