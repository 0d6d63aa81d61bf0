"""Strides: footfalls from paw trajectories, the paws of any armature, footfall patterns,
stride phase, and the matching of frame ranges between motions of different lengths.

Conventions:

- Paws come in the order ``PAW_LABELS`` = LH, LF, RH, RF (left hind, left fore, right hind,
  right fore); paw trajectories are arrays (frames, 4, 3) of paw-tip positions in metres,
  Z-up, in that order.
- Frames are 0-based indices; a range is ``(start, stop)`` like a slice (``stop`` excluded).
- A stride runs from one touchdown of a reference paw (LH unless told) to its next one. The
  stride phase of a frame is a real number that counts strides: 0 at the reference paw's first
  touchdown in the motion, 1 at its second, and so on (negative before the first); its
  fractional part is the phase within the stride, 0..1.
"""

from dataclasses import dataclass

import numpy as np
from scipy.ndimage import gaussian_filter1d

from . import skeleton as sk
from .errors import GaitAnalogyError
from .motion import Motion

PAW_LABELS = ("LH", "LF", "RH", "RF")
PAW_NAMES = {
    "LH": "left hind", "LF": "left fore", "RH": "right hind", "RF": "right fore",
}
_SMOOTH_S = 0.02  # Gaussian smoothing of paw trajectories before detection (s)
_MIN_VALID = 0.5  # fraction of frames a paw must have data in
_PHASE_TOLERANCE = 0.12  # stride fraction within which two phase lags count as equal
_COMPATIBLE_LAG = 0.2  # stride fraction by which compatible patterns' lags may differ


def _paw_index(paw) -> int:
    if isinstance(paw, str):
        if paw not in PAW_LABELS:
            raise GaitAnalogyError(f"unknown paw {paw!r}; paws are {', '.join(PAW_LABELS)}")
        return PAW_LABELS.index(paw)
    return int(paw)


@dataclass(frozen=True)
class Footfalls:
    """Which paws are planted on which frames.

    ``contact`` is a boolean array (frames, 4), True where the paw (LH, LF, RH, RF) is in
    stance; ``fps`` the frame rate (frames per second).
    """

    contact: np.ndarray
    fps: float

    @property
    def frames(self) -> int:
        return self.contact.shape[0]

    def touchdowns(self, paw) -> np.ndarray:
        """Frames (int array) that begin a stance of ``paw`` (a label or 0..3) after frame 0."""
        c = self.contact[:, _paw_index(paw)]
        return np.flatnonzero(c[1:] & ~c[:-1]) + 1

    def liftoffs(self, paw) -> np.ndarray:
        """Frames (int array) that begin a swing of ``paw`` after frame 0."""
        c = self.contact[:, _paw_index(paw)]
        return np.flatnonzero(~c[1:] & c[:-1]) + 1

    def stances(self, paw) -> list:
        """(start, stop) frame ranges of the stances of ``paw``, cut at the motion's ends."""
        return [(int(a), int(b)) for a, b in _runs(self.contact[:, _paw_index(paw)])]


def paw_tips(skeleton: sk.Skeleton, motion: Motion, paws: tuple = sk.PAWS) -> np.ndarray:
    """World positions (frames, 4, 3) in metres of the end sites of ``paws`` (LH, LF, RH, RF
    joints; by default the canine skeleton's), by forward kinematics."""
    positions, rotations = sk.forward_kinematics(skeleton, motion)
    ends = sk.end_positions(skeleton, positions, rotations)
    return np.stack([ends[paw] for paw in paws], axis=1)


def find_footfalls(
    paw_tips: np.ndarray,
    fps: float,
    *,
    size: float | None = None,
    min_stance: float = 0.04,
    min_swing: float = 0.08,
) -> Footfalls:
    """Find when each paw is planted, from its height and horizontal speed.

    Parameters
    ----------
    paw_tips : (frames, 4, 3) array
        Paw-tip positions (metres, Z-up), paws in the order LH, LF, RH, RF. NaN marks a gap;
        gaps are bridged linearly (each paw needs data in at least half the frames).
    fps : float
        Frames per second.
    size : float, optional
        A length for the dog's size (metres): the thresholds scale with it. By default the
        median distance between the hind and fore paw of a side (about the trunk's length).
    min_stance, min_swing : float
        Shortest stance and swing (seconds, never under 2 frames); shorter ones are noise:
        short swings are merged into the stances around them, then short stances dropped,
        also at the motion's ends (so no touchdown or lift-off is placed on a few frames
        there that cannot be told apart).

    Returns
    -------
    Footfalls

    A paw counts as landing when it is low and slow and as lifting when it is high or fast
    (hysteresis). Low and high are 4 % and 8 % of ``size`` above the paw's own ground level
    (its median height over its slowest 30 % of frames), or a quarter and a half of its usual
    clearance (the 95th percentile) if that is more; slow and fast are 0.2 and 0.4 ``size``/s
    plus a quarter and a half of the dog's speed, or a quarter and a half of the way from the
    paw's slow to its fast speeds (10th and 90th percentiles) if that is more. A paw whose
    ground level is more than 8 % of ``size`` above the lowest paw's never lands (a limb
    carried). Each stance's ends are then moved to where the paw, for at least ``min_swing``,
    leaves the position it had at its slowest frame near that end by more than 1.5 % of
    ``size`` (or 4.5 standard deviations of the noise left on the lightly smoothed tips, if that
    is more; plus the drift of a paw that slides), so that the stance and swing durations do
    not depend on the thresholds. Made for overground walks (on a treadmill the paws do not
    stop).
    """
    tips = _checked_tips(paw_tips, fps)
    frames = tips.shape[0]
    sigma = _SMOOTH_S * fps
    smooth = _smooth(tips, sigma)
    if size is None:
        size = _body_length(smooth)
    if not size > 0:
        raise GaitAnalogyError(f"the dog's size must be a positive length; got {size}")
    duration = (frames - 1) / fps
    speed = float(np.linalg.norm(smooth[-1, :, :2].mean(0) - smooth[0, :, :2].mean(0)) / duration)
    horizontal = np.linalg.norm(np.gradient(smooth[:, :, :2], axis=0) * fps, axis=2)
    noise = _raw_noise(tips, smooth, sigma)
    # The stance ends are placed on lightly smoothed tips: heavy smoothing drags a fast paw's
    # approach into its planted frames.
    fine_sigma = 0.75 * sigma
    fine = _smooth(tips, fine_sigma)
    noise *= _gain(fine_sigma)
    # Ground level: the paw's height where it is slowest (its plants), not its lowest point, so
    # a paw that dips below the floor in swing (an edited or synthesized motion) still lands.
    slowest = horizontal <= np.percentile(horizontal, 30, axis=0)
    ground = np.array([np.median(smooth[slowest[:, p], p, 2]) for p in range(4)])
    min_frames = max(2, int(round(min_stance * fps)))
    min_swing_frames = max(2, int(round(min_swing * fps)))
    contact = np.zeros((frames, 4), dtype=bool)
    for p in range(4):
        if ground[p] - ground.min() > 0.08 * size:
            continue
        height = smooth[:, p, 2] - ground[p]
        clearance = np.percentile(height, 95)
        slow, fast = np.percentile(horizontal[:, p], [10, 90])
        thresholds = (
            max(0.04 * size, 0.25 * clearance),
            max(0.08 * size, 0.5 * clearance),
            max(0.2 * size + 0.25 * speed, slow + 0.25 * (fast - slow)),
            max(0.4 * size + 0.5 * speed, slow + 0.5 * (fast - slow)),
        )
        coarse = _hysteresis(height, horizontal[:, p], *thresholds)
        tolerance = max(0.015 * size, 4.5 * noise[p])
        refined = _refine(coarse, fine[:, p], horizontal[:, p], tolerance,
                          (min_frames, min_swing_frames))
        merged = ~_drop_short(~refined, min_swing_frames, ends=True)
        contact[:, p] = _drop_short(merged, min_frames, ends=True)
    return Footfalls(contact, float(fps))


def _checked_tips(paw_tips, fps):
    tips = np.array(paw_tips, dtype=np.float64)
    if tips.ndim != 3 or tips.shape[1:] != (4, 3):
        raise GaitAnalogyError(
            f"paw trajectories must be (frames, 4, 3) for LH, LF, RH, RF; got {tips.shape}"
        )
    if not fps > 0:
        raise GaitAnalogyError(f"frame rate must be positive; got {fps}")
    if tips.shape[0] < 3:
        raise GaitAnalogyError(f"footfalls need at least 3 frames; got {tips.shape[0]}")
    frame_numbers = np.arange(tips.shape[0])
    for p, label in enumerate(PAW_LABELS):
        valid = np.all(np.isfinite(tips[:, p]), axis=1)
        if valid.mean() < _MIN_VALID:
            raise GaitAnalogyError(
                f"the {PAW_NAMES[label]} paw ({label}) has data in only {valid.sum()} of "
                f"{tips.shape[0]} frames; footfalls need at least half"
            )
        for axis in range(3):
            tips[~valid, p, axis] = np.interp(
                frame_numbers[~valid], frame_numbers[valid], tips[valid, p, axis]
            )
    return tips


def _smooth(tips, sigma):
    """Gaussian smoothing over frames (sigma in frames; none under half a frame)."""
    return gaussian_filter1d(tips, sigma, axis=0, mode="nearest") if sigma >= 0.5 else tips


def _raw_noise(tips, smooth, sigma):
    """Standard deviation (m, per axis) of white noise on the tips, (4,).

    From the residual ``tips - smooth`` (the median length of a 3-D Gaussian vector is 1.54
    sigma; white noise of deviation s leaves s * |d - w| in the residual, d the unit impulse
    and w the filter's kernel).
    """
    residual = np.median(np.linalg.norm(tips - smooth, axis=2), axis=0) / 1.54
    if sigma < 0.5:
        return residual
    impulse = _impulse(sigma)
    return residual / np.linalg.norm(impulse - gaussian_filter1d(impulse, sigma))


def _impulse(sigma):
    impulse = np.zeros(int(8 * max(sigma, 1.0)) * 2 + 1)
    impulse[impulse.size // 2] = 1.0
    return impulse


def _gain(sigma):
    """By how much a Gaussian filter of ``sigma`` frames scales white noise's deviation."""
    return float(np.linalg.norm(gaussian_filter1d(_impulse(sigma), sigma))) if sigma >= 0.5 else 1.0


def _body_length(tips):
    """Median distance (m) between the hind and the fore paw of each side."""
    left = np.linalg.norm(tips[:, 0] - tips[:, 1], axis=1)
    right = np.linalg.norm(tips[:, 2] - tips[:, 3], axis=1)
    size = float(np.median(np.concatenate([left, right])))
    if not size > 1e-3:
        raise GaitAnalogyError(
            "the hind and fore paws are at the same place; are these really four paws?"
        )
    return size


def _hysteresis(height, speed, h_on, h_off, v_on, v_off):
    """Coarse stance (frames,) bool: enter when low and slow, leave when high or fast."""
    contact = np.zeros(height.shape, dtype=bool)
    state = height[0] < 0.5 * (h_on + h_off) and speed[0] < 0.5 * (v_on + v_off)
    for i, (h, v) in enumerate(zip(height, speed, strict=True)):
        if state and (h > h_off or v > v_off):
            state = False
        elif not state and h < h_on and v < v_on:
            state = True
        contact[i] = state
    return contact


def _runs(mask):
    """(start, stop) ranges of the True runs of a boolean array."""
    padded = np.concatenate([[False], mask, [False]]).astype(np.int8)
    edges = np.flatnonzero(np.diff(padded))
    return list(zip(edges[::2], edges[1::2], strict=True))


def _refine(coarse, position, speed, tolerance, min_frames):
    """Stances whose ends are where the paw leaves its planted position by ``tolerance`` (m).

    The planted position at each end of a coarse stance is where the paw was at its slowest
    frame in that third of the stance; a paw that slides while planted may drift from it at
    the rate it moves from one of those frames to the other. Only an excursion as long as the
    shortest swing ends a stance (shorter ones are noise). ``min_frames``: the shortest
    stance and swing, in frames.
    """
    frames = coarse.shape[0]
    refined = np.zeros(frames, dtype=bool)
    runs = _runs(coarse)
    floor = 0
    for k, (start, stop) in enumerate(runs):
        ceiling = runs[k + 1][0] if k + 1 < len(runs) else frames
        start = max(start, floor)
        if stop <= start:
            continue
        third = max(1, (stop - start) // 3)
        first = start + int(np.argmin(speed[start: start + third]))
        last = stop - third + int(np.argmin(speed[stop - third: stop]))
        drift = np.linalg.norm(position[last] - position[first]) / max(last - first, 1)
        window = (position[floor:ceiling], np.arange(floor, ceiling), tolerance, drift)
        # The plant: the median over a few frames from the slowest one inwards (less noisy).
        stance, swing = min_frames
        plant = np.median(position[first: min(first + stance, stop)], axis=0)
        before = _away(window, plant, first, swing)[: first - floor][::-1]
        touchdown = first - (int(np.argmax(before)) if before.any() else before.size)
        plant = np.median(position[max(last + 1 - stance, start): last + 1], axis=0)
        after = _away(window, plant, last, swing)[last - floor + 1:]
        liftoff = last + 1 + (int(np.argmax(after)) if after.any() else after.size)
        refined[touchdown:liftoff] = True
        floor = liftoff
    return refined


def _away(window, plant, frame, min_frames):
    """Frames of ``window`` where the paw is off ``plant`` (placed at ``frame``), (frames,)."""
    positions, numbers, tolerance, drift = window
    allowed = tolerance + drift * np.abs(numbers - frame)
    return _drop_short(np.linalg.norm(positions - plant, axis=1) > allowed, min_frames)


def _drop_short(mask, min_frames, *, ends=False):
    """``mask`` without True runs shorter than ``min_frames``; runs touching an end of the
    mask stay unless ``ends``."""
    out = mask.copy()
    for start, stop in _runs(mask):
        inside = start > 0 and stop < mask.shape[0]
        if stop - start < min_frames and (ends or inside):
            out[start:stop] = False
    return out


# --- which bones are the paws ---------------------------------------------------------------


def find_paws(
    names, parents, positions: np.ndarray, *, up=(0.0, 0.0, 1.0), override: dict | None = None
) -> dict:
    """The four paws of an armature: ``{"LH": joint index, "LF": ..., "RH": ..., "RF": ...}``.

    Parameters
    ----------
    names : sequence of str
        Joint (bone) names; may include end points such as bone tails.
    parents : sequence of int
        Parent index of each joint, -1 for a root.
    positions : (frames, joints, 3) array
        World positions of the joints over the motion (metres).
    up : 3-vector
        The up axis of the world.
    override : dict, optional
        ``{"LH": name, "LF": name, "RH": name, "RF": name}``: use these joints as they are
        (a bone whose tail :func:`with_tails` added stands for that tail).

    The paws are the four chain ends (joints without children) nearest the ground; chain ends
    closer together than 8 % of the skeleton's extent count as one paw (toes of one foot), the
    lowest standing for it. Fore and hind come from the direction of travel (or, when the body
    stays in place, from the paws moving backwards relative to the body while planted),
    left and right from the up axis.
    """
    names = list(names)
    if override is not None:
        return _paws_by_name(names, override)
    positions = np.asarray(positions, dtype=np.float64)
    if positions.ndim != 3 or positions.shape[1:] != (len(names), 3):
        raise GaitAnalogyError(
            f"joint positions must be (frames, {len(names)}, 3); got {positions.shape}"
        )
    up = np.asarray(up, dtype=np.float64) / np.linalg.norm(up)
    chosen = lowest_chain_ends(names, parents, positions, up=up)
    rest = positions[0]
    extent = np.linalg.norm(rest.max(0) - rest.min(0))
    forward = _forward(positions, chosen, up, extent)
    left = np.cross(up, forward)
    relative = (positions[:, chosen] - positions.mean(axis=1, keepdims=True)).mean(axis=0)
    order = np.argsort(relative @ forward)
    paws = {}
    for pair, kind in ((order[:2], "H"), (order[2:], "F")):
        right, left_paw = sorted(pair, key=lambda i: float(relative[i] @ left))
        paws["R" + kind], paws["L" + kind] = chosen[right], chosen[left_paw]
    return {label: paws[label] for label in PAW_LABELS}


def lowest_chain_ends(names, parents, positions: np.ndarray, *, up=(0.0, 0.0, 1.0)) -> list:
    """The four chain ends (joints without children) nearest the ground: joint indices.

    ``positions`` (frames, joints, 3), one frame (a rest pose) or a motion. Chain ends closer
    together than 8 % of the skeleton's extent count as one paw (toes of one foot), the lowest
    standing for it. Raises GaitAnalogyError when there are fewer than four.
    """
    up = np.asarray(up, dtype=np.float64) / np.linalg.norm(up)
    ends = np.array(_chain_ends(parents))
    heights = np.percentile(positions[:, ends] @ up, 10, axis=0)
    rest = positions[0]
    extent = np.linalg.norm(rest.max(0) - rest.min(0))
    chosen = []
    for end in ends[np.argsort(heights)]:
        apart = [
            np.median(np.linalg.norm(positions[:, end] - positions[:, c], axis=1)) for c in chosen
        ]
        if all(d > 0.08 * extent for d in apart):
            chosen.append(int(end))
        if len(chosen) == 4:
            return chosen
    found = ", ".join(names[c] for c in chosen) or "none"
    raise GaitAnalogyError(
        f"the armature has only {len(chosen)} separate chain ends near the ground ({found}); "
        "a dog needs four paws: name them explicitly (LH=bone,LF=bone,RH=bone,RF=bone)"
    )


def _chain_ends(parents):
    """Indices of the joints that no joint has as parent."""
    has_child = {p for p in parents if p >= 0}
    return [j for j in range(len(parents)) if j not in has_child]


def with_tails(names, parents, heads: np.ndarray, tails: np.ndarray) -> tuple:
    """Bone heads plus the tails of chain-ending bones, as points for :func:`find_paws`.

    ``heads`` and ``tails`` are (frames, bones, 3) world positions (as Blender gives them);
    returns ``(names, parents, positions)`` with one more point, named ``"<bone>.tail"``
    and parented to its bone, for each bone without children.
    """
    names, parents = list(names), list(parents)
    ends = _chain_ends(parents)
    points = np.concatenate([np.asarray(heads), np.asarray(tails)[:, ends]], axis=1)
    return names + [f"{names[b]}.tail" for b in ends], parents + ends, points


def _paws_by_name(names, override):
    if set(override) != set(PAW_LABELS):
        raise GaitAnalogyError(
            f"name all four paws {', '.join(PAW_LABELS)}; got {', '.join(override) or 'none'}"
        )
    missing = [n for n in override.values() if n not in names]
    if missing:
        raise GaitAnalogyError(f"the armature has no bone named {', '.join(map(repr, missing))}")
    # A chain-ending bone stands for its tail (the paw's tip) where :func:`with_tails` added it.
    return {
        label: names.index(f"{override[label]}.tail" if f"{override[label]}.tail" in names
                           else override[label])
        for label in PAW_LABELS
    }


def _forward(positions, paws, up, extent):
    """Unit horizontal direction the dog faces (3,)."""
    flat = np.eye(3) - np.outer(up, up)
    body = positions.mean(axis=1)
    travel = (body[-1] - body[0]) @ flat
    if np.linalg.norm(travel) > 0.1 * extent:
        return travel / np.linalg.norm(travel)
    # In place (treadmill): planted paws move backwards relative to the body.
    relative = (positions[:, paws] - body[:, None]) @ flat
    step = np.diff(relative, axis=0)
    low = (positions[1:, paws] @ up) <= np.median(positions[:, paws] @ up, axis=0)
    backwards = (step * low[..., None]).sum(axis=(0, 1))
    if np.linalg.norm(backwards) < 0.05 * extent:
        raise GaitAnalogyError(
            "cannot tell which way the dog faces: it neither travels nor steps; "
            "name the paws explicitly (LH=bone,LF=bone,RH=bone,RF=bone)"
        )
    return -backwards / np.linalg.norm(backwards)


def parse_paws(text: str) -> dict:
    """``"LH=bone,LF=bone,RH=bone,RF=bone"`` -> ``{"LH": "bone", ...}`` (for ``--paws``)."""
    pairs = [item.split("=", 1) for item in text.split(",") if item.strip()]
    if any(len(pair) != 2 for pair in pairs):
        raise GaitAnalogyError(
            f"paws must be given as LH=bone,LF=bone,RH=bone,RF=bone; got {text!r}"
        )
    paws = {label.strip().upper(): bone.strip() for label, bone in pairs}
    if set(paws) != set(PAW_LABELS) or len(pairs) != 4:
        raise GaitAnalogyError(
            f"name each paw once, as LH=bone,LF=bone,RH=bone,RF=bone; got {text!r}"
        )
    return paws


def limb_chains(parents, paws: dict) -> dict:
    """The joints of each paw's limb, proximal to distal: ``{"LH": [indices], ...}``.

    A limb runs from the paw up to, not including, the lowest joint it shares with another
    paw's limb (the pelvis for the hind limbs, the thorax for the fore limbs of the dog).
    """
    def ancestry(j):
        chain = [j]
        while parents[chain[-1]] >= 0:
            chain.append(parents[chain[-1]])
        return chain

    lines = {label: ancestry(j) for label, j in paws.items()}
    chains = {}
    for label, line in lines.items():
        shared = set().union(*(set(o) for other, o in lines.items() if other != label))
        limb = []
        for j in line:
            if j in shared:
                break
            limb.append(j)
        chains[label] = limb[::-1]
    return chains


@dataclass(frozen=True)
class Gait:
    """What :func:`analyse` finds in one armature's motion.

    ``paws``: label -> point index into the names given; ``names``: those point names;
    ``tips``: (frames, 4, 3) paw-tip positions (m); ``footfalls``; ``pattern``; ``phase``:
    (frames,) stride phase from the left hind touchdowns.
    """

    paws: dict
    names: list
    tips: np.ndarray
    footfalls: "Footfalls"
    pattern: "FootfallPattern"
    phase: np.ndarray


def analyse(names, parents, heads, tails, fps: float, *, override: dict | None = None,
            up=(0.0, 0.0, 1.0)) -> Gait:
    """Paws, footfalls, footfall pattern and stride phase of an armature's motion.

    ``names`` and ``parents`` describe the bones, ``heads`` and ``tails`` are their world
    positions (frames, bones, 3) in metres, ``fps`` the frame rate; ``override`` names the
    paw bones (see :func:`find_paws`). Raises GaitAnalogyError when the motion has too few
    footfalls to tell its pattern or phase.
    """
    names, parents, points = with_tails(names, parents, heads, tails)
    paws = find_paws(names, parents, points, up=up, override=override)
    tips = points[:, [paws[label] for label in PAW_LABELS]]
    footfalls = find_footfalls(tips, fps)
    return Gait(paws, names, tips, footfalls, footfall_pattern(footfalls),
                stride_phase(footfalls))


# --- footfall patterns ----------------------------------------------------------------------


@dataclass(frozen=True)
class FootfallPattern:
    """The footfall pattern of a motion.

    ``name``: lateral-sequence walk, diagonal-sequence walk, amble, diagonal-sequence amble,
    trot, pace, transverse gallop, rotary gallop, half-bound or bound. ``lags``: when each
    paw touches down after the left hind, as a fraction of a stride (LH = 0). ``order``: the
    paws in touchdown order from LH. ``duty_factor``: the mean stance fraction over the paws.
    ``stride_period``: seconds.
    """

    name: str
    symmetric: bool
    lags: dict
    order: tuple
    duty_factor: float
    stride_period: float

    def describe(self) -> str:
        """E.g. ``"lateral-sequence walk (LH LF RH RF; LF +0.25, RH +0.50, RF +0.75)"``."""
        lags = ", ".join(f"{p} +{self.lags[p]:.2f}" for p in PAW_LABELS[1:])
        return f"{self.name} ({' '.join(self.order)}; {lags})"


def _circular(x):
    """Distance of a stride fraction from the nearest whole stride, 0..0.5."""
    x = np.mod(x, 1.0)
    return np.minimum(x, 1.0 - x)


def stride_period(footfalls: Footfalls) -> float:
    """Median time (s) between successive touchdowns of the same paw, over all paws."""
    intervals = np.concatenate([np.diff(footfalls.touchdowns(p)) for p in PAW_LABELS])
    if intervals.size == 0:
        raise GaitAnalogyError(
            "no paw touches down twice: the motion is shorter than a stride, or the paws "
            "were not found (check that they reach the ground)"
        )
    return float(np.median(intervals)) / footfalls.fps


def footfall_pattern(footfalls: Footfalls) -> FootfallPattern:
    """Name the footfall pattern from the touchdown order and the phase lags of the paws."""
    period = stride_period(footfalls) * footfalls.fps
    reference = footfalls.touchdowns("LH")
    missing = [p for p in PAW_LABELS if footfalls.touchdowns(p).size == 0]
    if missing:
        raise GaitAnalogyError(
            "no touchdown of the " + ", ".join(PAW_NAMES[p] for p in missing)
            + " paw: the footfall pattern needs every paw to land at least once"
        )
    lags = {"LH": 0.0}
    for paw in PAW_LABELS[1:]:
        times = footfalls.touchdowns(paw)
        nearest = reference[np.argmin(np.abs(times[:, None] - reference[None, :]), axis=1)]
        angle = 2 * np.pi * (times - nearest) / period
        lags[paw] = float(np.mod(np.angle(np.exp(1j * angle).mean()) / (2 * np.pi), 1.0))
    duty = float(np.mean([_stance_fraction(footfalls, p) for p in PAW_LABELS]))
    hind, fore = lags["RH"], np.mod(lags["RF"] - lags["LF"], 1.0)
    symmetric = _circular(hind - 0.5) <= _PHASE_TOLERANCE and _circular(fore - 0.5) <= (
        _PHASE_TOLERANCE
    )
    name = _symmetric_name(lags["LF"], duty) if symmetric else _asymmetric_name(hind, fore)
    order = tuple(sorted(PAW_LABELS, key=lambda p: lags[p]))
    return FootfallPattern(name, bool(symmetric), lags, order, duty, period / footfalls.fps)


def _stance_fraction(footfalls, paw):
    """Stance time over stride time, on the complete strides of ``paw`` (else all frames)."""
    times = footfalls.touchdowns(paw)
    contact = footfalls.contact[:, _paw_index(paw)]
    if times.size < 2:
        return float(contact.mean())
    return float(contact[times[0]: times[-1]].mean())


def _symmetric_name(lateral, duty):
    if _circular(lateral) <= _PHASE_TOLERANCE / 1.5:
        return "pace"
    if _circular(lateral - 0.5) <= _PHASE_TOLERANCE / 1.5:
        return "trot"
    if lateral < 0.5:
        return "lateral-sequence walk" if duty >= 0.5 else "amble"
    return "diagonal-sequence walk" if duty >= 0.5 else "diagonal-sequence amble"


def _asymmetric_name(hind, fore):
    hind_together = _circular(hind) <= _PHASE_TOLERANCE / 1.5
    fore_together = _circular(fore) <= _PHASE_TOLERANCE / 1.5
    if hind_together and fore_together:
        return "bound"
    if hind_together or fore_together:
        return "half-bound"
    hind_leader = "L" if hind < 0.5 else "R"  # the paw of the pair that lands first
    fore_leader = "L" if fore < 0.5 else "R"
    return "transverse gallop" if hind_leader == fore_leader else "rotary gallop"


def check_compatible(a: FootfallPattern, b: FootfallPattern, name_a: str = "A",
                     name_b: str = "B") -> None:
    """Raise GaitAnalogyError unless the two patterns can be put in analogy (thesis sec. 5.3).

    Compatible: both symmetric or both asymmetric, the same kind of gallop if asymmetric, and
    every paw's phase lag within 0.2 of a stride of the other's (a walk and an amble agree; a
    walk and a trot, or a lateral and a diagonal sequence, do not).
    """
    differs = a.symmetric != b.symmetric
    if not a.symmetric and not b.symmetric:
        differs = a.name != b.name
    lag_gap = max(_circular(a.lags[p] - b.lags[p]) for p in PAW_LABELS)
    if differs or lag_gap > _COMPATIBLE_LAG:
        raise GaitAnalogyError(
            f"{name_a} is a {a.describe()} but {name_b} is a {b.describe()}: an analogy needs "
            "motions with the same footfall pattern (a symmetric gait cannot be mapped onto an "
            "asymmetric one, nor a walk onto a trot); choose inputs of the same gait"
        )


# --- stride phase and range matching --------------------------------------------------------


def stride_phase(footfalls: Footfalls, reference: str = "LH") -> np.ndarray:
    """The stride phase of every frame, shape (frames,): 0, 1, 2 ... at the reference paw's
    touchdowns, linear in between, extended at the ends with the neighbouring stride's period
    (with a single touchdown, the median period of all paws). ``np.mod(phase, 1)`` is the
    phase within the stride."""
    times = footfalls.touchdowns(reference).astype(np.float64)
    if times.size == 0:
        raise GaitAnalogyError(
            f"the {PAW_NAMES[reference]} paw never touches down in {footfalls.frames} frames; "
            "the stride phase needs its touchdowns (pick another reference paw or a longer "
            "motion)"
        )
    if times.size == 1:
        period = stride_period(footfalls) * footfalls.fps
        times = np.array([times[0], times[0] + period])
    frames = np.arange(footfalls.frames, dtype=np.float64)
    count = np.arange(times.size, dtype=np.float64)
    phase = np.interp(frames, times, count)
    before, after = frames < times[0], frames > times[-1]
    phase[before] = (frames[before] - times[0]) / (times[1] - times[0])
    phase[after] = count[-1] + (frames[after] - times[-1]) / (times[-1] - times[-2])
    return phase


def match_ranges(
    target_phase: np.ndarray,
    source_phases: dict,
    *,
    target_name: str = "B",
    target_range: tuple | None = None,
    repeat: bool = True,
) -> tuple:
    """Cut each source motion to the gait phases the target's range starts and ends at.

    Parameters
    ----------
    target_phase : (target_frames,) array
        Stride phase of B (see :func:`stride_phase`).
    source_phases : dict
        ``{name: (frames,) stride phase}`` of the motions to cut (A, A', ...).
    target_range : (start, stop), optional
        B's frames to cover; all of B by default.
    repeat : bool
        A source that holds fewer strides than B from B's start phase has its whole strides
        repeated (True), or raises GaitAnalogyError (False).

    Returns
    -------
    (target_range, segments, notes)
        ``segments[name]`` is a list of (start, stop) frame ranges of that source: one range,
        or, where strides are repeated, several whose concatenation (:func:`take`) covers
        B's strides; each range after the first starts at the same phase as the previous one
        ends. ``notes`` are sentences for the user.
    """
    target_phase = np.asarray(target_phase, dtype=np.float64)
    start, stop = (0, target_phase.size) if target_range is None else map(int, target_range)
    if not 0 <= start < stop - 1 < target_phase.size:
        raise GaitAnalogyError(
            f"{target_name}'s frame range {start}..{stop} must hold at least 2 of its "
            f"{target_phase.size} frames"
        )
    first, span = target_phase[start], target_phase[stop - 1] - target_phase[start]
    begin = float(np.mod(first, 1.0))
    notes = [
        f"{target_name}: frames {start}-{stop - 1}, {span:.2f} strides from {begin:.0%} of a "
        "stride (0% = left hind touchdown)."
    ]
    segments = {}
    for name, phase in source_phases.items():
        segments[name] = _cut(np.asarray(phase, dtype=np.float64), name, begin, span,
                              target_name, repeat, notes)
    return (start, stop), segments, notes


_PHASE_SLACK = 0.1  # strides


def _cut(phase, name, begin, span, target_name, repeat, notes):
    frames = np.arange(phase.size, dtype=np.float64)
    # A capture that starts or ends a little past the phase it should: within 10 % of a stride
    # (or half a frame) the time alignment absorbs it, and no stride is lost.
    half_frame = 0.5 * float(np.median(np.diff(phase)))
    slack = max(half_frame, _PHASE_SLACK)
    start = np.ceil(phase[0] - slack - begin) + begin

    def frame(value):
        return int(round(float(np.interp(value, phase, frames))))

    held = phase[-1] + slack - start
    if held >= span:
        a, b = frame(start), min(frame(start + span) + 1, phase.size)
        if phase[-1] - (start + span) <= slack:
            b = phase.size  # ends within the slack: keep the capture's last frames
        notes.append(f"{name}: frames {a}-{b - 1}, the same {span:.2f} strides.")
        return [(a, b)]
    held = phase[-1] + half_frame - start  # what repeating can use: the frames there are
    if held < 1 or not repeat:
        raise GaitAnalogyError(
            f"{name} holds {max(held, 0):.2f} strides from {begin:.0%} of a stride, where "
            f"{target_name} starts, but {target_name} spans {span:.2f}; "
            + ("a whole stride is needed to repeat; use a longer capture or "
               if held < 1 else "allow repeating whole strides, or ")
            + f"choose a shorter range of {target_name}"
        )
    # Take as much as there is, then go back by whole strides (to the earliest frame of the
    # same phase) and go on from there, until the target's strides are covered.
    end, left, pieces = phase[-1] + half_frame, span, []
    position = start
    while True:
        length = min(left, end - position)
        pieces.append((position, position + length))
        left -= length
        if left <= 1e-9:
            break
        position += length - np.floor(position + length - start)
    cuts = [(frame(a), frame(b)) for a, b in pieces]
    cuts[-1] = (cuts[-1][0], min(cuts[-1][1] + 1, phase.size))
    listed = ", ".join(f"{a}-{b - 1}" for a, b in cuts)
    notes.append(
        f"{name} holds only {held:.2f} of {target_name}'s {span:.2f} strides from that phase: "
        f"whole strides are repeated to cover them (frames {listed})."
    )
    return cuts


def take(motion: Motion, segments: list) -> Motion:
    """The frames of ``segments`` ((start, stop) ranges) joined into one motion.

    The root's horizontal travel continues across each join (the next piece starts one step,
    at the speed the previous one ended with, after the previous piece's last frame).
    """
    ix, iy = motion.index(f"{motion.root}.loc_x"), motion.index(f"{motion.root}.loc_y")
    pieces = []
    for start, stop in segments:
        piece = motion.crop(start, stop).values.copy()
        if pieces:
            prev = pieces[-1]
            step = prev[-1, [ix, iy]] - prev[-2, [ix, iy]] if len(prev) > 1 else 0.0
            piece[:, [ix, iy]] += prev[-1, [ix, iy]] + step - piece[0, [ix, iy]]
        pieces.append(piece)
    return motion.with_values(np.concatenate(pieces))
