"""A motion: per-frame curves of a skeleton's degrees of freedom (DOFs).

Conventions used throughout the core:

- ``values`` has shape (frames, dofs); time is axis 0, sampled at ``fps`` frames per second.
- A DOF is named ``"<joint>.<channel>"`` with channel ``loc_x``, ``loc_y``, ``loc_z`` (metres)
  or ``rot_x``, ``rot_y``, ``rot_z`` (degrees, Euler angles, one rotation order for the whole
  skeleton).
- A rotation is relative to the joint's parent (``joint_parents``), in frames aligned with the
  armature at rest (as in BVH): the rig's own rest pose and axes, whatever they are.
- The world is Z-up. The ``root`` joint's ``loc_x`` and ``loc_y`` are its horizontal travel in
  the room; :func:`to_analysis_space` turns them into a velocity in the direction of travel and
  takes the heading out of the root's rotation, so that an analogy does not depend on where,
  or which way, the dog walked.
- ``size`` is a length that stands for the subject (the median reach from the root to the
  ends of its chains, :func:`skeleton.reach`; 1.0 m for a Labrador), in the units of the
  locations; distances that
  matter (pose distances, thresholds) are taken relative to it, so no unit is assumed.
"""

from dataclasses import dataclass, replace

import numpy as np

from . import quaternions
from . import skeleton as sk
from .errors import GaitAnalogyError

ROTATION_CHANNELS = ("rot_x", "rot_y", "rot_z")
LOCATION_CHANNELS = ("loc_x", "loc_y", "loc_z")
DEFAULT_SIZE = 1.0  # metres: a Labrador's reach, for motions that do not say
_STRAIGHT = 0.5  # displacement / path length above which the travel gives the heading


@dataclass(frozen=True)
class Motion:
    """Curves of shape (frames, dofs) with their DOF names, frame rate and root joint.

    Examples
    --------
    >>> import numpy as np
    >>> m = Motion(np.zeros((120, 2)), ("pelvis.loc_z", "pelvis.rot_x"), fps=60.0)
    >>> m.frames, m.duration
    (120, 2.0)
    """

    values: np.ndarray
    dof_names: tuple
    fps: float
    root: str = "pelvis"
    joint_parents: tuple = ()  # (joint, parent) pairs; the root's parent is ""
    size: float = DEFAULT_SIZE

    def __post_init__(self):
        values = np.asarray(self.values, dtype=np.float64)
        if values.ndim != 2:
            raise GaitAnalogyError(f"motion curves must be (frames, dofs); got {values.shape}")
        if values.shape[1] != len(self.dof_names):
            raise GaitAnalogyError(
                f"motion has {values.shape[1]} curves but {len(self.dof_names)} DOF names"
            )
        if len(set(self.dof_names)) != len(self.dof_names):
            raise GaitAnalogyError("motion DOF names must be unique")
        if not self.fps > 0:
            raise GaitAnalogyError(f"frame rate must be positive; got {self.fps}")
        if not self.size > 0:
            raise GaitAnalogyError(f"subject size must be positive; got {self.size}")
        object.__setattr__(self, "values", values)
        object.__setattr__(self, "dof_names", tuple(self.dof_names))

    @property
    def frames(self) -> int:
        return self.values.shape[0]

    @property
    def duration(self) -> float:
        """Length in seconds: frames / fps."""
        return self.frames / self.fps

    def index(self, name: str) -> int:
        try:
            return self.dof_names.index(name)
        except ValueError:
            raise GaitAnalogyError(f"motion has no DOF named {name!r}") from None

    def curve(self, name: str) -> np.ndarray:
        """One DOF's curve, shape (frames,)."""
        return self.values[:, self.index(name)]

    def with_values(self, values: np.ndarray) -> "Motion":
        return replace(self, values=values)

    def crop(self, start: int, stop: int) -> "Motion":
        """Frames ``start`` to ``stop - 1`` (0-based, like a slice)."""
        if not 0 <= start < stop <= self.frames:
            raise GaitAnalogyError(
                f"frame range {start}..{stop} is outside the motion's 0..{self.frames}"
            )
        return self.with_values(self.values[start:stop])

    def rotation_mask(self) -> np.ndarray:
        """Boolean (dofs,): True for rotation channels."""
        return np.array([n.rsplit(".", 1)[-1] in ROTATION_CHANNELS for n in self.dof_names])

    def location_mask(self) -> np.ndarray:
        """Boolean (dofs,): True for location channels."""
        return np.array([n.rsplit(".", 1)[-1] in LOCATION_CHANNELS for n in self.dof_names])


LOCATION_WEIGHT = 100.0  # degrees that one subject size of location weighs in pose distances


def pose_features(motion: Motion) -> np.ndarray:
    """Curves (frames, dofs) for pose distances: rotations in degrees, locations in sizes.

    A location (or the root's travel speed in analysis space, per second) of one subject
    ``size`` weighs like 100 degrees: one centimetre of a Labrador like one degree, whatever
    the file's unit, so the large limb motions that set a gait's phase dominate the distance,
    as they do in Kovar and Gleicher's point-cloud distance.
    """
    return motion.values * np.where(motion.location_mask(), LOCATION_WEIGHT / motion.size, 1.0)


def unwrap_rotations(motion: Motion) -> Motion:
    """Remove 360-degree jumps from every rotation channel, keeping the first frame's value."""
    values = motion.values.copy()
    jumping = motion.rotation_mask() & sk.jumping_columns(values)  # the others stay as they are
    if jumping.any():
        values[:, jumping] = sk.unwrap_degrees(values[:, jumping])
    return motion.with_values(values)


def same_dofs(*motions: Motion) -> tuple:
    """The DOF names shared by all ``motions``; raises if they differ."""
    names = motions[0].dof_names
    for other in motions[1:]:
        if set(other.dof_names) != set(names):
            missing = sorted(set(names) ^ set(other.dof_names))
            raise GaitAnalogyError(
                "the motions do not have the same DOFs; differing: " + ", ".join(missing[:8])
            )
    return names


def reorder(motion: Motion, names: tuple) -> Motion:
    """The same motion with its DOFs in the order of ``names`` (``motion`` itself if they are
    in that order)."""
    if tuple(names) == motion.dof_names:
        return motion
    columns = [motion.index(n) for n in names]
    return replace(motion, values=motion.values[:, columns], dof_names=tuple(names))


def scale_locations(motion: Motion, factor: float) -> Motion:
    """Scale every location channel, and the size, by ``factor`` (subject normalization,
    thesis sec. 3.2)."""
    values = motion.values.copy()
    values[:, motion.location_mask()] *= factor
    return replace(motion, values=values, size=motion.size * factor)


@dataclass(frozen=True)
class Travel:
    """Where and which way a motion travelled: what :func:`to_analysis_space` took out.

    ``start`` is the root's horizontal position at frame 0 (shape (2,), the motion's units);
    ``heading`` the direction of travel, radians from +X towards +Y.
    """

    start: np.ndarray
    heading: float


def moved(travel: Travel, distance: np.ndarray) -> Travel:
    """``travel`` starting ``distance`` (2,) further along and across its heading."""
    return Travel(start=travel.start + _rotation(travel.heading) @ np.asarray(distance),
                  heading=travel.heading)


def _horizontal_columns(motion: Motion):
    return motion.index(f"{motion.root}.loc_x"), motion.index(f"{motion.root}.loc_y")


def root_rotation_columns(motion: Motion) -> list | None:
    """The columns of the root's rotation vector (x, y, z), or None for a root without one."""
    names = [f"{motion.root}.rot_{axis}" for axis in "xyz"]
    return [motion.index(n) for n in names] if names[0] in motion.dof_names else None


def heading_of(travel: np.ndarray, /):
    """The heading of horizontal travel: radians from +X towards +Y, in (-pi, pi].

    ``travel``: displacements (x, y first) as a (2,) or (3,) vector, or (n, 2 or more) rows;
    gives a float, or an (n,) array. 0 for no travel. The one heading of the extension: of a
    motion (:func:`heading`), a stride, a frame's step, a placement in the compare layout.

    >>> round(np.degrees(heading_of(np.array([0.0, 2.0, 0.0]))), 1)
    90.0
    """
    travel = np.asarray(travel, dtype=np.float64)
    angles = np.arctan2(travel[..., 1], travel[..., 0])
    return float(angles) if angles.ndim == 0 else angles


def heading(motion: Motion) -> float:
    """The direction the dog travelled, radians from +X towards +Y, taken from the root.

    The direction from the first to the last frame where the path is fairly straight (the
    displacement at least half the path's length); otherwise the mean of the travel direction
    as seen from the root's own frame, turned by the root's rotation, so that a dog that walks
    a circle still has the heading its body mostly faced. 0 for a root that never moves.
    """
    xy = motion.values[:, list(_horizontal_columns(motion))]
    steps = np.diff(xy, axis=0)
    path = float(np.sum(np.hypot(steps[:, 0], steps[:, 1])))
    displacement = xy[-1] - xy[0]
    if path > 0 and np.hypot(*displacement) >= _STRAIGHT * path:
        return heading_of(displacement)
    columns = root_rotation_columns(motion)
    if path == 0 or columns is None:
        return 0.0
    root = sk.quaternions_from_euler(motion.values[:, columns])
    velocity = np.column_stack([steps, np.zeros(len(steps))])
    forward_in_root = quaternions.rotate(quaternions.inverse(root[:-1]), velocity).sum(axis=0)
    facing = quaternions.rotate(root, forward_in_root).sum(axis=0)
    return heading_of(facing)


def _turned_root(motion: Motion, values: np.ndarray, angle: float) -> None:
    """Turn the root's rotation in ``values`` by ``angle`` (radians) about the vertical."""
    columns = root_rotation_columns(motion)
    if columns is None or angle == 0.0:
        return
    turn = quaternions.about_axis("z", [angle])
    values[:, columns] = sk.euler_from_quaternions(
        quaternions.product(turn, sk.quaternions_from_euler(values[:, columns])))


def to_analysis_space(motion: Motion) -> tuple:
    """Take out where and which way the dog walked.

    Returns ``(motion, travel)``: in the returned motion ``root.loc_x`` is the forward speed
    and ``root.loc_y`` the leftward speed (units per second), both in the frame of the
    :func:`heading`, and the root's rotation is turned by minus the heading;
    :func:`from_analysis_space` with ``travel`` undoes it.
    """
    if motion.frames < 2:
        raise GaitAnalogyError("a motion needs at least 2 frames")
    ix, iy = _horizontal_columns(motion)
    xy = motion.values[:, [ix, iy]]
    angle = heading(motion)
    velocity = np.diff(xy, axis=0, append=xy[-1:] + (xy[-1:] - xy[-2:-1])) * motion.fps
    values = motion.values.copy()
    values[:, [ix, iy]] = velocity @ _rotation(-angle).T
    _turned_root(motion, values, -angle)
    return motion.with_values(values), Travel(start=xy[0].copy(), heading=angle)


def from_analysis_space(motion: Motion, travel: Travel) -> Motion:
    """Integrate the root's velocity back into a position that starts at ``travel.start`` and
    turn the root back to the heading."""
    ix, iy = _horizontal_columns(motion)
    velocity = motion.values[:, [ix, iy]] @ _rotation(travel.heading).T
    steps = velocity[:-1] / motion.fps
    xy = travel.start + np.vstack([np.zeros((1, 2)), np.cumsum(steps, axis=0)])
    values = motion.values.copy()
    values[:, [ix, iy]] = xy
    _turned_root(motion, values, travel.heading)
    return motion.with_values(values)


def analysed_together(*motions: Motion, like: Motion | None = None) -> list:
    """Motions with the same DOFs, each in the first one's DOF order (or ``like``'s, whose
    DOFs they must have), unwrapped and in analysis space: a list of ``(motion, travel)``
    (see :func:`to_analysis_space`)."""
    names = same_dofs(*(() if like is None else (like,)), *motions)
    return [to_analysis_space(unwrap_rotations(reorder(m, names))) for m in motions]


def _rotation(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s], [s, c]])
