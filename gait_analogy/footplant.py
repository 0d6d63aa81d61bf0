"""Footplants for the footskate cleanup (thesis sec. 3.8, after Kovar, Schreiner and Gleicher 2002).

A paw is *planted* through each of its stances, as :func:`footfalls.find_footfalls` (the one
contact detector, shared with the strides and the report) finds them; each plant's target is
the tip's mean position over the stance: where the cleanup holds the paw. Paw-tip positions are
(frames, 3), Z up, metres.

The rest of the module gives what the cleanup needs around the plants, without Blender: the
influence of each plant's constraint blended in and out (:func:`influence`), the limb chains of
an arbitrary armature (:func:`limb_chains`), the direction a knee or elbow bends
(:func:`bend_directions`), how far to lower the root so every target is in reach
(:func:`root_drop`), and the figures the cleanup is judged by: :func:`sliding_speed` over the
plants, and :func:`low_sliding`, which needs no contact detector at all.
"""

from dataclasses import dataclass

import numpy as np
from scipy.ndimage import maximum_filter1d

from .errors import GaitAnalogyError

CHAIN_BONES = 4  # the paw and three bones above it: thigh..rear_paw, upper_arm..front_paw
_STRAIGHT = 1e-4  # a limb bent less than this (m off the root-tip line) gives no bend direction


@dataclass(frozen=True)
class Plant:
    """One footplant: frames ``start`` to ``stop - 1`` (0-based, like a slice) and the target.

    ``target`` is the paw tip's mean world position over the plant, shape (3,), metres.
    """

    start: int
    stop: int
    target: np.ndarray

    @property
    def frames(self) -> int:
        return self.stop - self.start


def frame_ranges(plants: tuple, first: int = 0) -> str:
    """The plants as inclusive frame ranges, numbered from ``first``: "1-38, 62-98"."""
    return ", ".join(f"{first + p.start}-{first + p.stop - 1}" for p in plants) or "none"


def plants_of(stances, tip: np.ndarray) -> tuple:
    """One :class:`Plant` per stance ((start, stop) frame ranges, as
    :meth:`footfalls.Footfalls.stances` gives), its target the tip's (frames, 3) mean position
    over the stance (frames without data left out)."""
    tip = _as_positions(tip)
    return tuple(Plant(int(a), int(b), np.nanmean(tip[a:b], axis=0)) for a, b in stances
                 if np.isfinite(tip[a:b]).all(axis=1).any())


def influence(plants: tuple, frames: int, blend: int) -> np.ndarray:
    """Each plant's constraint influence (plants, frames), 1 on the plant, 0 far from it.

    The influence rises over ``blend`` frames before the plant and falls over ``blend``
    frames after it with a smooth step (zero slope at both ends). Ramps are shortened where
    two plants of the same paw are closer than ``2 * blend`` so they never overlap.
    """
    if blend < 0:
        raise GaitAnalogyError(f"blend must be 0 frames or more; got {blend}")
    weights = np.zeros((len(plants), frames))
    for i, plant in enumerate(plants):
        gap_before = plant.start - plants[i - 1].stop if i > 0 else 2 * blend
        gap_after = plants[i + 1].start - plant.stop if i + 1 < len(plants) else 2 * blend
        before, after = min(blend, gap_before // 2), min(blend, gap_after // 2)
        weights[i, plant.start : plant.stop] = 1.0
        rise = np.arange(max(plant.start - before, 0), plant.start)
        weights[i, rise] = _smoothstep((rise - (plant.start - before - 1)) / (before + 1))
        fall = np.arange(plant.stop, min(plant.stop + after, frames))
        weights[i, fall] = _smoothstep((plant.stop + after - fall) / (after + 1))
    return weights


def _smoothstep(x):
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


def sliding_speed(tip: np.ndarray, fps: float, plants: tuple) -> float:
    """Mean horizontal speed (m/s) of a paw tip (frames, 3) over the frames of ``plants``.

    Finite differences, not smoothed: this is the footskate a viewer sees. NaN without plants.
    """
    tip = _as_positions(tip)
    steps = []
    for plant in plants:
        segment = tip[plant.start : plant.stop, :2]
        steps.append(np.linalg.norm(np.diff(segment, axis=0), axis=1))
    if not steps:
        return float("nan")
    steps = np.concatenate(steps)
    return float(np.nanmean(steps) * fps) if steps.size else float("nan")


def low_sliding(tip: np.ndarray, fps: float, fraction: float = 0.1) -> float:
    """Mean horizontal speed (m/s) of a paw tip (frames, 3) over the runs of frames where it is
    within the lowest ``fraction`` of its height range: a measure of footskate that needs no
    contact detector (runs of one frame give no speed)."""
    tip = _as_positions(tip)
    z = tip[:, 2]
    low = z <= np.nanmin(z) + fraction * (np.nanmax(z) - np.nanmin(z))
    steps = np.linalg.norm(np.diff(tip[:, :2], axis=0), axis=1)[low[1:] & low[:-1]]
    steps = steps[np.isfinite(steps)]
    return float(steps.mean() * fps) if steps.size else float("nan")


def limb_chains(names, parents, paws, *, bones: int = CHAIN_BONES) -> dict:
    """The limb chains to hold down, paw bone -> chain of bone names from the top to the paw.

    ``names``, ``parents``: the bones (parent index, -1 for a top bone); ``paws``: the four paw
    bones (as :func:`paws.find_paws` finds them); ``bones``: the chain length, the paw
    included, shorter where the chain above the paw branches or ends (a bone with several
    children is shared by limbs and never included).
    """
    names = list(names)
    parents = list(parents)
    if len(parents) != len(names):
        raise GaitAnalogyError(f"{len(names)} bone names but {len(parents)} parents")
    unknown = [p for p in paws if p not in names]
    if unknown:
        raise GaitAnalogyError(
            f"no bone named {', '.join(map(repr, unknown))}; the bones are: "
            f"{', '.join(names[:30])}"
        )
    children = [[] for _ in names]
    for i, p in enumerate(parents):
        if p >= 0:
            children[p].append(i)
    chains = {}
    for paw in paws:
        chain = [names.index(paw)]
        while len(chain) < bones:
            parent = parents[chain[-1]]
            if parent < 0 or len(children[parent]) > 1:
                break
            chain.append(parent)
        if len(chain) < 2:
            raise GaitAnalogyError(
                f"paw bone {paw!r} has no parent of its own to bend; IK needs a chain of 2 bones "
                "or more"
            )
        chains[paw] = tuple(names[i] for i in reversed(chain))
    used = [b for chain in chains.values() for b in chain]
    if len(used) != len(set(used)):
        raise GaitAnalogyError(f"the limb chains share bones: {chains}; name other paw bones")
    return chains


def bend_directions(root: np.ndarray, middle: np.ndarray, end: np.ndarray) -> np.ndarray:
    """Unit vectors (frames, 3) from the root-end line towards the middle joint (knee, elbow).

    Frames where the limb is straight take the direction of the nearest bent frame.
    """
    root, middle, end = (np.asarray(a, dtype=np.float64) for a in (root, middle, end))
    axis = end - root
    axis /= np.maximum(np.linalg.norm(axis, axis=1, keepdims=True), 1e-12)
    offset = middle - root
    bend = offset - np.sum(offset * axis, axis=1, keepdims=True) * axis
    length = np.linalg.norm(bend, axis=1)
    bent = np.isfinite(length) & (length > _STRAIGHT)
    if not bent.any():
        raise GaitAnalogyError(
            "the limb is straight on every frame, so the way its knee or elbow bends is unknown"
        )
    frame = np.arange(len(bend))
    unit = bend[bent] / length[bent, None]
    filled = np.stack([np.interp(frame, frame[bent], unit[:, k]) for k in range(3)], axis=1)
    return filled / np.linalg.norm(filled, axis=1, keepdims=True)


def pole_angles(x_axis: np.ndarray, z_axis: np.ndarray, root: np.ndarray, tip: np.ndarray,
                pole: np.ndarray) -> np.ndarray:
    """Blender IK pole angles (frames,) in radians that keep a chain as it is posed.

    Blender's IK turns the chain about the line from its root to its tip until the direction
    ``cos(a) X + sin(a) Z`` of the chain's top bone (its X and Z axes), seen across that line,
    points at the pole. For the posed chain that is the angle with
    ``(X cos a + Z sin a) . n = 0`` and ``(X cos a + Z sin a) . p > 0``, p the pole's direction
    across the line and n the normal of the plane they span. All inputs (frames, 3), world.
    """
    line = np.asarray(tip, dtype=np.float64) - root
    line /= np.linalg.norm(line, axis=1, keepdims=True)
    across = np.asarray(pole, dtype=np.float64) - root
    across -= np.sum(across * line, axis=1, keepdims=True) * line
    normal = np.cross(line, across)
    angle = np.arctan2(-np.sum(x_axis * normal, axis=1), np.sum(z_axis * normal, axis=1))
    up = x_axis * np.cos(angle)[:, None] + z_axis * np.sin(angle)[:, None]
    angle = np.where(np.sum(up * across, axis=1) < 0, angle + np.pi, angle)
    return np.angle(np.exp(1j * angle))  # within (-pi, pi], the range Blender accepts


def joint_angle(above: np.ndarray, at: np.ndarray, below: np.ndarray) -> np.ndarray:
    """The angle (frames,) in degrees at joint ``at`` between the segments to ``above`` and
    ``below`` (each (frames, 3)): 180 for a straight limb."""
    u = np.asarray(above, dtype=np.float64) - at
    v = np.asarray(below, dtype=np.float64) - at
    cos = np.sum(u * v, axis=1) / np.maximum(
        np.linalg.norm(u, axis=1) * np.linalg.norm(v, axis=1), 1e-12)
    return np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))


def root_drop(roots: np.ndarray, targets: np.ndarray, weights: np.ndarray, reach: np.ndarray,
              blend: int, limit=np.inf) -> np.ndarray:
    """How far to lower the root (frames,), m, so each held paw's target is within reach.

    Parameters
    ----------
    roots : (limbs, frames, 3) array
        Each limb chain's top joint (hip, shoulder) per frame, world, m.
    targets : (limbs, frames, 3) array
        The target each limb is held to per frame (NaN where it is free).
    weights : (limbs, frames) array
        The hold's influence; only frames with weight > 0 count.
    reach : (limbs,) array
        The longest distance each chain may span (m).
    blend : int
        The lowering is eased in and out over this many frames, never less than needed.
    limit : float or (frames,) array
        The most the root is lowered (m), on every frame or per frame (so that paws not held
        are not pushed into the floor); a target still out of reach is reached as nearly as the
        chain goes.
    """
    horizontal = np.linalg.norm(roots[..., :2] - targets[..., :2], axis=-1)
    reach = np.asarray(reach, dtype=np.float64)[:, None]
    vertical = np.sqrt(np.maximum(reach**2 - horizontal**2, 0.0))
    above = roots[..., 2] - targets[..., 2]
    need = np.where((weights > 0) & np.isfinite(above), above - vertical, 0.0)
    # A target farther than the reach horizontally cannot be reached by lowering alone;
    # lowering to the target's height brings it closest.
    need = np.where((weights > 0) & (horizontal >= reach), np.maximum(above, 0.0), need)
    drop = np.clip(np.nan_to_num(need, nan=0.0).max(axis=0), 0.0, limit)
    if blend > 0 and drop.any():
        width = 2 * blend + 1
        held = np.pad(maximum_filter1d(drop, width, mode="nearest"), blend, mode="edge")
        drop = np.minimum(np.convolve(held, np.full(width, 1.0 / width), mode="valid"), limit)
    return drop


def _as_positions(tip):
    tip = np.asarray(tip, dtype=np.float64)
    if tip.ndim != 2 or tip.shape[1] != 3:
        raise GaitAnalogyError(f"paw positions must be (frames, 3); got shape {tip.shape}")
    return tip
