"""BVH files as numpy arrays, for tests, benchmarks and the known-answer tools (not shipped).

A :class:`Bvh` holds a file's hierarchy and channels exactly as written: joint names, parent
indices, rest offsets (joints, 3) in the file's units and axes, each joint's channel names,
end sites, the frame time and the channel data (frames, channels). :func:`local_rotations` and
:func:`positions` do forward kinematics the way Blender's importer reads a file: a joint's
rotation is the product of its rotation channels in the order listed, the root's position
channels are its absolute position (the root's OFFSET is not added).

The transforms (:func:`turned`, :func:`translated`, :func:`scaled`, :func:`rest_changed`,
:func:`reordered`) change how a capture is written, never the motion it holds.
"""

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from gait_analogy.units import bvh_hierarchy

ROTATION_CHANNELS = ("Xrotation", "Yrotation", "Zrotation")
POSITION_CHANNELS = ("Xposition", "Yposition", "Zposition")


@dataclass(frozen=True)
class Bvh:
    """One BVH file: hierarchy, rest offsets (joints, 3), channels and data (frames, channels)."""

    joints: tuple
    parents: tuple
    offsets: np.ndarray
    channels: tuple  # per joint: tuple of channel names as listed
    end_sites: dict  # joint index -> (3,) offset
    frame_time: float
    data: np.ndarray

    @property
    def frames(self) -> int:
        return self.data.shape[0]

    @property
    def fps(self) -> float:
        return 1.0 / self.frame_time

    def columns(self, j: int) -> dict:
        """Channel name -> column of ``data`` for joint ``j``."""
        start = sum(len(c) for c in self.channels[:j])
        return {name: start + k for k, name in enumerate(self.channels[j])}

    def index(self, name: str) -> int:
        return self.joints.index(name)


def read(path) -> Bvh:
    """Parse a BVH file."""
    tokens = Path(path).read_text().split()
    hierarchy = bvh_hierarchy(tokens)
    joints, channels, i = hierarchy.joints, hierarchy.channels, hierarchy.motion
    frames = int(tokens[i + 2])
    frame_time = float(tokens[i + 5])
    width = sum(len(c) for c in channels)
    data = np.array(tokens[i + 6 : i + 6 + frames * width], dtype=np.float64)
    return Bvh(joints, hierarchy.parents, np.array(hierarchy.offsets), channels, hierarchy.ends,
               frame_time, data.reshape(frames, width))


def write(bvh: Bvh, path) -> Path:
    """Write ``bvh`` as a BVH file (joints in depth-first order, as the format lists them)."""
    lines = ["HIERARCHY"]
    children = {}
    for j, parent in enumerate(bvh.parents):
        children.setdefault(parent, []).append(j)

    def emit(j, depth):
        pad = "  " * depth
        lines.append(f"{pad}{'ROOT' if bvh.parents[j] < 0 else 'JOINT'} {bvh.joints[j]}")
        lines.append(pad + "{")
        lines.append(f"{pad}  OFFSET " + " ".join(f"{v:.6f}" for v in bvh.offsets[j]))
        lines.append(f"{pad}  CHANNELS {len(bvh.channels[j])} " + " ".join(bvh.channels[j]))
        for child in children.get(j, []):
            emit(child, depth + 1)
        if j in bvh.end_sites:
            lines.extend([f"{pad}  End Site", pad + "  {",
                      f"{pad}    OFFSET " + " ".join(f"{v:.6f}" for v in bvh.end_sites[j]),
                      pad + "  }"])
        lines.append(pad + "}")

    order = []

    def visit(j):
        order.append(j)
        for child in children.get(j, []):
            visit(child)

    visit(0)
    emit(0, 0)
    columns = [bvh.columns(j)[name] for j in order for name in bvh.channels[j]]
    lines += ["MOTION", f"Frames: {bvh.frames}", f"Frame Time: {bvh.frame_time:.7f}"]
    lines += [" ".join(f"{v:.6f}" for v in row) for row in bvh.data[:, columns]]
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_text("\n".join(lines) + "\n")
    return Path(path)


def _order(channels) -> str:
    return "".join(c[0] for c in channels if c in ROTATION_CHANNELS)


def local_rotations(bvh: Bvh) -> list:
    """Each joint's rotation relative to its parent, a Rotation of (frames,) per joint."""
    out = []
    for j in range(len(bvh.joints)):
        columns = bvh.columns(j)
        order = _order(bvh.channels[j])
        if not order:
            out.append(Rotation.identity(bvh.frames))
            continue
        angles = bvh.data[:, [columns[f"{axis}rotation"] for axis in order]]
        out.append(Rotation.from_euler(order.upper(), angles, degrees=True))
    return out


def root_positions(bvh: Bvh) -> np.ndarray:
    """The root's position (frames, 3): its position channels, else its offset."""
    columns = bvh.columns(0)
    out = np.tile(bvh.offsets[0], (bvh.frames, 1))
    for k, name in enumerate(POSITION_CHANNELS):
        if name in columns:
            out[:, k] = bvh.data[:, columns[name]]
    return out


def world(bvh: Bvh, rotations=None, root=None) -> tuple:
    """Forward kinematics: joint positions (frames, joints, 3) and world Rotations per joint."""
    rotations = local_rotations(bvh) if rotations is None else rotations
    root = root_positions(bvh) if root is None else root
    positions = np.empty((root.shape[0], len(bvh.joints), 3))
    worlds = []
    for j, parent in enumerate(bvh.parents):
        if parent < 0:
            positions[:, j] = root
            worlds.append(rotations[j])
        else:
            positions[:, j] = positions[:, parent] + worlds[parent].apply(bvh.offsets[j])
            worlds.append(worlds[parent] * rotations[j])
    return positions, worlds


def positions(bvh: Bvh) -> np.ndarray:
    """Joint positions and end-site positions (frames, joints + ends, 3), file units."""
    joint_positions, worlds = world(bvh)
    ends = [joint_positions[:, j] + worlds[j].apply(offset)
            for j, offset in sorted(bvh.end_sites.items())]
    return np.concatenate([joint_positions, np.stack(ends, axis=1)], axis=1) if ends else \
        joint_positions


def with_motion(bvh: Bvh, rotations: list, root: np.ndarray) -> Bvh:
    """The same file with new local rotations (one Rotation of (frames,) per joint) and root
    positions (frames, 3), written in each joint's own channel order, continuous angles."""
    frames = root.shape[0]
    data = np.zeros((frames, bvh.data.shape[1]))
    for j in range(len(bvh.joints)):
        columns = bvh.columns(j)
        order = _order(bvh.channels[j])
        if order:
            angles = np.unwrap(rotations[j].as_euler(order.upper(), degrees=True), period=360.0,
                               axis=0)
            for k, axis in enumerate(order):
                data[:, columns[f"{axis}rotation"]] = angles[:, k]
        for k, name in enumerate(POSITION_CHANNELS):
            if name in columns:
                data[:, columns[name]] = root[:, k] if j == 0 else bvh.offsets[j][k]
    return replace(bvh, data=data)


def turned(bvh: Bvh, degrees: float, up: int = 1) -> Bvh:
    """The capture walked ``degrees`` turned about the vertical (the file's axis ``up``)."""
    axis = np.zeros(3)
    axis[up] = 1.0
    turn = Rotation.from_rotvec(np.radians(degrees) * axis)
    rotations = local_rotations(bvh)
    rotations[0] = turn * rotations[0]
    return with_motion(bvh, rotations, turn.apply(root_positions(bvh)))


def translated(bvh: Bvh, shift) -> Bvh:
    """The capture moved by ``shift`` (3,) in the file's units."""
    return with_motion(bvh, local_rotations(bvh), root_positions(bvh) + np.asarray(shift))


def scaled(bvh: Bvh, factor: float) -> Bvh:
    """The capture written in another unit: every length multiplied by ``factor``."""
    ends = {j: v * factor for j, v in bvh.end_sites.items()}
    moved = replace(bvh, offsets=bvh.offsets * factor, end_sites=ends)
    return with_motion(moved, local_rotations(bvh), root_positions(bvh) * factor)


def rest_changed(bvh: Bvh, changes: list) -> Bvh:
    """The same motion over another rest pose: joint j's frame turned by ``changes[j]``.

    With W_j the world rotations, the new ones are W_j C_j, so the local rotations become
    C_p^-1 R_j C_j, the offsets C_p^-1 o_j and the end sites C_j^-1 e_j.
    """
    rotations = local_rotations(bvh)
    new_rotations, offsets, ends = [], bvh.offsets.copy(), {}
    for j, parent in enumerate(bvh.parents):
        change = changes[j]
        if parent < 0:
            new_rotations.append(rotations[j] * change)
        else:
            new_rotations.append(changes[parent].inv() * rotations[j] * change)
            offsets[j] = changes[parent].inv().apply(bvh.offsets[j])
        if j in bvh.end_sites:
            ends[j] = change.inv().apply(bvh.end_sites[j])
    moved = replace(bvh, offsets=offsets, end_sites=ends)
    return with_motion(moved, new_rotations, root_positions(bvh))


def reordered(bvh: Bvh, order: str) -> Bvh:
    """The same motion with every joint's rotation channels in ``order`` (e.g. "XYZ")."""
    rotations = local_rotations(bvh)
    channels = tuple(
        tuple(c for c in chans if c in POSITION_CHANNELS)
        + tuple(f"{axis}rotation" for axis in order) if _order(chans) else chans
        for chans in bvh.channels
    )
    widths = [len(c) for c in channels]
    empty = replace(bvh, channels=channels, data=np.zeros((bvh.frames, sum(widths))))
    return with_motion(empty, rotations, root_positions(bvh))


def cropped(bvh: Bvh, start: int, stop: int) -> Bvh:
    """Frames ``start`` to ``stop - 1``."""
    return replace(bvh, data=bvh.data[start:stop].copy())



def from_motion(skeleton, motion) -> Bvh:
    """A core skeleton and motion (Z-up, metres, the core's Euler order) as a Bvh."""
    from gait_analogy import skeleton as sk

    order = "".join(axis for axis in sk.EULER_ORDER[::-1]).upper()  # extrinsic zxy == YXZ
    channels, columns = [], []
    for j, joint in enumerate(skeleton.joints):
        rotation = tuple(f"{axis}rotation" for axis in order)
        if j == 0:
            channels.append(POSITION_CHANNELS + rotation)
            columns += [motion.curve(f"{joint}.loc_{a}") for a in "xyz"]
        else:
            channels.append(rotation)
        columns += [motion.curve(f"{joint}.rot_{a.lower()}") for a in order]
    ends = {skeleton.index(j): np.asarray(v, float) for j, v in skeleton.end_sites.items()}
    return Bvh(tuple(skeleton.joints), tuple(skeleton.parents), np.asarray(skeleton.offsets),
               tuple(channels), ends, 1.0 / motion.fps, np.stack(columns, axis=1))


def to_motion(bvh: Bvh, template):
    """The core motion a Bvh written by :func:`from_motion` holds, with ``template``'s DOF
    names and fields (a Motion of the same skeleton) and the Bvh's frames and frame rate."""
    columns = {}
    for j, joint in enumerate(bvh.joints):
        for channel, column in bvh.columns(j).items():
            kind = "loc" if channel in POSITION_CHANNELS else "rot"
            columns[f"{joint}.{kind}_{channel[0].lower()}"] = column
    values = bvh.data[:, [columns[name] for name in template.dof_names]]
    return replace(template, values=values, fps=bvh.fps)


def in_axes(bvh: Bvh, matrix) -> Bvh:
    """The same capture in other axes: positions p become M p, every frame M W M^-1."""
    turn = Rotation.from_matrix(matrix)
    rotations = local_rotations(bvh)
    moved = with_motion(bvh, [turn * rotations[0], *rotations[1:]],
                        turn.apply(root_positions(bvh)))
    return rest_changed(moved, [turn.inv()] * len(bvh.joints))
