"""The gait-lab figures of one motion on any rig: the gait figures, footfalls over two strides,
joint angles over the gait cycle, symmetry, and a side-view stick figure at eight phases.

The input is the motion's points (bone heads and paw tips) as :func:`paws.with_tails` gives
them, with the paws found by :func:`paws.find_paws`. The result is one JSON-ready dict
(numpy arrays inside, see :func:`report.make_report`) with units in the key names: ``_m``
metres, ``_s`` seconds, ``_deg`` degrees, ``_mm`` millimetres, ``_percent`` percent.
"""

import numpy as np

from ..errors import GaitAnalogyError
from . import joint_angles as ja
from . import metrics, symmetry
from .footfall_patterns import footfall_pattern
from .footfalls import Footfalls, find_footfalls
from .landmarks import body_axis, find_trunk, head_and_pelvis
from .paws import PAW_LABELS

FILM_PHASES = 8  # stick figures per stride
DIAGRAM_STRIDES = 2  # strides in the footfall diagram


def analyse_motion(role: str, name: str, positions: np.ndarray, parents, paws: dict,
                   fps: float, *, frames_used: tuple, footfalls: Footfalls | None = None,
                   head: np.ndarray | None = None, pelvis: np.ndarray | None = None,
                   extra: dict | None = None) -> dict:
    """The report entry of one motion.

    Parameters
    ----------
    role, name : str
        "A", "A'", "B" or "B'", and the motion's name.
    positions : (frames, points, 3) array
        World positions in metres, Z-up.
    parents : sequence of int
        Parent index of each point (-1 for the root).
    paws : dict
        LH, LF, RH, RF -> point index.
    fps : float
        Frames per second.
    frames_used : (int, int)
        The first and last frame of the input read (its own frame numbers).
    footfalls : Footfalls, optional
        Found from the paw tips if not given.
    head, pelvis : (frames, 3) arrays, optional
        The points whose vertical movement the symmetry measures (metres); by default
        :func:`landmarks.head_and_pelvis`.
    extra : dict, optional
        More entries for the report (e.g. ``range_of_motion`` of rotation DOFs).
    """
    positions = np.asarray(positions, dtype=np.float64)
    tips = positions[:, [paws[label] for label in PAW_LABELS]]
    if footfalls is None:
        footfalls = find_footfalls(tips, fps)
    trunk = find_trunk(parents, positions, paws)
    if head is None or pelvis is None:
        head, pelvis = head_and_pelvis(parents, positions, paws)
    axis = body_axis(positions[:, trunk.pelvis], positions[:, trunk.thorax])
    figures = metrics.gait_figures(tips, fps, footfalls, body=pelvis)
    try:
        symmetric = footfall_pattern(footfalls).symmetric
    except GaitAnalogyError:
        symmetric = False
    angles = ja.sagittal_angles(positions, ja.major_joints(parents, paws, trunk), trunk)
    cycle = ja.gait_cycle_summary(angles, footfalls)
    return {
        "role": role, "name": name,
        "frames_used": {"first": int(frames_used[0]), "last": int(frames_used[1])},
        "fps": float(fps),
        **figures,
        **(extra or {}),
        "footfall_diagram": footfall_diagram(footfalls),
        "joint_angles": cycle,
        "symmetry": symmetry.gait_symmetry(footfalls, tips, axis, cycle, head=head,
                                           pelvis=pelvis, symmetric=symmetric),
        "stick_figure": stick_figure(positions, parents, footfalls, axis, pelvis),
    }


def footfall_diagram(footfalls: Footfalls, strides: int = DIAGRAM_STRIDES) -> dict:
    """Each paw's stances over ``strides`` strides from a left hind touchdown, as
    ``[start, end]`` in percent of the stride (0..100 * strides): ``{"start_frame",
    "stride_s", "strides", "stances_percent": {paw: [[start, end], ...]}}``; None where the
    left hind does not land twice."""
    down = footfalls.touchdowns("LH")
    if down.size < 2:
        return None
    period = float(np.median(np.diff(down)))
    wanted = strides * period
    # the first touchdown that leaves room for the strides, else one as many strides before
    # the last touchdown (a touchdown's phase, before the motion's first touchdown)
    fits = down[down + wanted <= footfalls.frames - 1]
    start = float(fits[0]) if fits.size else max(float(down[-1]) - wanted, 0.0)
    span = 100.0 * min(wanted, footfalls.frames - 1 - start) / period
    stances = {}
    for paw in PAW_LABELS:
        bars = []
        for a, b in footfalls.stances(paw):
            a, b = 100.0 * (a - start) / period, 100.0 * (b - start) / period
            if b > 0 and a < span:
                bars.append([max(a, 0.0), min(b, span)])
        stances[paw] = bars
    return {"start_frame": int(round(start)), "stride_s": period / footfalls.fps,
            "strides": float(span / 100.0), "stances_percent": stances}


def stick_figure(positions: np.ndarray, parents, footfalls: Footfalls, axis: np.ndarray,
                 pelvis: np.ndarray, phases: int = FILM_PHASES) -> dict:
    """The skeleton seen from its left side at ``phases`` even phases of its first complete
    left hind stride: ``{"phases_percent", "frames", "parents", "points_m": (phases, points, 2)
    forward of the pelvis and above the ground}``; None without a complete stride."""
    down = footfalls.touchdowns("LH")
    if down.size < 2:
        return None
    fractions = np.arange(phases) / phases
    frames = down[0] + fractions * (down[1] - down[0])
    lower = np.floor(frames).astype(int)
    weight = (frames - lower)[:, None, None]
    upper = np.minimum(lower + 1, positions.shape[0] - 1)
    points = (1 - weight) * positions[lower] + weight * positions[upper]
    centre = (1 - weight[:, 0]) * pelvis[lower] + weight[:, 0] * pelvis[upper]
    forward = axis[lower]
    along = np.einsum("kpi,ki->kp", points - centre[:, None], forward)
    up = points[..., 2] - np.nanmin(positions[..., 2])  # above the lowest point of the motion
    return {"phases_percent": 100.0 * fractions, "frames": frames,
            "parents": list(parents), "points_m": np.stack([along, up], axis=-1)}
