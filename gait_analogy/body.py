"""A preview body for any dog skeleton: one capsule per bone, thick on the trunk, thinner on
the neck and head, thin on the limbs and the tail, sized from the skeleton's own bone lengths.

The result is plain geometry (vertices, quad and triangle faces, and the bone each vertex
belongs to), for the scene to turn into a mesh bound to the armature; every vertex follows one
bone, so the body moves exactly as the bones do.
"""

from dataclasses import dataclass

import numpy as np

from .errors import GaitAnalogyError
from .gait import paws as pw

# Capsule radius per kind of bone, as a fraction of the hind leg's length (hip to paw tip).
RADIUS_OF_LEG = {"trunk": 0.24, "neck": 0.11, "head": 0.12, "upper limb": 0.085,
                 "lower limb": 0.055, "other": 0.035}
_AROUND = 12  # vertices around a capsule
_CAP_RINGS = 3  # rings on each end's hemisphere, besides the equator


@dataclass(frozen=True)
class BodyMesh:
    """``vertices`` (n, 3) metres, ``faces`` list of vertex-index tuples, ``bone`` (n,) the
    bone index of each vertex."""

    vertices: np.ndarray
    faces: list
    bone: np.ndarray


def bone_kinds(parents, paws: dict, head: int) -> list:
    """The kind of each bone (a key of ``RADIUS_OF_LEG``).

    ``parents`` (bones,) parent indices, ``paws`` LH, LF, RH, RF -> the paw bone's index,
    ``head`` the head bone's index. Limbs are :func:`paws.limb_chains` (their first bone
    "upper limb", the rest "lower limb"; a fore limb's first two where it has a scapula, one
    bone more than the hind limb), the trunk the bones the fore limbs hang from down to the
    root, the neck the bones between the trunk and the head.
    """
    chains = pw.limb_chains(parents, paws)
    kinds = ["other"] * len(parents)

    def ancestry(j):
        line = []
        while j >= 0:
            line.append(j)
            j = parents[j]
        return line

    for j in ancestry(parents[chains["LF"][0]]) + ancestry(parents[chains["LH"][0]]):
        kinds[j] = "trunk"
    for j in ancestry(head):
        if kinds[j] == "other":
            kinds[j] = "neck"
    kinds[head] = "head"
    for label, chain in chains.items():
        upper = 2 if label.endswith("F") and len(chain) > len(chains[f"{label[0]}H"]) else 1
        for k, j in enumerate(chain):
            kinds[j] = "upper limb" if k < upper else "lower limb"
    return kinds


def leg_length(heads: np.ndarray, tails: np.ndarray, chain) -> float:
    """Length (m) of a limb: the sum of its bones' lengths."""
    return float(sum(np.linalg.norm(tails[j] - heads[j]) for j in chain))


def preview_body(heads: np.ndarray, tails: np.ndarray, parents, paws: dict,
                 head: int) -> BodyMesh:
    """The capsules of a skeleton at rest.

    ``heads``, ``tails`` (bones, 3) rest positions in metres; ``parents``, ``paws`` and
    ``head`` as :func:`bone_kinds` takes them.
    """
    heads, tails = np.asarray(heads, dtype=np.float64), np.asarray(tails, dtype=np.float64)
    kinds = bone_kinds(parents, paws, head)
    leg = leg_length(heads, tails, pw.limb_chains(parents, paws)["LH"])
    if not leg > 0:
        raise GaitAnalogyError("the hind limb has no length: no body can be sized from it")
    vertices, faces, bones, count = [], [], [], 0
    for j, kind in enumerate(kinds):
        length = np.linalg.norm(tails[j] - heads[j])
        if length < 1e-6:
            continue
        radius = RADIUS_OF_LEG[kind] * leg
        if kind == "trunk" or kind == "head":
            radius = min(radius, 0.6 * length + 0.05 * leg)
        points, quads = capsule(heads[j], tails[j], radius)
        faces += [tuple(count + i for i in face) for face in quads]
        count += len(points)
        vertices.append(points)
        bones.append(np.full(len(points), j))
    return BodyMesh(np.concatenate(vertices), faces, np.concatenate(bones))


def capsule(start: np.ndarray, end: np.ndarray, radius: float):
    """A capsule from ``start`` to ``end`` (3,) with ``radius``: ``(vertices (n, 3), faces)``,
    faces as tuples of local vertex indices (quads, triangles at the two poles)."""
    axis = np.asarray(end, dtype=np.float64) - np.asarray(start, dtype=np.float64)
    length = np.linalg.norm(axis)
    w = axis / length
    helper = np.array([1.0, 0.0, 0.0]) if abs(w[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    u = np.cross(w, helper)
    u /= np.linalg.norm(u)
    v = np.cross(w, u)
    around = np.linspace(0.0, 2 * np.pi, _AROUND, endpoint=False)
    ring = np.cos(around)[:, None] * u + np.sin(around)[:, None] * v  # (around, 3)
    rings = []
    for k in range(_CAP_RINGS, -1, -1):  # start cap, from near the pole to the equator
        angle = 0.5 * np.pi * k / (_CAP_RINGS + 1)
        rings.append(start - radius * np.sin(angle) * w + radius * np.cos(angle) * ring)
    for k in range(_CAP_RINGS + 1):  # end cap, from the equator to near the pole
        angle = 0.5 * np.pi * k / (_CAP_RINGS + 1)
        rings.append(end + radius * np.sin(angle) * w + radius * np.cos(angle) * ring)
    vertices = np.concatenate([np.stack(rings).reshape(-1, 3), [start - radius * w],
                               [end + radius * w]])
    n, count = _AROUND, len(rings)
    faces = []
    for r in range(count - 1):
        for i in range(n):
            a, b = r * n + i, r * n + (i + 1) % n
            faces.append((a, b, b + n, a + n))
    first_pole, last_pole = count * n, count * n + 1
    faces += [(first_pole, (i + 1) % n, i) for i in range(n)]
    last = (count - 1) * n
    faces += [(last_pole, last + i, last + (i + 1) % n) for i in range(n)]
    return vertices, faces
