"""Skeletons: joint hierarchy, rest offsets, and forward kinematics.

A skeleton's joints carry frames aligned with the world at rest (as in BVH): joint j sits at
``offsets[j]`` (metres) from its parent in the parent's frame, and its local rotation, Euler
angles ``rot_x, rot_y, rot_z`` in degrees applied about fixed axes in the order Z, X, Y
(Blender's 'ZXY' mode, whose middle axis, abduction, stays far from gimbal lock), turns its
children. The root also carries ``loc_x, loc_y, loc_z``: its position in the world (Z-up).
``end_sites`` place the tips of chain-ending bones (paws, head).

:func:`canine` builds the 23-joint dog skeleton of the thesis (sec. 5): spine and head, two
thoracic limbs (scapula, shoulder, elbow, carpus, front paw) and two pelvic limbs (hip,
stifle, hock, rear paw). Its motion has 72 DOFs: 3 root translations and 3 rotations for each
of the 23 joints (the thesis counts 78 with translations on six more joints).
"""

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from . import quaternions
from .errors import GaitAnalogyError

if TYPE_CHECKING:
    from scipy.spatial.transform import Rotation

    from .motion import Motion

EULER_ORDER = "zxy"  # extrinsic Z, X, then Y == Blender's 'ZXY' mode; X (abduction) in the middle
_XYZ_TO_ORDER = [2, 0, 1]  # columns (rot_x, rot_y, rot_z) -> the order of EULER_ORDER
_ORDER_TO_XYZ = [1, 2, 0]
SIDES = ("L", "R")
PAWS = ("rear_paw_L", "front_paw_L", "rear_paw_R", "front_paw_R")


def rotations_from_euler(angles: np.ndarray) -> "Rotation":
    """Rotations from Euler angles (frames, 3) in degrees, columns rot_x, rot_y, rot_z."""
    from scipy.spatial.transform import Rotation  # here: the synthesis needs no Rotation

    return Rotation.from_quat(quaternions_from_euler(angles))


def quaternions_from_euler(angles: np.ndarray) -> np.ndarray:
    """:func:`rotations_from_euler` as unit quaternions (frames, 4), scalar last, without the
    cost of a ``Rotation`` (which normalises them again)."""
    radians = np.radians(np.asarray(angles, dtype=np.float64)[:, _XYZ_TO_ORDER])
    return quaternions.from_euler(EULER_ORDER, radians)


def euler_from_rotations(rotations: "Rotation") -> np.ndarray:
    """Continuous Euler angles (frames, 3) in degrees, columns rot_x, rot_y, rot_z."""
    return euler_from_quaternions(rotations.as_quat())


def euler_from_quaternions(quat: np.ndarray) -> np.ndarray:
    """:func:`euler_from_rotations` of unit quaternions (frames, 4), scalar last (undoes
    :func:`quaternions_from_euler`)."""
    radians = quaternions.to_euler(EULER_ORDER, quat)
    return unwrap_degrees(np.degrees(radians)[:, _ORDER_TO_XYZ])


def unwrap_degrees(angles: np.ndarray) -> np.ndarray:
    """Angles (frames, k) in degrees without their 360-degree jumps from frame to frame, as
    ``np.unwrap``; only the columns that jump by half a turn or more are unwrapped (the
    others it would return as they are)."""
    angles = np.array(angles, dtype=np.float64)
    jumps = jumping_columns(angles)
    if jumps.any():
        angles[:, jumps] = np.unwrap(angles[:, jumps], period=360.0, axis=0)
    return angles


def jumping_columns(angles: np.ndarray) -> np.ndarray:
    """Boolean (k,): the columns of angles (frames, k) in degrees that change by half a turn
    or more from one frame to the next."""
    return np.any(np.abs(np.diff(angles, axis=0)) >= 180.0, axis=0)


@dataclass(frozen=True)
class Skeleton:
    """Joint names, parent indices (-1 for the root), rest offsets (joints, 3) in metres."""

    joints: tuple
    parents: tuple
    offsets: np.ndarray
    end_sites: dict

    @property
    def root(self) -> str:
        return self.joints[0]

    def index(self, joint: str) -> int:
        return self.joints.index(joint)

    def dof_names(self) -> tuple:
        """The motion DOFs this skeleton expects: root translation, then 3 rotations a joint."""
        names = [f"{self.root}.loc_{axis}" for axis in "xyz"]
        for joint in self.joints:
            names += [f"{joint}.rot_{axis}" for axis in "xyz"]
        return tuple(names)

    def rest_positions(self) -> np.ndarray:
        """World positions of the joints at rest with the root at the origin, (joints, 3)."""
        positions = np.zeros((len(self.joints), 3))
        for j, parent in enumerate(self.parents):
            if parent >= 0:
                positions[j] = positions[parent] + self.offsets[j]
        return positions

    def bone_lengths(self) -> np.ndarray:
        """Distance of each joint from its parent, (joints,); 0 for the root."""
        return np.linalg.norm(self.offsets, axis=1) * (np.asarray(self.parents) >= 0)

    def size(self) -> float:
        """A length that stands for the subject's size: the sum of its bone lengths (m)."""
        return float(self.bone_lengths().sum())

    def reach(self) -> float:
        """The subject's size as :func:`reach` measures it (m)."""
        ends = {self.index(j): v for j, v in self.end_sites.items()}
        return reach(self.parents, self.offsets, ends)

    def joint_parents(self) -> tuple:
        """(joint, parent) pairs, the root's parent "" (as :class:`motion.Motion` holds them)."""
        return tuple((j, self.joints[p] if p >= 0 else "") for j, p in zip(self.joints,
                                                                           self.parents,
                                                                           strict=True))

    def with_offsets(self, offsets: np.ndarray) -> "Skeleton":
        return Skeleton(self.joints, self.parents, np.asarray(offsets, float), self.end_sites)


def reach(parents, offsets: np.ndarray, end_sites: dict) -> float:
    """A length for a subject's size from its rest offsets alone: the median, over the ends of
    its chains (an end site, else a joint without children), of the path length from the root.

    ``parents`` (joints,) parent indices, -1 for the root; ``offsets`` (joints, 3); ``end_sites``
    joint index -> (3,) offset. In the offsets' units: about 0.7 for a Labrador in metres
    (paws, head), whatever the rig or its rest pose.
    """
    offsets = np.asarray(offsets, dtype=np.float64)
    length = np.zeros(len(parents))
    for j, parent in enumerate(parents):
        if parent >= 0:
            length[j] = length[parent] + np.linalg.norm(offsets[j])
    has_child = {p for p in parents if p >= 0}
    ends = [length[j] + np.linalg.norm(end_sites[j]) if j in end_sites else length[j]
            for j in range(len(parents)) if j in end_sites or j not in has_child]
    return float(np.median(ends)) if ends else 0.0


def forward_kinematics(skeleton: Skeleton, motion: "Motion") -> tuple:
    """World joint positions (frames, joints, 3) and rotations (list of Rotation per joint)."""
    frames = motion.frames
    root_position = np.stack([motion.curve(f"{skeleton.root}.loc_{a}") for a in "xyz"], axis=1)
    positions = np.empty((frames, len(skeleton.joints), 3))
    rotations = []
    for j, joint in enumerate(skeleton.joints):
        angles = np.stack([motion.curve(f"{joint}.rot_{a}") for a in "xyz"], axis=1)
        local = rotations_from_euler(angles)
        parent = skeleton.parents[j]
        if parent < 0:
            positions[:, j] = root_position
            rotations.append(local)
        else:
            positions[:, j] = positions[:, parent] + rotations[parent].apply(skeleton.offsets[j])
            rotations.append(quaternions.compose(rotations[parent], local))
    return positions, rotations


def end_positions(skeleton: Skeleton, positions: np.ndarray, rotations: list) -> dict:
    """World positions (frames, 3) of each end site, keyed by the joint that carries it."""
    return {
        joint: positions[:, skeleton.index(joint)] + rotations[skeleton.index(joint)].apply(offset)
        for joint, offset in skeleton.end_sites.items()
    }


@dataclass(frozen=True)
class Proportions:
    """Segment lengths of a dog in metres (defaults: a Labrador of about 57 cm at the withers)."""

    hip_width: float = 0.090
    lumbar: float = 0.24
    thorax: float = 0.26
    neck: float = 0.22
    head: float = 0.22
    femur: float = 0.20
    tibia: float = 0.21
    metatarsus: float = 0.085
    rear_paw: float = 0.055
    shoulder_width: float = 0.070
    scapula: float = 0.15
    humerus: float = 0.17
    radius: float = 0.18
    metacarpus: float = 0.065
    front_paw: float = 0.050

    def __post_init__(self):
        for name, value in vars(self).items():
            if not value > 0:
                raise GaitAnalogyError(f"proportion {name} must be positive; got {value}")


def canine(p: Proportions = Proportions()) -> Skeleton:
    """The 23-joint dog skeleton, standing with straight vertical limbs at rest (+X forward)."""
    down = np.array([0.0, 0.0, -1.0])
    spec = [
        ("pelvis", None, (0.0, 0.0, 0.0)),
        ("lumbar", "pelvis", (0.04, 0.0, 0.05)),
        ("thorax", "lumbar", (p.lumbar, 0.0, 0.0)),
        ("neck", "thorax", (p.thorax, 0.0, 0.03)),
        ("head", "neck", (p.neck * 0.7, 0.0, p.neck * 0.7)),
    ]
    for side, sign in (("L", 1.0), ("R", -1.0)):
        spec += [
            (f"thigh_{side}", "pelvis", (0.0, sign * p.hip_width, 0.0)),
            (f"shin_{side}", f"thigh_{side}", tuple(p.femur * down)),
            (f"hock_{side}", f"shin_{side}", tuple(p.tibia * down)),
            (f"rear_paw_{side}", f"hock_{side}", tuple(p.metatarsus * down)),
            (f"scapula_{side}", "thorax", (p.thorax - 0.05, sign * p.shoulder_width, 0.02)),
            (f"upper_arm_{side}", f"scapula_{side}", (0.04, 0.0, -p.scapula)),
            (f"forearm_{side}", f"upper_arm_{side}", tuple(p.humerus * down)),
            (f"metacarpus_{side}", f"forearm_{side}", tuple(p.radius * down)),
            (f"front_paw_{side}", f"metacarpus_{side}", tuple(p.metacarpus * down)),
        ]
    joints = tuple(name for name, _, _ in spec)
    parents = tuple(-1 if parent is None else joints.index(parent) for _, parent, _ in spec)
    offsets = np.array([offset for _, _, offset in spec], dtype=np.float64)
    end_sites = {"head": np.array([p.head, 0.0, -0.03])}
    for side in SIDES:
        end_sites[f"rear_paw_{side}"] = np.array([p.rear_paw, 0.0, -0.02])
        end_sites[f"front_paw_{side}"] = np.array([p.front_paw, 0.0, -0.015])
    return Skeleton(joints, parents, offsets, end_sites)
