"""Head, pelvis and trunk of any rig, found by the skeleton's structure and the paws.

Points are indexed as :func:`paws.with_tails` gives them (bone heads, then the tails of
chain-ending bones); ``paws`` maps LH, LF, RH, RF to point indices, as :func:`paws.find_paws`
returns. The trunk runs from the joint the two hind limbs share (the pelvis) to the joint the
two fore limbs share (the thorax); the nose is the chain end, other than a paw, that lies
farthest forward along the trunk (never the tail or the ears, however low they hang), and the
head is the joint it hangs from. Strides, reports and the compare layout all use this one finder.
"""

from dataclasses import dataclass

import numpy as np

from ..errors import GaitAnalogyError
from . import paws as pw


@dataclass(frozen=True)
class Trunk:
    """Point indices: ``hips`` (left, right hip joint centres), ``shoulders`` (left, right
    first joints of the fore limbs), ``pelvis`` and ``thorax`` (the joints the hind and the fore
    limbs hang from), ``head`` (the head bone's first joint), ``nose`` (its chain end)."""

    hips: tuple
    shoulders: tuple
    pelvis: int
    thorax: int
    head: int
    nose: int


def find_trunk(parents, positions: np.ndarray, paws: dict) -> Trunk:
    """The trunk and head of a skeleton from its structure and its motion.

    ``parents`` (points,) parent indices, ``positions`` (frames, points, 3) world positions in
    metres (Z-up), ``paws`` label -> point index. Raises GaitAnalogyError for a skeleton whose
    limbs do not hang from a trunk or that has no chain end ahead of the fore limbs.
    """
    chains = pw.limb_chains(parents, paws)
    if any(not chains[label] for label in pw.PAW_LABELS):
        raise GaitAnalogyError("a paw's limb shares all its joints with another limb")
    pelvis, thorax = (parents[chains[f"L{kind}"][0]] for kind in ("H", "F"))
    if pelvis < 0 or thorax < 0:
        raise GaitAnalogyError("the limbs do not hang from a trunk joint")
    in_limbs = {j for chain in chains.values() for j in chain}
    has_child = {p for p in parents if p >= 0}
    ends = [j for j in range(len(parents)) if j not in has_child and j not in in_limbs]
    positions = np.asarray(positions, dtype=np.float64)
    axis = body_axis(positions[:, pelvis], positions[:, thorax])
    ahead = [np.median(np.einsum("fi,fi->f", positions[:, e] - positions[:, thorax], axis))
             for e in ends]
    if not ends or max(ahead) <= 0:
        raise GaitAnalogyError(
            "no chain end lies ahead of the fore legs: the rig has no head to follow"
        )
    nose = ends[int(np.argmax(ahead))]
    head = parents[nose] if parents[nose] >= 0 else nose
    return Trunk(
        hips=(chains["LH"][0], chains["RH"][0]),
        shoulders=(chains["LF"][0], chains["RF"][0]),
        pelvis=int(pelvis), thorax=int(thorax), head=int(head), nose=int(nose),
    )


def body_axis(pelvis: np.ndarray, thorax: np.ndarray) -> np.ndarray:
    """Unit horizontal direction (frames, 3) from the pelvis to the thorax, per frame; frames
    where the two are above each other take the motion's mean direction."""
    axis = np.asarray(thorax, dtype=np.float64) - np.asarray(pelvis, dtype=np.float64)
    axis[:, 2] = 0.0
    length = np.linalg.norm(axis, axis=1, keepdims=True)
    mean = axis.sum(axis=0)
    if np.linalg.norm(mean) == 0:
        raise GaitAnalogyError("the trunk points straight up or down in every frame")
    mean /= np.linalg.norm(mean)
    return np.where(length > 1e-6, axis / np.maximum(length, 1e-12), mean)


def head_and_pelvis(parents, positions: np.ndarray, paws: dict) -> tuple:
    """Vertical-movement points of a skeleton: ``(head, pelvis)``, each (frames, 3) in metres:
    the head bone's first joint and the midpoint of the two hip joint centres."""
    trunk = find_trunk(parents, positions, paws)
    positions = np.asarray(positions, dtype=np.float64)
    pelvis = positions[:, list(trunk.hips)].mean(axis=1)
    return positions[:, trunk.head], pelvis
