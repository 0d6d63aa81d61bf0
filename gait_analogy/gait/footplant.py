"""Footplants for the footskate cleanup (thesis sec. 3.8, after Kovar, Schreiner and Gleicher 2002).

A paw is *planted* through each of its stances, as :func:`footfalls.find_footfalls` (the one
contact detector, shared with the strides and the report) finds them; each plant's target is
the tip's mean position over the stance: where the cleanup holds the paw. Paw-tip positions are
(frames, 3), Z up, metres.

The rest of the module gives what the cleanup needs around the plants, without Blender: the
influence of each plant's constraint blended in and out (:func:`influence`), the limb chains of
an arbitrary armature (:func:`ik_chains`) and their knees and elbows (:func:`knee_or_elbow`),
holds paced so that a held leg bends and stretches no faster than the animated one
(:func:`paced_stretch`), the direction a knee or elbow bends
(:func:`bend_directions`), how far to lower the root so every target is in reach
(:func:`root_drop`), and the figures the cleanup is judged by: :func:`sliding_speed` over the
plants, and :func:`low_sliding`, which needs no contact detector at all.
"""

from dataclasses import dataclass

import numpy as np
from scipy.ndimage import maximum_filter1d, minimum_filter1d

from ..errors import GaitAnalogyError
from .paws import limb_chains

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


def within_reach(plants: tuple, tip: np.ndarray, top: np.ndarray, reach: float) -> tuple:
    """The plants with the frames at their ends cut where the plant's target is farther than
    ``reach`` (m) from the limb's top joint ``top`` (frames, 3; the hip or shoulder): there the
    leg cannot hold the paw, which is leaving (or not yet on) the ground. Targets are taken
    again over what is left (:func:`plants_of`); a plant out of reach throughout goes."""
    tip, top = _as_positions(tip), _as_positions(top)
    for _ in range(2):  # a shorter plant has its target elsewhere: check it once more
        kept = []
        for plant in plants:
            distance = np.linalg.norm(top[plant.start : plant.stop] - plant.target, axis=1)
            near = np.flatnonzero(distance <= reach)
            if near.size:
                kept.append((plant.start + near[0], plant.start + near[-1] + 1))
        plants = plants_of(kept, tip)
    return plants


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


def influence(plants: tuple, frames: int, blend) -> np.ndarray:
    """Each plant's share of the hold (plants, frames): 1 on the plant, 0 far from it.

    ``blend``: frames over which a hold eases in before and out after its plant (a smooth
    step, zero slope at both ends), one number for all or a (rise, fall) pair per plant (as
    :func:`release_frames` gives). Where two plants of a paw are closer than the fall of the
    first and the rise of the second, the hold passes from one to the other across the whole
    gap: the shares add up to 1 there, and never to more anywhere.
    """
    ramps = np.broadcast_to(np.asarray(blend, dtype=np.int64), (len(plants), 2))
    if (ramps < 0).any():
        raise GaitAnalogyError(f"blend must be 0 frames or more; got {blend}")
    weights = np.zeros((len(plants), frames))
    for i, plant in enumerate(plants):
        weights[i, plant.start : plant.stop] = 1.0
        rise, fall = ramps[i]
        if i > 0 and plant.start - plants[i - 1].stop <= ramps[i - 1][1] + rise:
            rise = 0  # crossed over from the plant before, below
        frame = np.arange(max(plant.start - rise, 0), plant.start)
        weights[i, frame] = _smoothstep((frame - (plant.start - rise - 1)) / (rise + 1))
        following = plants[i + 1] if i + 1 < len(plants) else None
        if following is not None and following.start - plant.stop <= fall + ramps[i + 1][0]:
            gap = following.start - plant.stop
            frame = np.arange(plant.stop, following.start)
            weights[i + 1, frame] = _smoothstep((frame - plant.stop + 1) / (gap + 1))
            weights[i, frame] = 1.0 - weights[i + 1, frame]
            continue
        frame = np.arange(plant.stop, min(plant.stop + fall, frames))
        weights[i, frame] = _smoothstep((plant.stop + fall - frame) / (fall + 1))
    return weights


def release_frames(tip: np.ndarray, plants: tuple, blend: int, frames_per_metre: float):
    """(plants, 2) frames over which each hold eases in and out: ``blend``, or more where the
    paw is held far from where it is animated at the plant's first (last) frame, so that the
    hold moves it back onto its path at no more than 1 / ``frames_per_metre`` metres a frame."""
    tip = _as_positions(tip)
    ramps = np.full((len(plants), 2), int(blend), dtype=np.int64)
    for i, plant in enumerate(plants):
        for k, frame in enumerate((plant.start, plant.stop - 1)):
            away = np.linalg.norm(plant.target[:2] - tip[frame, :2])
            if np.isfinite(away):
                ramps[i, k] = max(blend, int(np.ceil(away * frames_per_metre)))
    return ramps


def held_path(tip: np.ndarray, plants: tuple, weights: np.ndarray) -> np.ndarray:
    """Where each plant holds the paw tip (frames, 3) horizontally, NaN where it is free.

    On a plant: its target. Over the blends the tip keeps moving as animated, shifted by the
    offset it was held by at the plant's first (last) frame, scaled by the influence
    ``weights`` (plants, frames, as :func:`influence` gives; where it passes from one plant
    to the next across a gap, from the one offset to the other): a paw that leaves its plant
    fast leaves with its own speed, never held back and then pulled after it. The height is
    the tip's own (the paw rolls as animated).
    """
    tip = _as_positions(tip)
    shift = np.zeros(tip.shape)
    for plant, w in zip(plants, weights, strict=True):
        offset = np.zeros(tip.shape)
        offset[: plant.start] = plant.target - tip[plant.start]
        offset[plant.start : plant.stop] = plant.target - tip[plant.start : plant.stop]
        offset[plant.stop :] = plant.target - tip[plant.stop - 1]
        shift += w[:, None] * offset
    shift[:, 2] = 0.0
    held = tip + shift
    held[np.sum(weights, axis=0) == 0] = np.nan
    return held


def paced_stretch(top: np.ndarray, path: np.ndarray, tip: np.ndarray, weight: np.ndarray,
                  reach: float, pace: float = 1.0) -> np.ndarray:
    """The held ``path`` (frames, 3) brought nearer the limb's ``top`` joint (the hip or
    shoulder; frames, 3) where holding it would bend or stretch the leg faster than the
    animated leg (``tip``, frames, 3) ever does.

    The leg's bend is measured as the knee angle ``2 arcsin(d / reach)`` of a leg of two equal
    straight parts spanning ``reach`` (m), d the distance from the top to the paw: near full
    stretch a centimetre turns it by tens of degrees, so a paw held still while the hip moves
    on would pop the knee or elbow. The leg as held is the blend, by the hold's influence
    ``weight`` (frames,), of that angle at the held and at the animated distance; where it
    steps by more a frame than ``pace`` times the animated angle's largest step, it is brought
    down to the highest curve below it that steps no more, and the paw raised to the distance
    that gives (see :func:`_at_distance`), as it is where the path is beyond ``reach``;
    elsewhere the path is kept.
    """
    top, path, tip = (_as_positions(a) for a in (top, path, tip))
    weight = np.asarray(weight, dtype=np.float64)
    distance = np.linalg.norm(path - top, axis=1)
    held = _stretch_angle(distance, reach)
    animated = _stretch_angle(np.linalg.norm(tip - top, axis=1), reach)
    step = pace * float(np.nanmax(np.abs(np.diff(animated)), initial=0.0))
    blended = (1 - weight) * animated + weight * held
    paced = _lipschitz_below(blended, step)
    moved = (weight > 1e-6) & (paced < blended - 1e-9)
    angle = (paced[moved] - (1 - weight[moved]) * animated[moved]) / weight[moved]
    wanted = np.minimum(distance, reach)  # never farther than the leg reaches
    wanted[moved] = np.minimum(reach * np.sin(np.radians(np.clip(angle, 0.0, 180.0)) / 2),
                               wanted[moved])
    return _at_distance(top, path, wanted)


def _stretch_angle(distance, reach):
    """Degrees (frames,): the knee angle of a leg of two equal parts spanning ``reach`` (m)
    whose ends are ``distance`` m apart (180 straight)."""
    return np.degrees(2 * np.arcsin(np.clip(distance / reach, 0.0, 1.0)))


def _lipschitz_below(values, step):
    """The highest curve (frames,) at or below ``values`` that changes by at most ``step`` a
    frame: min over s of values[s] + step |t - s|."""
    t = np.arange(len(values)) * step
    forward = t + np.minimum.accumulate(values - t)
    backward = -t + np.minimum.accumulate((values + t)[::-1])[::-1]
    return np.minimum(forward, backward)


def _at_distance(top, path, wanted):
    """``path`` (frames, 3) moved to ``wanted`` (frames,) m from ``top`` (frames, 3): raised
    where it can be, so that the paw stays where it is held on the ground and only rolls up
    (a paw below its top joint is nearer it higher up); drawn along the line to the top where
    raising cannot bring it near enough."""
    along = path - top
    distance = np.linalg.norm(along, axis=1)
    across = np.linalg.norm(along[:, :2], axis=1)
    raised = path.copy()
    raised[:, 2] = top[:, 2] - np.sqrt(np.maximum(wanted**2 - across**2, 0.0))
    drawn = top + along * (wanted / np.maximum(distance, 1e-12))[:, None]
    can = (wanted >= across) & (along[:, 2] < 0)
    moved = np.where(can[:, None], raised, drawn)
    return np.where((np.abs(wanted - distance) > 0)[:, None], moved, path)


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


def ik_chains(names, parents, paws, *, bones: int = CHAIN_BONES) -> dict:
    """The chains the cleanup's IK holds down, paw bone -> bone names from the top to the paw:
    the lowest bones of each paw's limb (:func:`paws.limb_chains`).

    ``names``, ``parents``: the bones (parent index, -1 for a top bone); ``paws``: the four paw
    bones (as :func:`paws.find_paws` finds them); ``bones``: the chain length, the paw
    included, shorter where the limb above the paw branches or ends (a bone with several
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
    children = np.bincount(np.array([p for p in parents if p >= 0], dtype=np.int64),
                           minlength=len(names))
    limbs = limb_chains(parents, {paw: names.index(paw) for paw in paws})
    chains = {}
    for paw in paws:
        limb = limbs[paw][::-1]  # from the paw up
        chain = limb[:1]
        for bone in limb[1:bones]:
            if children[bone] > 1:
                break
            chain.append(bone)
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


def knee_or_elbow(chains: dict) -> dict:
    """Per paw label, the position in its limb chain (bone names, top to paw, as
    :func:`ik_chains` gives them keyed by ``"LH"``, ``"LF"``, ...) of the bone whose head is
    the stifle (hind) or the elbow (fore): the second bone, or the third of a fore chain longer
    than the hind chain of its side, which starts with a scapula (as
    :func:`joint_angles.major_joints` tells them)."""
    middle = {}
    for label, chain in chains.items():
        hind = chains.get(label[0] + "H", chain)
        scapula = label.endswith("F") and len(chain) > len(hind)
        middle[label] = min(1 + scapula, len(chain) - 1)
    return middle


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
        # eased: a moving average of the running maximum (never below the need) against one
        # of the running minimum of the limit (never above it), the limit capped at the most
        # that is needed so that its own steps are no steeper than the lowering's
        width = 2 * blend + 1

        def eased(values):
            padded = np.pad(values, blend, mode="edge")
            return np.convolve(padded, np.full(width, 1.0 / width), mode="valid")

        cap = np.minimum(np.broadcast_to(limit, drop.shape), drop.max())
        drop = np.minimum(eased(maximum_filter1d(drop, width, mode="nearest")),
                          eased(minimum_filter1d(cap, width, mode="nearest")))
    return drop


def _as_positions(tip):
    tip = np.asarray(tip, dtype=np.float64)
    if tip.ndim != 2 or tip.shape[1] != 3:
        raise GaitAnalogyError(f"paw positions must be (frames, 3); got shape {tip.shape}")
    return tip
