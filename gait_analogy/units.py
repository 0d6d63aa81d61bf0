"""Lengths of a capture in metres: the unit of a BVH file, from its skeleton's size or told.

BVH files do not say their unit. A dog's :func:`skeleton.reach` (the median path from the
root to the ends of its chains, about twice its leg) lies between 0.2 and 3 m for any dog
from a Chihuahua to a Great Dane (legs of about 0.1 to 1.5 m). A skeleton outside that range
in metres is read in the first of centimetres and millimetres that puts it inside, and a note
says so; inches cannot be told from centimetres by size, so a file in inches needs its unit
given.
"""

from typing import NamedTuple

from .errors import GaitAnalogyError

METRES_PER_UNIT = {"m": 1.0, "cm": 0.01, "mm": 0.001, "in": 0.0254}
UNIT_NAMES = {"m": "metres", "cm": "centimetres", "mm": "millimetres", "in": "inches"}
PLAUSIBLE_REACH_M = (0.2, 3.0)


class BvhHierarchy(NamedTuple):
    """A BVH file's HIERARCHY section: joint names, parent indices (root -1), rest offsets
    (joints, 3) in the file's units, each joint's channel names, end-site offsets by joint, and
    the index of the ``MOTION`` token in the file's whitespace-split tokens. (A named tuple:
    registering the extension imports this module for UNIT_NAMES, and a frozen dataclass
    would take 0.5 ms of it.)"""

    joints: tuple
    parents: tuple
    offsets: list
    channels: tuple
    ends: dict
    motion: int


def bvh_hierarchy(tokens: list) -> BvhHierarchy:
    """Parse the HIERARCHY of a BVH file given as its whitespace-split ``tokens``."""
    import numpy as np  # here, not at import: the import operator's unit list needs none

    joints, parents, offsets, channels, ends, stack = [], [], [], [], {}, []
    pending_end, i = False, 0
    try:
        while tokens[i] != "MOTION":
            token = tokens[i]
            if token in ("ROOT", "JOINT"):
                joints.append(tokens[i + 1])
                parents.append(stack[-1] if stack else -1)
                channels.append(())
                offsets.append(np.zeros(3))
                i += 2
                continue
            if token == "End":
                pending_end = True
            elif token == "{":
                stack.append(-2 if pending_end else len(joints) - 1)
            elif token == "}":
                stack.pop()
                pending_end = False
            elif token == "OFFSET":
                value = np.array([float(v) for v in tokens[i + 1 : i + 4]])
                if stack[-1] == -2:
                    ends[stack[-2]] = value
                else:
                    offsets[stack[-1]] = value
                i += 4
                continue
            elif token == "CHANNELS":
                count = int(tokens[i + 1])
                channels[stack[-1]] = tuple(tokens[i + 2 : i + 2 + count])
                i += 2 + count
                continue
            i += 1
    except (IndexError, ValueError):
        raise GaitAnalogyError("its HIERARCHY section cannot be read") from None
    if not joints:
        raise GaitAnalogyError("it holds no skeleton (no ROOT joint)")
    return BvhHierarchy(tuple(joints), tuple(parents), offsets, tuple(channels), ends, i)


def bvh_reach(text: str) -> float:
    """The :func:`skeleton.reach` of a BVH file's hierarchy, in the file's units."""
    import numpy as np

    from . import skeleton as sk

    hierarchy = bvh_hierarchy(text.split())
    return sk.reach(list(hierarchy.parents), np.array(hierarchy.offsets), hierarchy.ends)


def metres_per_unit(reach: float, unit: str = "auto") -> tuple:
    """``(factor, note)``: metres per file unit for a skeleton of ``reach`` file units.

    ``unit`` is one of :data:`METRES_PER_UNIT` or ``"auto"``; ``note`` is None unless the
    unit was decided from the size, when it says what was found and what was chosen.
    """
    if unit != "auto":
        if unit not in METRES_PER_UNIT:
            known = ", ".join(METRES_PER_UNIT)
            raise GaitAnalogyError(f"unknown unit {unit!r}; known: auto, {known}")
        return METRES_PER_UNIT[unit], None
    low, high = PLAUSIBLE_REACH_M
    if low <= reach <= high or reach <= 0:
        return 1.0, None
    for name in ("cm", "mm"):
        factor = METRES_PER_UNIT[name]
        if low <= reach * factor <= high:
            return factor, (
                f"a dog {reach:.3g} m across in metres is implausible; read in {UNIT_NAMES[name]}"
                f" (a reach of {reach * factor:.2f} m from the root to the paws and head). "
                "Give the unit if the file is in another one (inches)")
    return 1.0, (f"a dog {reach:.3g} m across in metres is implausible, and no unit makes it "
                 "a dog; read in metres")
