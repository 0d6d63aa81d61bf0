"""Gait figures of one motion: speed, stride length, cadence, duty factors, range of motion.

All results are plain dicts of floats, ints, strings and None (JSON-serialisable). Units are in
the key names: ``_m`` metres, ``_s`` seconds, ``_m_s`` metres per second, ``_deg`` degrees.
A stride is the time from one touchdown of a paw to its next; figures per paw are averaged
over that paw's complete strides, and are None for a paw with fewer than two touchdowns.
"""

import numpy as np

from ..errors import GaitAnalogyError
from ..motion import Motion
from .footfall_patterns import footfall_pattern
from .footfalls import Footfalls, find_footfalls
from .paws import PAW_LABELS, limb_chains

# Major joints of the canine skeleton: the bone whose rotation is the joint's motion.
CANINE_JOINTS = {
    "hip": "thigh", "stifle": "shin", "hock": "hock",
    "shoulder": "upper_arm", "elbow": "forearm", "carpus": "metacarpus",
}
FLEXION = "rot_y"  # flexion/extension: rotation about the world-aligned frames' lateral axis


def gait_figures(
    paw_tips: np.ndarray,
    fps: float,
    footfalls: Footfalls | None = None,
    *,
    body: np.ndarray | None = None,
) -> dict:
    """Speed, stride length, cadence and duty factors of a motion.

    Parameters
    ----------
    paw_tips : (frames, 4, 3) array
        Paw-tip positions (metres, Z-up), LH, LF, RH, RF.
    fps : float
        Frames per second.
    footfalls : Footfalls, optional
        Found with :func:`footfalls.find_footfalls` if not given.
    body : (frames, 3) array, optional
        A point that travels with the dog (e.g. the root, metres); by default the paws' mean.

    Returns
    -------
    dict with ``speed_m_s`` (body travel between the first and last left hind touchdown, or
    over the whole motion), ``stride_length_m`` (distance a paw travels from one touchdown to
    its next) and ``stride_period_s``, medians over all paws' strides (one odd stride does
    not move them), ``cadence_strides_per_min``,
    ``pattern`` (a sentence, or None when it cannot be told), and ``paws``: per paw label
    ``strides``, ``stride_length_m``, ``stride_period_s``, ``stance_duty_factor`` (stance time
    over stride time) and ``swing_duty_factor`` (1 - stance).
    """
    tips = np.asarray(paw_tips, dtype=np.float64)
    if footfalls is None:
        footfalls = find_footfalls(tips, fps)
    if footfalls.frames != tips.shape[0]:
        raise GaitAnalogyError(
            f"footfalls cover {footfalls.frames} frames but the paws {tips.shape[0]}"
        )
    centre = np.nanmean(tips, axis=1) if body is None else np.asarray(body, dtype=np.float64)
    paws, lengths, periods = {}, [], []
    for p, label in enumerate(PAW_LABELS):
        down = footfalls.touchdowns(label)
        planted = tips[down, p, :2]
        length = np.linalg.norm(np.diff(planted, axis=0), axis=1)
        period = np.diff(down) / fps
        stance = footfalls.contact[down[0]: down[-1], p].mean() if down.size > 1 else None
        lengths += list(length[np.isfinite(length)])
        periods += list(period)
        paws[label] = {
            "strides": int(max(down.size - 1, 0)),
            "stride_length_m": _mean(length),
            "stride_period_s": _mean(period),
            "stance_duty_factor": None if stance is None else float(stance),
            "swing_duty_factor": None if stance is None else float(1.0 - stance),
        }
    period = _median(periods)
    try:
        pattern = footfall_pattern(footfalls).describe()
    except GaitAnalogyError:
        pattern = None
    return {
        "frames": int(tips.shape[0]),
        "duration_s": float(tips.shape[0] / fps),
        "speed_m_s": _speed(centre, footfalls.touchdowns("LH"), fps),
        "stride_length_m": _median(lengths),
        "stride_period_s": period,
        "cadence_strides_per_min": None if period is None else 60.0 / period,
        "pattern": pattern,
        "paws": paws,
    }


def _mean(values):
    values = np.asarray(values, dtype=np.float64)
    values = values[np.isfinite(values)]
    return float(values.mean()) if values.size else None


def _median(values):
    return float(np.median(values)) if len(values) else None


def _speed(centre, touchdowns, fps):
    """Horizontal speed (m/s) of ``centre`` between two frames of the same stride phase."""
    first, last = (touchdowns[0], touchdowns[-1]) if touchdowns.size > 1 else (
        0, centre.shape[0] - 1)
    travel = np.linalg.norm(centre[last, :2] - centre[first, :2])
    return float(travel * fps / (last - first)) if last > first else None


def canine_rom_dofs() -> dict:
    """``{"hip_L": "thigh_L.rot_y", ...}``: the flexion/extension DOF of each major joint."""
    return {
        f"{joint}_{side}": f"{bone}_{side}.{FLEXION}"
        for side in ("L", "R")
        for joint, bone in CANINE_JOINTS.items()
    }


def limb_rom_dofs(motion: Motion, joint_names, chains: dict) -> dict:
    """For any skeleton: ``{"LH thigh_L": "thigh_L.rot_y", ...}``, for each joint of each limb
    chain (see :func:`paws.limb_chains`) that has rotation DOFs in ``motion``, the one
    with the largest range over the motion."""
    dofs = {}
    for label, chain in chains.items():
        for j in chain:
            joint = joint_names[j]
            names = [f"{joint}.{c}" for c in ("rot_x", "rot_y", "rot_z")
                     if f"{joint}.{c}" in motion.dof_names]
            if names:
                ranges = [np.ptp(motion.curve(n)) for n in names]
                dofs[f"{label} {joint}"] = names[int(np.argmax(ranges))]
    return dofs


def major_joint_dofs(motion: Motion, joint_names, parents, paws: dict) -> dict:
    """The DOFs whose range of motion a report shows: :func:`canine_rom_dofs` where the
    motion has them all, else :func:`limb_rom_dofs` of the limbs of ``paws`` (label -> joint
    index into ``joint_names``, as :func:`paws.find_paws` gives)."""
    canine = canine_rom_dofs()
    if all(name in motion.dof_names for name in canine.values()):
        return canine
    return limb_rom_dofs(motion, joint_names, limb_chains(parents, paws))


def range_of_motion(motion: Motion, dofs: dict) -> dict:
    """``{label: {"dof", "min_deg", "max_deg", "range_deg"}}`` over the whole motion, for
    ``dofs`` ``{label: DOF name}`` (e.g. :func:`canine_rom_dofs`)."""
    result = {}
    for label, name in dofs.items():
        curve = motion.curve(name)
        result[label] = {
            "dof": name,
            "min_deg": float(np.min(curve)),
            "max_deg": float(np.max(curve)),
            "range_deg": float(np.ptp(curve)),
        }
    return result
