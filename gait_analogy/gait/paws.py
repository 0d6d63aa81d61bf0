"""Which points of an armature are the paws, the pelvis, the shoulder girdle and the head.

Found by structure and motion, not by names: a leg is a chain that leaves the trunk and ends in
a paw that, while the dog moves, is slow when low (on the ground, carrying the body) and fast
when lifted; the head, the tail and the ears move along with the body even when they hang
lower than a paw. A paw that slides while planted (a synthesized motion) still counts. The
hind legs leave the trunk together at the pelvis, the fore legs at the shoulder girdle; hind
and fore are told by the way the dog moves, left and right by the up axis. Names are only
hints (a bone called "Foot" or "Paw" ranks before one called "Tail"). Points are joints (bone
heads) plus the tails of chain-ending bones (:func:`with_tails`); positions are (frames,
points, 3) in any length unit.
"""

import re
from typing import NamedTuple

import numpy as np

from ..errors import GaitAnalogyError
from ..frame_curves import gaussian_smooth

PAW_LABELS = ("LH", "LF", "RH", "RF")
PAW_NAMES = {"LH": "left hind", "LF": "left fore", "RH": "right hind", "RF": "right fore"}
OVERRIDE_HINT = ("name the paws with --paws LH=bone,LF=bone,RH=bone,RF=bone (Paw Bones in "
                 "Blender)")
_TOES_APART = 0.08  # chain ends closer than this (fraction of the dog's extent) are one paw
_STEPS = 0.8  # a paw lifted moves this many body speeds faster than when it is low (or more)
_SMOOTH_FRAMES = 2.0  # Gaussian smoothing of the velocities (frames)
_PAW_HINT = re.compile(r"paw|foot|hand|toe|hoof|digit|manus|pes", re.IGNORECASE)
_OTHER_HINT = re.compile(r"head|tail|ear|jaw|nose|tongue|eye|neck|spine|tip_?end",
                         re.IGNORECASE)
_HINT = 0.05  # how much a name shifts a candidate's rank (never whether it may be a paw)


def chain_ends(parents) -> list:
    """Indices of the points that no point has as parent."""
    has_child = {p for p in parents if p >= 0}
    return [j for j in range(len(parents)) if j not in has_child]


def with_tails(names, parents, heads: np.ndarray, tails: np.ndarray) -> tuple:
    """Bone heads plus the tails of chain-ending bones, as points for :func:`find_paws`.

    ``heads`` and ``tails`` are (frames, bones, 3) world positions (as Blender gives them);
    returns ``(names, parents, positions)`` with one more point, named ``"<bone>.tail"``
    and parented to its bone, for each bone without children.
    """
    names, parents = list(names), list(parents)
    ends = chain_ends(parents)
    points = np.concatenate([np.asarray(heads), np.asarray(tails)[:, ends]], axis=1)
    return names + [f"{names[b]}.tail" for b in ends], parents + ends, points


class PawPoints(NamedTuple):
    """An armature's points over a motion with its paws found (:func:`paw_points`).

    ``names``, ``parents``, ``positions`` (frames, points, 3): the points as :func:`with_tails`
    gives them (the ``bones`` bone heads, then the tails of chain-ending bones); ``paws``:
    ``{"LH": point index, ...}`` as :func:`find_paws` gives them.
    """

    names: list
    parents: list
    positions: np.ndarray
    paws: dict
    bones: int

    @property
    def tips(self) -> np.ndarray:
        """The paws' positions (frames, 4, 3), in the order of ``PAW_LABELS``."""
        return self.positions[:, [self.paws[label] for label in PAW_LABELS]]

    def paw_bones(self) -> dict:
        """``{"LH": bone index, ...}``: the bone of each paw (a tail's bone for a tail)."""
        return {label: p if p < self.bones else self.parents[p] for label, p in self.paws.items()}


def paw_points(names, parents, heads: np.ndarray, tails: np.ndarray, *,
               up=(0.0, 0.0, 1.0), override: dict | None = None) -> PawPoints:
    """The points of an armature's bones (:func:`with_tails`) and its paws among them
    (:func:`find_paws`, with ``up`` and ``override``), from the bones' ``names`` and
    ``parents`` and their ``heads`` and ``tails`` (frames, bones, 3) over a motion."""
    points, point_parents, positions = with_tails(names, parents, heads, tails)
    paws = find_paws(points, point_parents, positions, up=up, override=override)
    return PawPoints(points, point_parents, positions, paws, len(names))


def find_paws(names, parents, positions: np.ndarray, *, up=(0.0, 0.0, 1.0),
              override: dict | None = None) -> dict:
    """The four paws: ``{"LH": point index, "LF": ..., "RH": ..., "RF": ...}``.

    ``names``, ``parents``: the points (a root has parent -1); ``positions`` (frames, points,
    3) their world positions over the motion; ``up`` the world's up axis; ``override``
    ``{"LH": name, ...}`` names the paws (a bone whose tail :func:`with_tails` added stands for
    that tail). The paws are the chain ends that, while the body moves, are slow when low and
    fast when lifted (toes of one foot count as one paw, the lowest standing for it); the two
    pairs are those whose chains join deepest in the skeleton (the pelvis and the shoulder
    girdle), the fore pair the one ahead in the direction of travel. Raises GaitAnalogyError
    naming the candidates and the override where four legs cannot be told.
    """
    names = list(names)
    if override is not None:
        return paws_by_name(names, override)
    view = _View(names, parents, positions, up)
    legs = view.legs()
    pairs = _pairs(parents, legs, view)
    hind, fore = view.hind_and_fore(pairs)
    paws = {}
    for pair, kind in ((hind, "H"), (fore, "F")):
        right, left = view.right_then_left(pair)
        paws["R" + kind], paws["L" + kind] = right, left
    return {label: paws[label] for label in PAW_LABELS}


def paws_by_name(names, override) -> dict:
    """``{"LH": name, ...}`` -> point indices; a bone stands for its tail where there is one."""
    if set(override) != set(PAW_LABELS):
        raise GaitAnalogyError(
            f"name all four paws {', '.join(PAW_LABELS)}; got {', '.join(override) or 'none'}"
        )
    missing = [n for n in override.values() if n not in names]
    if missing:
        raise GaitAnalogyError(f"the armature has no bone named {', '.join(map(repr, missing))}")
    return {
        label: names.index(f"{override[label]}.tail" if f"{override[label]}.tail" in names
                           else override[label])
        for label in PAW_LABELS
    }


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
    """The points of each paw's limb, proximal to distal: ``{"LH": [indices], ...}``.

    A limb runs from the paw up to, not including, the lowest point it shares with another
    paw's limb (the pelvis for the hind limbs, the shoulder girdle or thorax for the fore).
    """
    lines = {label: _line(parents, j) for label, j in paws.items()}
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


def _line(parents, j):
    """``j`` and its ancestors up to the root."""
    line = [j]
    while parents[line[-1]] >= 0:
        line.append(parents[line[-1]])
    return line


def _joining_point(parents, a, b):
    """The deepest point that ``a`` and ``b`` both descend from."""
    above = set(_line(parents, b))
    return next(j for j in _line(parents, a) if j in above)


def _pairs(parents, legs, view):
    """The two pairs of legs (hind and fore, in either order) whose chains join deepest in
    the skeleton; between equally deep splits, the pairs whose paws are closer together."""
    best = None
    for first in ((0, 1), (0, 2), (0, 3)):
        second = tuple(k for k in range(4) if k not in first)
        pairs = tuple(tuple(legs[k] for k in pair) for pair in (first, second))
        depth = sum(len(_line(parents, _joining_point(parents, *pair))) for pair in pairs)
        apart = sum(view.distance(*pair) for pair in pairs)
        key = (-depth, apart)
        if best is None or key < best[0]:
            best = (key, pairs)
    return best[1]


def _over_points(ufunc, positions):
    """``ufunc.reduce(positions, axis=1)`` of (frames, points, 3) positions, point by point:
    the same values (a sum in the same order), three times faster than numpy's reduction over
    that axis."""
    out = positions[:, 0].copy()
    for point in range(1, positions.shape[1]):
        ufunc(out, positions[:, point], out=out)
    return out


class _View:
    """The points of one motion, measured for finding legs."""

    def __init__(self, names, parents, positions, up):
        positions = np.asarray(positions, dtype=np.float64)
        if positions.ndim != 3 or positions.shape[1:] != (len(names), 3):
            raise GaitAnalogyError(
                f"joint positions must be (frames, {len(names)}, 3); got {positions.shape}"
            )
        if len(parents) != len(names):
            raise GaitAnalogyError(f"{len(names)} points but {len(parents)} parents")
        self.names, self.parents, self.positions = names, list(parents), positions
        self.up = np.asarray(up, dtype=np.float64) / np.linalg.norm(up)
        flat = positions - np.multiply.outer(positions @ self.up, self.up)
        self.flat = flat
        boxes = _over_points(np.maximum, positions) - _over_points(np.minimum, positions)
        self.extent = float(np.median(np.linalg.norm(boxes, axis=1)))
        body = _over_points(np.add, flat) / flat.shape[1]
        self.body_velocity = self._velocity(body)

    def _velocity(self, points):
        """Smoothed velocity per frame (units per frame) of (frames, ..., 3) positions."""
        if points.shape[0] < 2:
            return np.zeros_like(points)
        step = np.gradient(points, axis=0)
        return gaussian_smooth(step, _SMOOTH_FRAMES)

    def distance(self, a, b):
        return float(np.median(np.linalg.norm(self.positions[:, a] - self.positions[:, b],
                                              axis=1)))

    def legs(self):
        """The four chain ends that carry the body: those slow (in the body's speeds over the
        ground) on their lowest frames while the dog moves and fast on their highest, the
        most so first (names as hints)."""
        candidates = self._feet()
        velocity = self._velocity(self.flat[:, candidates])
        height = self.positions[:, candidates] @ self.up
        low = height <= np.percentile(height, 30, axis=0)
        ground = self._ground_velocity(velocity, low)
        relative = np.linalg.norm(self.body_velocity - ground, axis=1)
        moving = relative > 0.25 * np.percentile(relative, 90)
        if moving.sum() < 5 or not np.percentile(relative, 90) > 1e-4 * self.extent:
            raise GaitAnalogyError(
                "the dog does not move (nor do its paws step), so its legs cannot be told "
                f"from its other chain ends ({self._listed(candidates)}); " + OVERRIDE_HINT
            )
        ratio = np.linalg.norm(velocity - ground, axis=2)[moving] / relative[moving, None]
        self.steps = {}
        for k, candidate in enumerate(candidates):
            own = height[moving, k]
            low, high = np.percentile(own, [25, 85])
            self.steps[candidate] = (float(np.median(ratio[own <= low, k])),
                                     float(np.median(ratio[own >= high, k])))
        stepping = np.array([high - low for low, high in self.steps.values()])
        order = np.argsort(-(stepping + np.array([self._hint(c) for c in candidates])))
        legs = [candidates[k] for k in order if stepping[k] >= _STEPS][:4]
        if len(legs) < 4:
            raise GaitAnalogyError(
                f"found {len(legs)} legs, not four: of the chain ends "
                f"({self._listed(candidates)}) only those that are slow when low and fast when "
                "lifted (steps that carry the body) are paws; " + OVERRIDE_HINT
            )
        return legs

    def _ground_velocity(self, velocity, low):
        """The ground's velocity (2-D vector per frame unit): 0 overground; on a treadmill,
        where the body stays while the paws step, the belt's: the median velocity, while low,
        of the four candidates that move fastest then (paws carried back by the belt)."""
        body = np.percentile(np.linalg.norm(self.body_velocity, axis=1), 90)
        fastest = np.percentile(np.linalg.norm(velocity, axis=2), 90)
        if body > 0.1 * fastest:
            return np.zeros(3)
        on_belt = np.array([np.median(velocity[low[:, k], k], axis=0)
                            for k in range(velocity.shape[1])])
        moving = np.argsort(-np.linalg.norm(on_belt, axis=1))[:4]
        return np.median(on_belt[moving], axis=0)

    def _listed(self, candidates):
        """The candidates' names, with their speeds low and lifted (in body speeds) if known."""
        steps = getattr(self, "steps", {})
        return ", ".join(
            self.names[c] + (f" {steps[c][0]:.1f} low / {steps[c][1]:.1f} lifted"
                             if c in steps else "") for c in candidates)

    def _hint(self, point):
        name = self.names[point].removesuffix(".tail")
        line = [self.names[j] for j in _line(self.parents, point)[:3]]
        if _PAW_HINT.search(name):
            return _HINT
        if any(_OTHER_HINT.search(n) for n in line):
            return -_HINT
        return 0.0

    def _feet(self):
        """One chain end per foot: ends closer than ``_TOES_APART`` of the extent are toes of
        one foot, the lowest standing for it."""
        ends = chain_ends(self.parents)
        if len(ends) < 4:
            raise GaitAnalogyError(
                f"the armature has only {len(ends)} chain ends "
                f"({', '.join(self.names[e] for e in ends)}); a dog needs four paws: "
                + OVERRIDE_HINT
            )
        heights = np.percentile(self.positions[:, ends] @ self.up, 10, axis=0)
        feet = []
        for end in (ends[k] for k in np.argsort(heights)):
            if all(self.distance(end, f) > _TOES_APART * self.extent for f in feet):
                feet.append(int(end))
        if len(feet) < 4:
            raise GaitAnalogyError(
                f"the armature has only {len(feet)} separate chain ends "
                f"({', '.join(self.names[f] for f in feet)}); a dog needs four paws: "
                + OVERRIDE_HINT
            )
        return feet

    def facing(self, backwards_to_forwards):
        """Unit horizontal vectors (frames, 3) along (frames, 3) vectors, e.g. hind to fore."""
        flat = backwards_to_forwards - np.multiply.outer(backwards_to_forwards @ self.up,
                                                         self.up)
        return flat / np.maximum(np.linalg.norm(flat, axis=1, keepdims=True), 1e-12)

    def hind_and_fore(self, pairs):
        """The pair behind, then the pair ahead: the body moves towards the fore pair.

        Also keeps ``forward``: per frame, the unit horizontal vector from hind to fore.
        """
        centres = [self.flat[:, list(pair)].mean(axis=1) for pair in pairs]
        axis = self.facing(centres[1] - centres[0])
        travel = float(np.sum(self.body_velocity * axis))
        if abs(travel) < 0.05 * self.extent:
            # In place: paws standing on a moving belt go backwards (towards the hind pair).
            feet = [p for pair in pairs for p in pair]
            rel = self._velocity(self.flat[:, feet] - self.flat.mean(axis=1, keepdims=True))
            height = self.positions[:, feet] @ self.up
            low = height <= np.median(height, axis=0)
            travel = -float(np.sum(np.sum(rel * axis[:, None], axis=2) * low))
            if abs(travel) < 0.05 * self.extent:
                raise GaitAnalogyError(
                    "cannot tell which way the dog faces: it neither travels nor steps; "
                    + OVERRIDE_HINT
                )
        self.forward = axis if travel > 0 else -axis
        return pairs if travel > 0 else pairs[::-1]

    def right_then_left(self, pair):
        """The two paws of a pair, the right one first (left = up x forward)."""
        a, b = pair
        left = np.cross(self.up, self.forward)
        return (a, b) if np.sum((self.flat[:, a] - self.flat[:, b]) * left) < 0 else (b, a)
