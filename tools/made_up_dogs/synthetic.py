"""Made-up dogs and conditions whose affected motion is known, for the demo and the tests.

A walk is generated from where the paws must be: each paw stays planted on the ground for the
stance part of its stride (the duty factor) and swings forward in an arc for the rest, with the
phase offsets of a footfall pattern (by default a lateral-sequence walk: left hind, left fore,
right hind, right fore, a quarter stride apart; ``FOOTFALLS`` holds trot, pace, diagonal-sequence
walk and gallops). Metatarsus, metacarpus and paw angles follow the stride; hip, stifle,
shoulder and elbow come from two-link inverse kinematics (stifle bending forward, elbow
backward); the spine bends and rolls, the head bobs, the root bobs twice a stride.

A condition is a known change of the motion curves: for chosen DOFs a scale about the dog's own
mean posture and an offset (in the analysis space of :func:`motion.to_analysis_space`, so the
root's forward speed is a DOF), plus a uniform change of duration. Applying the same condition
to another dog gives the true B' of an analogy.
"""

from dataclasses import dataclass, field
from fnmatch import fnmatch

import numpy as np
from scipy.spatial.transform import Rotation

from gait_analogy import skeleton as sk
from gait_analogy.analogy.timewarp import resample
from gait_analogy.errors import GaitAnalogyError
from gait_analogy.motion import Motion, from_analysis_space, to_analysis_space

# Footfall patterns: the stride phase (fraction of a stride after the left hind touchdown) at
# which each paw touches down. A lateral-sequence walk: LH, LF, RH, RF a quarter stride apart.
LATERAL_WALK = {"rear_L": 0.0, "front_L": 0.25, "rear_R": 0.5, "front_R": 0.75}
FOOTFALLS = {
    "lateral_walk": LATERAL_WALK,
    "diagonal_walk": {"rear_L": 0.0, "front_R": 0.25, "rear_R": 0.5, "front_L": 0.75},
    "trot": {"rear_L": 0.0, "front_R": 0.0, "rear_R": 0.5, "front_L": 0.5},
    "pace": {"rear_L": 0.0, "front_L": 0.0, "rear_R": 0.5, "front_R": 0.5},
    # Asymmetric: hind pair, then fore pair; transverse LH RH LF RF, rotary LH RH RF LF.
    "transverse_gallop": {"rear_L": 0.0, "rear_R": 0.1, "front_L": 0.5, "front_R": 0.6},
    "rotary_gallop": {"rear_L": 0.0, "rear_R": 0.1, "front_R": 0.5, "front_L": 0.6},
}
_REACH = 0.95  # the longest a two-link limb is stretched, as a fraction of its length


@dataclass(frozen=True)
class Breed:
    """A dog: proportions, walking speed (m/s), stride frequency (strides/s), duty factor."""

    name: str
    proportions: sk.Proportions
    speed: float
    stride_frequency: float
    duty_factor: float = 0.62
    step_height: float = 0.06
    spine_sway_deg: float = 3.0
    head_carriage_deg: float = 0.0

    @property
    def stride_length(self) -> float:
        return self.speed / self.stride_frequency


BREEDS = {
    "labrador": Breed(
        "Labrador", sk.Proportions(), speed=0.70, stride_frequency=1.00, duty_factor=0.62
    ),
    "german_shepherd": Breed(
        "German Shepherd",
        sk.Proportions(hip_width=0.095, lumbar=0.27, thorax=0.28, neck=0.24, head=0.25,
                       femur=0.23, tibia=0.24, metatarsus=0.095, rear_paw=0.06, scapula=0.17,
                       humerus=0.19, radius=0.20, metacarpus=0.07, front_paw=0.055),
        speed=0.84, stride_frequency=0.92, duty_factor=0.60, step_height=0.07,
        spine_sway_deg=2.5, head_carriage_deg=-6.0,
    ),
    "golden_retriever": Breed(
        "Golden Retriever",
        sk.Proportions(hip_width=0.085, lumbar=0.23, thorax=0.25, neck=0.21, head=0.21,
                       femur=0.19, tibia=0.20, metatarsus=0.08, rear_paw=0.052, scapula=0.145,
                       humerus=0.165, radius=0.17, metacarpus=0.062, front_paw=0.048),
        speed=0.68, stride_frequency=1.04, duty_factor=0.64, step_height=0.055,
        spine_sway_deg=3.5, head_carriage_deg=4.0,
    ),
}


def breed(name: str) -> Breed:
    try:
        return BREEDS[name]
    except KeyError:
        raise GaitAnalogyError(f"unknown breed {name!r}; known: {', '.join(BREEDS)}") from None


def walk(
    dog: Breed,
    *,
    strides: float = 3.0,
    fps: float = 60.0,
    phase: float = 0.0,
    footfall: dict | str = LATERAL_WALK,
) -> Motion:
    """A gait of ``strides`` strides starting at stride ``phase`` (0..1).

    Phase 0 is the left hind paw's touchdown. ``footfall`` gives each limb's touchdown phase
    (keys ``rear_L``, ``front_L``, ``rear_R``, ``front_R``) or names one of ``FOOTFALLS``; the
    default is a lateral-sequence walk. Returns a Motion with the DOFs of
    ``skeleton.canine(dog.proportions)`` at ``fps``.
    """
    footfall = _footfall(footfall)
    skeleton = sk.canine(dog.proportions)
    frames = int(round(strides / dog.stride_frequency * fps))
    if frames < 2:
        raise GaitAnalogyError("a walk needs at least 2 frames")
    t = np.arange(frames) / fps
    stride_phase = phase + dog.stride_frequency * t
    angles = {joint: np.zeros((frames, 3)) for joint in skeleton.joints}
    root = _trunk(dog, skeleton, t, stride_phase, angles, footfall)
    motion = _as_motion(skeleton, root, angles, fps)
    positions, rotations = sk.forward_kinematics(skeleton, motion)
    for limb, offset in footfall.items():
        limb_phase = np.mod(stride_phase - offset, 1.0)
        _solve_limb(dog, skeleton, limb, limb_phase, t, positions, rotations, angles)
    return _as_motion(skeleton, root, angles, fps)


def _footfall(footfall):
    if isinstance(footfall, str):
        if footfall not in FOOTFALLS:
            known = ", ".join(FOOTFALLS)
            raise GaitAnalogyError(f"unknown footfall pattern {footfall!r}; known: {known}")
        footfall = FOOTFALLS[footfall]
    if set(footfall) != set(LATERAL_WALK):
        raise GaitAnalogyError(
            f"a footfall pattern needs a phase for each of {', '.join(LATERAL_WALK)}; "
            f"got {', '.join(footfall) or 'none'}"
        )
    return {limb: float(footfall[limb]) for limb in LATERAL_WALK}


def _as_motion(skeleton, root, angles, fps):
    columns = [root[:, 0], root[:, 1], root[:, 2]]
    for joint in skeleton.joints:
        columns += [angles[joint][:, 0], angles[joint][:, 1], angles[joint][:, 2]]
    return Motion(np.stack(columns, axis=1), skeleton.dof_names(), fps=fps, root=skeleton.root)


def _hip_height(dog: Breed) -> float:
    p = dog.proportions
    stance = dog.duty_factor * dog.stride_length
    reach = _REACH * (p.femur + p.tibia)
    hock_height = 0.02 + p.metatarsus
    horizontal = 0.5 * stance + 0.03
    return hock_height + np.sqrt(max(reach**2 - horizontal**2, (0.5 * reach) ** 2)) * 0.97


def _trunk(dog, skeleton, t, stride_phase, angles, footfall):
    """Root position (frames, 3) and spine, head and scapula angles (written into ``angles``)."""
    w = 2 * np.pi * stride_phase
    p = dog.proportions
    height = _hip_height(dog)
    root = np.stack(
        [dog.speed * t, 0.012 * np.sin(w), height + 0.008 * np.cos(2 * w)], axis=1
    )
    # Pitch the lumbar spine so the shoulders stand where the fore limbs reach.
    front_reach = _REACH * (p.humerus + p.radius)
    front_stance = 0.5 * dog.duty_factor * dog.stride_length + 0.03
    shoulder_height = 0.015 + p.metacarpus + 0.97 * np.sqrt(
        max(front_reach**2 - front_stance**2, (0.5 * front_reach) ** 2)
    )
    rest = skeleton.rest_positions()
    shoulder = rest[skeleton.index("upper_arm_L")]
    trunk_length = np.hypot(shoulder[0], shoulder[2])
    rise = np.clip((shoulder_height - height - shoulder[2]) / trunk_length, -0.5, 0.5)
    pitch = -np.degrees(np.arcsin(rise))
    angles["pelvis"][:] = np.stack(
        [2.0 * np.sin(w + 0.3), 1.5 * np.sin(2 * w + 0.4), 2.0 * np.sin(w + 0.8)], axis=1
    )
    sway = dog.spine_sway_deg
    angles["lumbar"][:] = np.stack(
        [1.0 * np.sin(w), pitch + 1.0 * np.sin(2 * w), sway * np.sin(w + 0.2)], axis=1
    )
    angles["thorax"][:] = np.stack(
        [-1.0 * np.sin(w), 0.8 * np.sin(2 * w + 1.0), -sway * np.sin(w + 0.6)], axis=1
    )
    angles["neck"][:, 1] = -pitch + dog.head_carriage_deg + 3.0 * np.sin(2 * w + 1.5)
    angles["neck"][:, 2] = 2.0 * np.sin(w + 1.0)
    angles["head"][:, 1] = 10.0 + 2.5 * np.sin(2 * w + 2.0)
    for side in sk.SIDES:
        limb = 2 * np.pi * (stride_phase - footfall[f"front_{side}"])
        angles[f"scapula_{side}"][:, 1] = -8.0 * np.cos(limb)
        angles[f"scapula_{side}"][:, 0] = 1.5 * np.sin(limb)
    return root


@dataclass(frozen=True)
class _LimbPlan:
    """Which joints make a limb and how its distal segments move."""

    upper: str  # thigh / upper_arm: two-link IK root
    lower: str  # shin / forearm
    distal: str  # hock / metacarpus (its angle is prescribed)
    paw: str
    knee_forward: bool
    foothold: float  # foothold centre ahead of the proximal joint (m)
    distal_angles: tuple  # (touchdown, toe-off, mid-swing) inclination of the distal segment, deg


_PLANS = {
    "rear": _LimbPlan("thigh", "shin", "hock", "rear_paw", True, 0.02, (25.0, -45.0, -10.0)),
    "front": _LimbPlan("upper_arm", "forearm", "metacarpus", "front_paw", False, 0.04,
                       (-15.0, 35.0, -60.0)),
}


def _distal_inclination(limb_phase, duty, angles_deg):
    """Inclination of the metatarsus / metacarpus (deg; > 0: proximal end behind the paw)."""
    touchdown, toe_off, swing = angles_deg
    stance = limb_phase < duty
    progress = np.where(stance, limb_phase / duty, (limb_phase - duty) / (1 - duty))
    in_stance = touchdown + (toe_off - touchdown) * 0.5 * (1 - np.cos(np.pi * progress))
    linear = toe_off + (touchdown - toe_off) * 0.5 * (1 - np.cos(np.pi * progress))
    in_swing = linear + (swing - 0.5 * (touchdown + toe_off)) * np.sin(np.pi * progress)
    return np.where(stance, in_stance, in_swing)


def _paw_path(dog, limb_phase, foothold):
    """Toe tip ahead of the nominal joint (m) and its height (m), shape (frames,) each."""
    duty = dog.duty_factor
    stance_length = duty * dog.stride_length
    stance = limb_phase < duty
    swing = (limb_phase - duty) / (1 - duty)
    ahead = np.where(
        stance,
        foothold + stance_length * (0.5 - limb_phase / duty),
        foothold + stance_length * (-0.5 + 0.5 * (1 - np.cos(np.pi * swing))),
    )
    height = np.where(stance, 0.0, dog.step_height * np.sin(np.pi * np.clip(swing, 0, 1)))
    return ahead, height, stance


def _solve_limb(dog, skeleton, limb, limb_phase, t, positions, rotations, angles):
    """Joint angles of one limb that put its toe on the planned path (written into angles)."""
    kind, side = limb.split("_")
    plan = _PLANS[kind]
    upper, lower = f"{plan.upper}_{side}", f"{plan.lower}_{side}"
    distal, paw = f"{plan.distal}_{side}", f"{plan.paw}_{side}"
    l1 = np.linalg.norm(skeleton.offsets[skeleton.index(lower)])
    l2 = np.linalg.norm(skeleton.offsets[skeleton.index(distal)])
    l3 = np.linalg.norm(skeleton.offsets[skeleton.index(paw)])
    joint = positions[:, skeleton.index(upper)]
    rest = skeleton.rest_positions()[skeleton.index(upper)]
    ahead, lift, stance = _paw_path(dog, limb_phase, plan.foothold)
    toe = np.stack([dog.speed * t + rest[0] + ahead, np.full_like(t, rest[1]), lift], axis=1)
    # Solve in the limb's plane: the vertical plane through X, leaned to reach the toe sideways.
    reach = toe - joint
    lean = Rotation.from_euler("x", np.arctan2(reach[:, 1], -reach[:, 2])[:, None])
    toe_in_plane = lean.inv().apply(reach)
    swing = np.clip((limb_phase - dog.duty_factor) / (1 - dog.duty_factor), 0, 1)
    paw_pitch = np.where(stance, 0.0, 25.0 * np.sin(np.pi * swing))
    paw_rotation = Rotation.from_euler("y", paw_pitch[:, None], degrees=True)
    knuckle = toe_in_plane - paw_rotation.apply(skeleton.end_sites[paw])
    incline = np.radians(_distal_inclination(limb_phase, dog.duty_factor, plan.distal_angles))
    proximal = knuckle + l3 * np.stack([-np.sin(incline), 0 * incline, np.cos(incline)], axis=1)
    knee = _two_link_knee(proximal, l1, l2, forward=plan.knee_forward)
    twist = 4.0 * np.sin(2 * np.pi * limb_phase + 0.5)
    origin = np.zeros_like(knee)
    chain = [(upper, origin, knee, twist), (lower, knee, proximal, 0.5 * twist),
             (distal, proximal, knuckle, 0.0 * twist)]
    parent_rotation = rotations[skeleton.parents[skeleton.index(upper)]]
    for name, start, end, bone_twist in chain:
        world = lean * _bone_rotation(end - start, bone_twist)
        angles[name][:] = _local_angles(parent_rotation, world)
        parent_rotation = world
    angles[paw][:] = _local_angles(parent_rotation, lean * paw_rotation)


def _two_link_knee(end, l1, l2, *, forward):
    """Middle joint of a two-link chain from the origin to ``end`` in the (x, z) plane."""
    sagittal = end[:, [0, 2]]
    distance = np.clip(np.linalg.norm(sagittal, axis=1), abs(l1 - l2) * 1.01, (l1 + l2) * 0.999)
    direction = sagittal / np.linalg.norm(sagittal, axis=1, keepdims=True)
    cos_angle = np.clip((l1**2 + distance**2 - l2**2) / (2 * l1 * distance), -1, 1)
    angle = np.arccos(cos_angle) * (1 if forward else -1)
    c, s = np.cos(angle), np.sin(angle)
    knee = np.zeros_like(end)
    knee[:, 0] = l1 * (direction[:, 0] * c - direction[:, 1] * s)
    knee[:, 2] = l1 * (direction[:, 0] * s + direction[:, 1] * c)
    return knee


def _bone_rotation(direction, twist_deg):
    """Rotation that turns a bone resting along -Z to ``direction`` (frames, 3), then twists it."""
    pitch = np.arctan2(-direction[:, 0], -direction[:, 2])
    twist = np.broadcast_to(twist_deg, pitch.shape)
    return Rotation.from_euler("y", pitch[:, None]) * Rotation.from_euler(
        "z", twist[:, None], degrees=True
    )


def _local_angles(parent_world, world):
    return sk.euler_from_rotations(parent_world.inv() * world)


@dataclass(frozen=True)
class Change:
    """For DOFs matching ``pattern`` (fnmatch): ``mean + scale * (x - mean) + offset``."""

    pattern: str
    scale: float = 1.0
    offset: float = 0.0


@dataclass(frozen=True)
class Condition:
    """A known gait abnormality: per-DOF changes and a duration factor (> 1: slower)."""

    name: str
    changes: tuple = field(default_factory=tuple)
    duration_scale: float = 1.0


CONDITIONS = {
    "hip_dysplasia": Condition(
        "hip dysplasia",
        (
            Change("thigh_*.rot_y", scale=0.6),  # reduced hip range of motion
            Change("thigh_L.rot_x", offset=-3.0),  # narrow stance
            Change("thigh_R.rot_x", offset=3.0),
            Change("pelvis.loc_z", offset=0.03),  # elevated pelvis (m)
            Change("thorax.rot_y", offset=5.0),  # lowered front end
            Change("pelvis.rot_x", scale=2.5),  # swaying gait: roll ...
            Change("pelvis.loc_y", scale=2.0),  # ... and side-to-side travel
        ),
        duration_scale=1.10,
    ),
    "muscular_dystrophy": Condition(
        "muscular dystrophy",
        (
            Change("pelvis.loc_x", offset=-0.25),  # slower forward speed (m/s): shorter strides
            Change("shin_*.rot_y", scale=0.8, offset=-8.0),  # more stifle extension
            Change("hock_*.rot_y", scale=0.5),  # less hock flexion, a less mobile hock
        ),
        duration_scale=1.25,
    ),
}


def condition(name: str) -> Condition:
    try:
        return CONDITIONS[name]
    except KeyError:
        known = ", ".join(CONDITIONS)
        raise GaitAnalogyError(f"unknown condition {name!r}; known: {known}") from None


def relative_size(dog: Breed) -> float:
    """The dog's skeleton size relative to the default (Labrador) proportions."""
    return sk.canine(dog.proportions).size() / sk.canine(sk.Proportions()).size()


def apply_condition(motion: Motion, cond: Condition, dog: Breed | None = None) -> Motion:
    """The motion with ``cond`` applied: the changed DOFs, then a uniform change of duration.

    Offsets of location DOFs (metres, m/s) are given for a dog of the default proportions and
    scale with ``dog``'s :func:`relative_size`, as the analogy's subject normalization scales
    translations: a condition shortens a big dog's stride by more centimetres.
    """
    analysed, travel = to_analysis_space(motion)
    values = analysed.values.copy()
    size = 1.0 if dog is None else relative_size(dog)
    is_location = motion.location_mask()
    for change in cond.changes:
        columns = [i for i, n in enumerate(motion.dof_names) if fnmatch(n, change.pattern)]
        if not columns:
            raise GaitAnalogyError(f"condition {cond.name!r}: no DOF matches {change.pattern!r}")
        offset = change.offset * np.where(is_location[columns], size, 1.0)
        mean = values[:, columns].mean(axis=0)
        values[:, columns] = mean + change.scale * (values[:, columns] - mean) + offset
    frames = int(round(motion.frames * cond.duration_scale))
    times = np.arange(frames) * (motion.frames - 1) / max(frames - 1, 1)
    stretched = analysed.with_values(resample(values, times))
    return from_analysis_space(stretched, travel)


def add_noise(motion: Motion, *, degrees: float, metres: float, seed: int = 0) -> Motion:
    """Gaussian noise of the given standard deviations on rotations and locations."""
    rng = np.random.default_rng(seed)
    sigma = np.where(motion.rotation_mask(), degrees, np.where(motion.location_mask(), metres, 0))
    return motion.with_values(motion.values + rng.normal(size=motion.values.shape) * sigma)
