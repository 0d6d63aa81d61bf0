"""Footplants for the footskate cleanup (thesis sec. 3.8, after Kovar, Schreiner and Gleicher 2002).

A paw is *planted* while its tip is near the ground and hardly moves. Detection works on the
paw tip's world positions, shape (frames, 3), Z up, metres, with thresholds given as fractions
of the dog's size (its leg length) so that the same settings serve a Chihuahua and a Great
Dane:

- a frame may start a plant when the tip is less than ``height * leg_length`` above the
  ground and moves horizontally slower than ``speed * leg_length`` per second;
- a plant goes on while both stay under ``exit_factor`` times those thresholds (hysteresis,
  so noise near a threshold does not cut a plant into pieces);
- plants shorter than ``min_duration`` seconds are dropped; frames without data (NaN) end a
  plant.

The speed comes from a Savitzky-Golay derivative over about 0.1 s, which keeps marker noise
of a few millimetres from reading as motion. Each plant's target is the tip's mean position
over the plant: where the cleanup holds the paw.

The rest of the module gives what the cleanup needs around the plants, without Blender: the
influence of each plant's constraint blended in and out (:func:`influence`), the limb chains of
an arbitrary armature (:func:`limb_chains`), the direction a knee or elbow bends
(:func:`bend_directions`), how far to lower the root so every target is in reach
(:func:`root_drop`), and the figure the cleanup is judged by (:func:`sliding_speed`).
"""

from dataclasses import dataclass

import numpy as np
from scipy.ndimage import maximum_filter1d
from scipy.signal import savgol_filter

from .errors import GaitAnalogyError
from .skeleton import PAWS
from .strides import lowest_chain_ends, with_tails

CHAIN_BONES = 4  # the paw and three bones above it: thigh..rear_paw, upper_arm..front_paw
_SMOOTHING_S = 0.1  # window of the Savitzky-Golay speed estimate (s)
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


def horizontal_speed(tip: np.ndarray, fps: float) -> np.ndarray:
    """Horizontal speed (frames,) in m/s of a point (frames, 3), smoothed over about 0.1 s.

    NaN where the point or a neighbour within the window is missing.
    """
    tip = _as_positions(tip)
    frames = tip.shape[0]
    window = max(5, int(round(_SMOOTHING_S * fps)) | 1)
    xy = tip[:, :2]
    missing = ~np.isfinite(xy).all(axis=1)
    if frames < window or missing.all():
        velocity = np.gradient(xy, axis=0) if frames > 1 else np.zeros((frames, 2))
    else:
        # Bridge the gaps for the filter, then mark every frame whose window touches one.
        known = np.flatnonzero(~missing)
        frame = np.arange(frames)
        filled = np.stack([np.interp(frame, known, xy[known, k]) for k in range(2)], axis=1)
        velocity = savgol_filter(filled, window, 2, deriv=1, axis=0, mode="interp")
        near_gap = maximum_filter1d(missing.astype(np.uint8), window) > 0
        velocity[near_gap] = np.nan
    return np.hypot(velocity[:, 0], velocity[:, 1]) * fps


def detect_plants(
    tip: np.ndarray,
    fps: float,
    /,
    *,
    leg_length: float,
    height: float = 0.06,
    speed: float = 0.8,
    exit_factor: float = 1.5,
    min_duration: float = 0.08,
    ground: float | None = None,
) -> tuple:
    """The plants of one paw, in frame order.

    Parameters
    ----------
    tip : (frames, 3) array
        The paw tip's world position (m, Z up); NaN rows are frames without data.
    fps : float
        Frame rate (frames/s).
    leg_length : float
        The dog's size (m): the length of the limb, hip to paw tip.
    height, speed : float
        Entry thresholds as fractions of ``leg_length``: height above the ground, and
        horizontal speed per second.
    exit_factor : float
        A plant ends only when height or speed exceeds this multiple of its entry threshold.
    min_duration : float
        Shortest plant kept (s).
    ground : float, optional
        Ground height (m); by default the 5th percentile of the tip's height, so a floor that
        is not at Z = 0 or a marker above the skin does not matter.

    Returns
    -------
    tuple of Plant

    Examples
    --------
    >>> t = np.arange(120) / 60.0
    >>> tip = np.stack([np.where(t < 1, 0.0, t - 1), 0 * t, np.where(t < 1, 0, 0.05)], axis=1)
    >>> [(p.start, p.stop) for p in detect_plants(tip, 60.0, leg_length=0.5)]
    [(0, 60)]
    """
    tip = _as_positions(tip)
    if not fps > 0:
        raise GaitAnalogyError(f"frame rate must be positive; got {fps}")
    if not leg_length > 0:
        raise GaitAnalogyError(f"leg length must be positive (m); got {leg_length}")
    if not (height > 0 and speed > 0 and exit_factor >= 1 and min_duration >= 0):
        raise GaitAnalogyError(
            "plant thresholds must be positive and the exit factor at least 1; got "
            f"height {height}, speed {speed}, exit factor {exit_factor}, "
            f"minimum duration {min_duration}"
        )
    z = tip[:, 2]
    if not np.isfinite(z).any():
        return ()
    if ground is None:
        ground = float(np.nanpercentile(z, 5))
    above = z - ground
    moving = horizontal_speed(tip, fps)
    known = np.isfinite(above) & np.isfinite(moving)
    h_in, v_in = height * leg_length, speed * leg_length
    enter = known & (above < h_in) & (moving < v_in)
    stay = known & (above < h_in * exit_factor) & (moving < v_in * exit_factor)
    runs = []
    start = None
    for frame in range(len(z)):
        if start is None:
            if enter[frame]:
                start = frame
        elif not stay[frame]:
            runs.append((start, frame))
            start = None
    if start is not None:
        runs.append((start, len(z)))
    shortest = max(1, int(np.ceil(min_duration * fps)))
    return tuple(
        Plant(a, b, np.nanmean(tip[a:b], axis=0)) for a, b in runs if b - a >= shortest
    )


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


def limb_chains(names, parents, heads, tails, *, paws=None, bones: int = CHAIN_BONES) -> dict:
    """The limb chains to hold down, paw bone -> chain of bone names from the top to the paw.

    Parameters
    ----------
    names : sequence of str
        Bone names.
    parents : sequence of int
        Parent index of each bone, -1 for a top bone.
    heads, tails : (bones, 3) arrays
        Rest positions of each bone's head and tail (m, Z up).
    paws : sequence of str, optional
        The paw bones. Without it: the canine skeleton's paws if the names have them, else
        the four chain-ending bones whose tails are lowest at rest
        (:func:`strides.lowest_chain_ends`, toes of one foot counting as one).
    bones : int
        Chain length, the paw included; shorter where the chain above the paw branches or
        ends (a bone with several children is shared by limbs and never included).
    """
    names = list(names)
    parents = list(parents)
    if len(parents) != len(names):
        raise GaitAnalogyError(f"{len(names)} bone names but {len(parents)} parents")
    children = [[] for _ in names]
    for i, p in enumerate(parents):
        if p >= 0:
            children[p].append(i)
    if paws:
        paws = [p.strip() for p in paws if p.strip()]
        unknown = [p for p in paws if p not in names]
        if unknown:
            raise GaitAnalogyError(
                f"no bone named {', '.join(map(repr, unknown))}; "
                f"the bones are: {', '.join(names[:30])}"
            )
    elif all(p in names for p in PAWS):
        paws = list(PAWS)
    else:
        points, point_parents, positions = with_tails(names, parents, np.asarray(heads)[None],
                                                      np.asarray(tails)[None])
        ends = lowest_chain_ends(points, point_parents, positions)
        paws = [names[point_parents[end]] for end in sorted(ends)]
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
              blend: int) -> np.ndarray:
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
    """
    horizontal = np.linalg.norm(roots[..., :2] - targets[..., :2], axis=-1)
    reach = np.asarray(reach, dtype=np.float64)[:, None]
    vertical = np.sqrt(np.maximum(reach**2 - horizontal**2, 0.0))
    above = roots[..., 2] - targets[..., 2]
    need = np.where((weights > 0) & np.isfinite(above), above - vertical, 0.0)
    # A target farther than the reach horizontally cannot be reached by lowering alone;
    # lowering to the target's height brings it closest.
    need = np.where((weights > 0) & (horizontal >= reach), np.maximum(above, 0.0), need)
    drop = np.maximum(np.nan_to_num(need, nan=0.0).max(axis=0), 0.0)
    if blend > 0 and drop.any():
        width = 2 * blend + 1
        held = np.pad(maximum_filter1d(drop, width, mode="nearest"), blend, mode="edge")
        drop = np.convolve(held, np.full(width, 1.0 / width), mode="valid")
    return drop


def _as_positions(tip):
    tip = np.asarray(tip, dtype=np.float64)
    if tip.ndim != 2 or tip.shape[1] != 3:
        raise GaitAnalogyError(f"paw positions must be (frames, 3); got shape {tip.shape}")
    return tip
