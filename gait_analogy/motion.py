"""A motion: per-frame curves of a skeleton's degrees of freedom (DOFs).

Conventions used throughout the core:

- ``values`` has shape (frames, dofs); time is axis 0, sampled at ``fps`` frames per second.
- A DOF is named ``"<joint>.<channel>"`` with channel ``loc_x``, ``loc_y``, ``loc_z`` (metres)
  or ``rot_x``, ``rot_y``, ``rot_z`` (degrees, Euler angles, one rotation order for the whole
  skeleton).
- The world is Z-up. The ``root`` joint's ``loc_x`` and ``loc_y`` are its horizontal travel in
  the room; :func:`to_analysis_space` turns them into a velocity in the direction of travel so
  that an analogy does not depend on where, or which way, the dog walked.
"""

from dataclasses import dataclass, replace

import numpy as np

from .errors import GaitAnalogyError

ROTATION_CHANNELS = ("rot_x", "rot_y", "rot_z")
LOCATION_CHANNELS = ("loc_x", "loc_y", "loc_z")
_MIN_TRAVEL_M = 0.05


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


CM_PER_M = 100.0


def pose_features(motion: Motion) -> np.ndarray:
    """Curves (frames, dofs) for pose distances: rotations in degrees, locations in cm.

    One degree weighs as much as one centimetre (or cm/s for the root's travel in analysis
    space), so the large limb motions that set a gait's phase dominate the distance, as they
    do in Kovar and Gleicher's point-cloud distance.
    """
    return motion.values * np.where(motion.location_mask(), CM_PER_M, 1.0)


def unwrap_rotations(motion: Motion) -> Motion:
    """Remove 360-degree jumps from every rotation channel, keeping the first frame's value."""
    values = motion.values.copy()
    mask = motion.rotation_mask()
    values[:, mask] = np.unwrap(values[:, mask], period=360.0, axis=0)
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
    """The same motion with its DOFs in the order of ``names``."""
    columns = [motion.index(n) for n in names]
    return replace(motion, values=motion.values[:, columns], dof_names=tuple(names))


def scale_locations(motion: Motion, factor: float) -> Motion:
    """Scale every location channel by ``factor`` (subject normalization, thesis sec. 3.2)."""
    values = motion.values.copy()
    values[:, motion.location_mask()] *= factor
    return motion.with_values(values)


@dataclass(frozen=True)
class Travel:
    """Where and which way a motion travelled: what :func:`to_analysis_space` took out.

    ``start`` is the root's horizontal position at frame 0 (metres, shape (2,)); ``heading``
    the direction of travel, radians from +X towards +Y.
    """

    start: np.ndarray
    heading: float


def _horizontal_columns(motion: Motion):
    return motion.index(f"{motion.root}.loc_x"), motion.index(f"{motion.root}.loc_y")


def to_analysis_space(motion: Motion) -> tuple:
    """Replace the root's horizontal position by its velocity along and across the travel.

    Returns ``(motion, travel)``: in the returned motion ``root.loc_x`` is the forward speed
    and ``root.loc_y`` the leftward speed (m/s), both in the frame of the overall direction of
    travel; :func:`from_analysis_space` with ``travel`` undoes it. A motion that hardly moves
    (under 5 cm from first to last frame) keeps the room's X axis as its heading.
    """
    ix, iy = _horizontal_columns(motion)
    xy = motion.values[:, [ix, iy]]
    if motion.frames < 2:
        raise GaitAnalogyError("a motion needs at least 2 frames")
    displacement = xy[-1] - xy[0]
    heading = 0.0
    if np.hypot(*displacement) >= _MIN_TRAVEL_M:
        heading = float(np.arctan2(displacement[1], displacement[0]))
    velocity = np.diff(xy, axis=0, append=xy[-1:] + (xy[-1:] - xy[-2:-1])) * motion.fps
    values = motion.values.copy()
    values[:, [ix, iy]] = velocity @ _rotation(-heading).T
    return motion.with_values(values), Travel(start=xy[0].copy(), heading=heading)


def from_analysis_space(motion: Motion, travel: Travel) -> Motion:
    """Integrate the root's velocity back into a position that starts at ``travel.start``."""
    ix, iy = _horizontal_columns(motion)
    velocity = motion.values[:, [ix, iy]] @ _rotation(travel.heading).T
    steps = velocity[:-1] / motion.fps
    xy = travel.start + np.vstack([np.zeros((1, 2)), np.cumsum(steps, axis=0)])
    values = motion.values.copy()
    values[:, [ix, iy]] = xy
    return motion.with_values(values)


def analysed_together(*motions: Motion) -> list:
    """Motions with the same DOFs, each in the first one's DOF order, unwrapped and in
    analysis space: a list of ``(motion, travel)`` (see :func:`to_analysis_space`)."""
    names = same_dofs(*motions)
    return [to_analysis_space(unwrap_rotations(reorder(m, names))) for m in motions]


def _rotation(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s], [s, c]])
