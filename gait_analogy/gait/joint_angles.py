"""Joint angles as gait labs report them: hip, stifle, hock, shoulder, elbow and carpus of
both sides, in the body's sagittal plane, on any rig, and over the gait cycle.

A joint's angle is the angle at the joint between the segments to its proximal and distal
neighbours, seen from the side (projected on the vertical plane through the trunk's axis), in
degrees, 180 for a straight limb, measured on the side where the joint closes (so that its
mean is under 180) and continuous through 180 when a joint overextends. The joints are chosen
by structure (see :func:`major_joints`), so the same joints are measured on every motion of a
skeleton.
"""

import numpy as np

from ..errors import GaitAnalogyError
from . import paws as pw
from .footfalls import Footfalls
from .landmarks import Trunk, body_axis

JOINTS = ("hip", "stifle", "hock", "shoulder", "elbow", "carpus")
SIDES = ("L", "R")
CYCLE_SAMPLES = 101  # 0, 1, ..., 100 % of the gait cycle


def major_joints(parents, paws: dict, trunk: Trunk) -> dict:
    """``{"hip_L": (proximal, joint, distal), ...}``: three point indices per joint and side.

    Along a hind limb (points from the hip to the paw's tip) the first three joints are the
    hip, stifle and hock; the hip's proximal segment is the trunk (towards the thorax). Along a
    fore limb, a limb with more points than the hind limb starts with a scapula, whose far end
    is the shoulder; without one the shoulder's proximal segment is the trunk (towards the
    pelvis). Then come the elbow and the carpus.
    """
    chains = pw.limb_chains(parents, paws)
    joints = {}
    for side in SIDES:
        hind, fore = chains[f"{side}H"], chains[f"{side}F"]
        scapula = 1 if len(fore) > len(hind) else 0
        if len(hind) < 4 or len(fore) < 4 + scapula:
            raise GaitAnalogyError(
                f"the {'left' if side == 'L' else 'right'} limbs have {len(hind)} and "
                f"{len(fore)} points from the trunk to the paw's tip; the joint angles need "
                "at least hip, stifle, hock and paw, and shoulder, elbow, carpus and paw"
            )
        joints[f"hip_{side}"] = (trunk.thorax, hind[0], hind[1])
        joints[f"stifle_{side}"] = (hind[0], hind[1], hind[2])
        joints[f"hock_{side}"] = (hind[1], hind[2], hind[3])
        shoulder_from = fore[0] if scapula else trunk.pelvis
        joints[f"shoulder_{side}"] = (shoulder_from, fore[scapula], fore[scapula + 1])
        joints[f"elbow_{side}"] = tuple(fore[scapula: scapula + 3])
        joints[f"carpus_{side}"] = tuple(fore[scapula + 1: scapula + 4])
    return {f"{joint}_{side}": joints[f"{joint}_{side}"] for joint in JOINTS for side in SIDES}


def sagittal_angles(positions: np.ndarray, joints: dict, trunk: Trunk) -> dict:
    """``{joint: (frames,) angle in degrees}`` for ``joints`` as :func:`major_joints` gives,
    from point positions (frames, points, 3) in metres, Z-up."""
    positions = np.asarray(positions, dtype=np.float64)
    axis = body_axis(positions[:, trunk.pelvis], positions[:, trunk.thorax])
    angles = {}
    for name, (proximal, joint, distal) in joints.items():
        u = positions[:, proximal] - positions[:, joint]
        v = positions[:, distal] - positions[:, joint]
        turn = (np.arctan2(u[:, 2], np.einsum("fi,fi->f", u, axis))
                - np.arctan2(v[:, 2], np.einsum("fi,fi->f", v, axis)))
        angle = np.degrees(np.unwrap(np.mod(turn, 2 * np.pi)))
        # measured on the side where the joint closes (its flexor side): mean under 180
        angles[name] = 360.0 - angle if np.mean(angle) > 180.0 else angle
    return angles


def reference_paw(joint: str) -> str:
    """The paw whose strides make a joint's gait cycle: ``"hip_L"`` -> ``"LH"``."""
    kind, side = joint.rsplit("_", 1)
    return side + ("H" if kind in ("hip", "stifle", "hock") else "F")


def cycles(curve: np.ndarray, touchdowns: np.ndarray, samples: int = CYCLE_SAMPLES):
    """A curve (frames,) cut at touchdowns into strides and resampled over 0..100 % of each:
    (strides, samples), empty (0, samples) with fewer than two touchdowns."""
    curve = np.asarray(curve, dtype=np.float64)
    down = np.asarray(touchdowns, dtype=int)
    out = np.empty((max(down.size - 1, 0), samples))
    frames = np.arange(curve.size)
    for k, (start, stop) in enumerate(zip(down[:-1], down[1:], strict=True)):
        out[k] = np.interp(np.linspace(start, stop, samples), frames, curve)
    return out


def gait_cycle_summary(angles: dict, footfalls: Footfalls) -> dict:
    """Per joint: ``{"paw", "strides", "mean_deg" (101,), "sd_deg" (101,), "min_deg",
    "max_deg", "range_deg"}`` over the complete strides of its limb's paw; the range is that of
    the mean cycle (None without a complete stride)."""
    summary = {}
    for name, curve in angles.items():
        paw = reference_paw(name)
        strides = cycles(curve, footfalls.touchdowns(paw))
        entry = {"paw": paw, "strides": int(strides.shape[0])}
        if strides.shape[0]:
            mean = strides.mean(axis=0)
            entry.update(mean_deg=mean, sd_deg=strides.std(axis=0),
                         min_deg=float(mean.min()), max_deg=float(mean.max()),
                         range_deg=float(np.ptp(mean)))
        else:
            entry.update(mean_deg=None, sd_deg=None, min_deg=None, max_deg=None,
                         range_deg=None)
        summary[name] = entry
    return summary
