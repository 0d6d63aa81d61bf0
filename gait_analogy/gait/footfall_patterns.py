"""Gaits named as veterinary gait analysis names them, from duty factors and limb phase lags.

After Hildebrand's gait plot: the duty factor (the fraction of a stride a paw is on the ground)
and the phase lags (when each paw lands after the left hind, as a fraction of the stride). A
walk has every paw down for more than about half the stride; it is a lateral-sequence walk when
each fore paw lands less than half a stride after the hind paw of its side (LH LF RH RF), a
diagonal-sequence walk otherwise. Faster gaits are symmetric (the two paws of each pair half a
stride apart: trot, pace, amble) or asymmetric (the paws of a pair close together: canter,
gallop, bound). An affected or lame walk, however uneven its lags, is still a walk: analogies
are refused only between different gaits.
"""

from dataclasses import dataclass

import numpy as np

from ..errors import GaitAnalogyError
from .footfalls import Footfalls
from .paws import PAW_LABELS, PAW_NAMES

WALK_DUTY = 0.45  # "more than about half": the walk's lower duty factor, measurement allowed
_PAIR_APART = 0.15  # stride fraction: the pair of a symmetric gait lands within this of 0.5
_TOGETHER = 0.125  # stride fraction: a trot's or pace's pairs land together within this
_SAME_TIME = 0.08  # ... a bound's or canter's pairs, whose gallop pairs land 0.1 to 0.2 apart
_BORDER = 0.08  # duty factor: gaits this close to the walk's border may be analogous
_BORDER_LAG = 0.15  # ... if their hind-to-fore lags differ by no more than this
_NEAR = 0.15  # stride fraction: a paw landing this close to the left hind is looked for around it
GAITS = ("walk", "amble", "trot", "pace", "canter", "gallop", "bound")
SYMMETRIC_GAITS = ("walk", "amble", "trot", "pace")


@dataclass(frozen=True)
class FootfallPattern:
    """The footfall pattern of a motion, over the strides measured.

    ``name``: lateral-sequence walk, diagonal-sequence walk, amble, diagonal-sequence amble,
    trot, pace, canter, transverse gallop, rotary gallop, half-bound or bound; ``gait``: its
    gait (one of ``GAITS``). ``lags``: when each paw lands after the left hind, fractions of a
    stride (LH = 0). ``duty_factors``: each paw's stance over stride time; ``duty_factor``
    their mean. ``order``: the paws in landing order from LH. ``stride_period``: seconds
    (median); ``strides``: the most complete strides of one paw measured.
    """

    name: str
    gait: str
    lags: dict
    duty_factors: dict
    duty_factor: float
    order: tuple
    stride_period: float
    strides: int

    @property
    def symmetric(self) -> bool:
        """Whether the two paws of each pair land half a stride apart (walk, amble, trot, pace),
        as against the gallops and bounds, whose pairs land close together."""
        return self.gait in SYMMETRIC_GAITS

    @property
    def hind_fore_lag(self) -> float:
        """When each fore paw lands after the hind paw of its side, 0..1 (both sides' mean)."""
        return _circular_mean([self.lags["LF"], self.lags["RF"] - self.lags["RH"]])

    def describe(self) -> str:
        """E.g. ``"lateral-sequence walk (LH LF RH RF; duty factors LH 0.61 LF 0.63 RH 0.62
        RF 0.61; lags LF +0.25 RH +0.50 RF +0.75)"``."""
        duty = " ".join(f"{p} {self.duty_factors[p]:.2f}" for p in PAW_LABELS)
        lags = " ".join(f"{p} +{self.lags[p]:.2f}" for p in PAW_LABELS[1:])
        return f"{self.name} ({' '.join(self.order)}; duty factors {duty}; lags {lags})"


def circular(x):
    """Distance of a stride fraction from the nearest whole stride, 0..0.5."""
    x = np.mod(x, 1.0)
    return np.minimum(x, 1.0 - x)


def _circular_mean(fractions):
    angle = np.angle(np.exp(2j * np.pi * np.asarray(fractions, dtype=np.float64)).mean())
    return float(np.mod(angle / (2 * np.pi), 1.0))


def reference_strides(footfalls: Footfalls, ranges=None) -> list:
    """The left hind strides, (touchdown, next touchdown) frame pairs, within ``ranges``
    ((start, stop) frame ranges; by default the whole motion)."""
    times = footfalls.touchdowns("LH")
    pairs = list(zip(times[:-1], times[1:], strict=True))
    if ranges is None:
        return [(int(a), int(b)) for a, b in pairs]
    return [(int(a), int(b)) for a, b in pairs
            if any(start <= a and b <= stop for start, stop in ranges)]


def landings(footfalls: Footfalls, strides: list) -> dict:
    """When each paw lands in each stride: ``{label: [fraction or None per stride]}``.

    ``strides``: (start, stop) left hind strides. A paw's landing is looked for within the
    stride, or, for a paw that usually lands within 0.15 of a stride of the left hind (its
    circular mean lag over all its touchdowns), within a stride's length centred on that lag,
    so that it is not split across two strides; None where it lands there not exactly once.
    The left hind lands at 0.
    """
    result = {"LH": [0.0] * len(strides)}
    starts = np.array([a for a, _ in strides])
    for label in PAW_LABELS[1:]:
        times = footfalls.touchdowns(label)
        rough = []
        for t in times:
            k = np.searchsorted(starts, t, side="right") - 1
            if k >= 0 and t < strides[k][1]:
                rough.append((t - strides[k][0]) / (strides[k][1] - strides[k][0]))
        lag = _circular_mean(rough) if rough else 0.5
        lag = lag - 1.0 if lag > 1 - _NEAR else lag if lag < _NEAR else 0.5  # window's centre
        found = []
        for a, b in strides:
            low, high = a + (lag - 0.5) * (b - a), a + (lag + 0.5) * (b - a)
            inside = times[(times >= low) & (times < high)]
            found.append(float((inside[0] - a) / (b - a)) if inside.size == 1 else None)
        result[label] = found
    return result


def footfall_pattern(footfalls: Footfalls, ranges=None) -> FootfallPattern:
    """Duty factors, phase lags and the gait's name, over the frames of ``ranges`` ((start,
    stop) frame ranges, e.g. the steady stretch; by default all).

    A paw's duty factor is its stance time over its complete strides there (over all those
    frames if it has none); its lag the circular mean, over its touchdowns there, of the time
    from the nearest left hind touchdown, in median stride periods (of all paws).
    """
    ranges = [(0, footfalls.frames)] if ranges is None else list(ranges)

    def inside(times):
        return times[np.any([(times >= a) & (times < b) for a, b in ranges], axis=0)]

    touchdowns = {p: inside(footfalls.touchdowns(p)) for p in PAW_LABELS}
    missing = [p for p in PAW_LABELS if touchdowns[p].size == 0]
    if missing:
        raise GaitAnalogyError(
            "no touchdown of the " + ", ".join(PAW_NAMES[p] for p in missing)
            + " paw: the footfall pattern needs every paw to land at least once"
        )
    own = {p: [(a, b) for a, b in zip(t[:-1], t[1:], strict=True)
               if any(start <= a and b <= stop for start, stop in ranges)]
           for p, t in touchdowns.items()}
    intervals = [b - a for strides in own.values() for a, b in strides]
    if not intervals:
        raise GaitAnalogyError(
            "no complete stride: no paw touches down twice; the motion is shorter than a "
            "stride, or the paws do not reach the ground"
        )
    period = float(np.median(intervals))
    reference = touchdowns["LH"]
    lags, duty = {}, {}
    for p, label in enumerate(PAW_LABELS):
        times = touchdowns[label]
        nearest = reference[np.argmin(np.abs(times[:, None] - reference[None, :]), axis=1)]
        lags[label] = 0.0 if label == "LH" else _circular_mean((times - nearest) / period)
        frames = [np.arange(a, b) for a, b in (own[label] or ranges)]
        duty[label] = float(footfalls.contact[np.concatenate(frames), p].mean())
    mean_duty = float(np.mean(list(duty.values())))
    name, gait = _name(lags, mean_duty)
    order = tuple(sorted(PAW_LABELS, key=lambda p: lags[p]))
    strides = max(len(strides) for strides in own.values())
    return FootfallPattern(name, gait, lags, duty, mean_duty, order, period / footfalls.fps,
                           strides)


def _name(lags, duty):
    """(name, gait) from the lags and the mean duty factor."""
    lateral = _circular_mean([lags["LF"], lags["RF"] - lags["RH"]])
    if duty >= WALK_DUTY:
        return ("lateral-sequence walk" if lateral < 0.5 else "diagonal-sequence walk"), "walk"
    hind, fore = lags["RH"], np.mod(lags["RF"] - lags["LF"], 1.0)
    if circular(hind - 0.5) <= _PAIR_APART and circular(fore - 0.5) <= _PAIR_APART:
        if circular(lateral - 0.5) <= _TOGETHER:
            return "trot", "trot"
        if circular(lateral) <= _TOGETHER:
            return "pace", "pace"
        return ("amble" if lateral < 0.5 else "diagonal-sequence amble"), "amble"
    hind_together, fore_together = circular(hind) <= _SAME_TIME, circular(fore) <= _SAME_TIME
    if hind_together and fore_together:
        return "bound", "bound"
    if hind_together or fore_together:
        return "half-bound", "bound"
    diagonals = (circular(lags["RF"]) <= _SAME_TIME, circular(lags["LF"] - hind) <= _SAME_TIME)
    if diagonals[0] != diagonals[1]:
        return "canter", "canter"
    hind_leader = "L" if hind < 0.5 else "R"  # the paw of the pair that lands first
    fore_leader = "L" if fore < 0.5 else "R"
    return ("transverse gallop" if hind_leader == fore_leader else "rotary gallop"), "gallop"


def check_compatible(a: FootfallPattern, b: FootfallPattern, name_a: str = "A",
                     name_b: str = "B") -> None:
    """Raise GaitAnalogyError unless the two motions are of the same gait (thesis sec. 5.3).

    Walks of any sequence and symmetry are one gait (a lame walk is still a walk); so are
    gallops of either kind. Two gaits on either side of the walk's border on the gait plot
    (duty factors within 0.08 of each other and of it, hind-to-fore lags within 0.15) are
    taken as one gait measured near the border. The message gives both inputs' duty factors
    and lags.
    """
    if a.gait == b.gait:
        return
    near = (abs(a.duty_factor - b.duty_factor) <= _BORDER
            and max(abs(a.duty_factor - WALK_DUTY), abs(b.duty_factor - WALK_DUTY)) <= _BORDER
            and circular(a.hind_fore_lag - b.hind_fore_lag) <= _BORDER_LAG)
    if near and {a.gait, b.gait} <= {"walk", "amble", "trot", "pace"}:
        return
    raise GaitAnalogyError(
        f"{name_a} is {_article(a.describe())} but {name_b} is {_article(b.describe())}: an "
        f"analogy needs two motions of the same gait, and {_article(a.gait)} is not "
        f"{_article(b.gait)}; choose inputs of the same gait"
    )


def _article(word):
    return ("an " if word[0] in "aeiou" else "a ") + word
