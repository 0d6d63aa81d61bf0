"""The whole skeleton fitted to all markers at once (multi-body kinematic optimisation).

Lu and O'Connor 1999 ("Bone position estimation from skin marker co-ordinates using global
optimisation with joint constraints", J Biomech 32:129-134): each marker sits at a fixed
place in its segment's frame, the segments are joined at their joints with the bone lengths
of the skeleton, and every frame's pose (the root's position and each joint's rotation) is
the one that puts the markers nearest, by least squares over all of them. A marker that the
skin moves over its bone is outvoted by the others of its segment and of the segments
joined to it, where a segment oriented by its own two or three markers and its joint centres
(each from one lateral marker) follows each of them.

Arrays are per frame: positions (frames, 3) m, rotations (frames, 3, 3) world, identity
where the segment is posed as at rest.
"""

import numpy as np
from scipy.linalg import cho_factor, cho_solve
from scipy.spatial.transform import Rotation

from . import skeleton as sk

ITERATIONS = 4  # Gauss-Newton steps: from the segment-by-segment frames 3 settle it to 0.1 mm
HINGES = ("shin", "hock", "rear_paw", "forearm", "metacarpus", "front_paw")
# m^2 per radian^2 of a hinge's abduction and twist from its segment frames' (a degree weighs
# as 0.55 mm of marker distance): the markers turn a hinge off its flexion axis only where
# they agree on it, never by following the skin of one of them
HINGE_PRIOR = 1e-3
DAMPING = 1e-6  # m^2 per radian^2 (m^2 per m^2 for the root): of any other turn or move
CHUNK = 256  # frames fitted together (the arrays of one step: about 25 MB)


def fit_pose(skeleton: sk.Skeleton, rotations: dict, root: np.ndarray, markers: dict,
             owners: dict) -> tuple:
    """(world rotations {joint: (frames, 3, 3)}, root position (frames, 3)) of ``skeleton``
    that best put the ``markers`` ({label: (frames, 3) m, NaN where not seen}) carried by
    the joints ``owners`` ({label: joint}), starting from ``rotations`` and ``root``.

    Each marker's place in its segment's frame is its median over the frames, from the
    starting pose; every frame is then fitted on its own (Gauss-Newton on the root's
    position and every joint's rotation, each joint's turn from its start weighed by
    :func:`_prior`), the markers it does not see left out. Joints come before their
    children in ``skeleton``.
    """
    joints = skeleton.joints
    labels = [label for label in markers if owners.get(label) in joints
              and np.isfinite(markers[label]).all(axis=1).any()]
    carrier = np.array([skeleton.index(owners[label]) for label in labels])
    seen = np.stack([np.isfinite(markers[label]).all(axis=1) for label in labels], axis=1)
    observed = np.nan_to_num(np.stack([markers[label] for label in labels], axis=1))
    local = _local_rotations(skeleton, rotations)
    root = np.asarray(root, dtype=np.float64).copy()
    positions, worlds = _forward(skeleton, local, root)
    offsets = np.nanmedian(np.matmul(
        worlds[:, carrier].transpose(0, 1, 3, 2),
        np.where(seen[..., None], observed - positions[:, carrier], np.nan)[..., None])[..., 0],
        axis=0)
    below = [np.flatnonzero(np.isin(carrier, joints_below)) for joints_below in
             _subtrees(skeleton)]
    prior = _prior(skeleton)
    for start in range(0, root.shape[0], CHUNK):
        part = slice(start, start + CHUNK)
        local[part], root[part] = _fitted(skeleton, local[part], root[part], observed[part],
                                          seen[part], carrier, offsets, below, prior)
    worlds = _forward(skeleton, local, root)[1]
    return {joint: worlds[:, j] for j, joint in enumerate(joints)}, root


def _fitted(skeleton, local, root, observed, seen, carrier, offsets, below, prior):
    """(local rotations (frames, joints, 3, 3), root (frames, 3)) after :data:`ITERATIONS`
    Gauss-Newton steps on the markers ``observed`` (frames, markers, 3) where ``seen``,
    each carried by the joint ``carrier`` (markers,) at ``offsets`` (markers, 3) in its
    frame; ``below`` the markers each joint turns; ``prior`` (3 * joints,) the weights of
    each joint's turn from where it started (the sum of its steps' rotation vectors)."""
    frames, count = root.shape[0], len(skeleton.joints)
    turned = np.zeros((frames, 3 * count))
    for _ in range(ITERATIONS):
        positions, worlds = _forward(skeleton, local, root)
        placed = positions[:, carrier] + np.matmul(worlds[:, carrier],
                                                   offsets[..., None])[..., 0]
        residual = np.where(seen[..., None], placed - observed, 0.0)  # (frames, markers, 3)
        jacobian = np.zeros((frames, len(carrier), 3, 3 + 3 * count))
        jacobian[..., :3] = np.where(seen[..., None, None], np.eye(3), 0.0)
        for j, moved in enumerate(below):
            lever = placed[:, moved] - positions[:, j, None]  # (frames, k, 3)
            for axis in range(3):
                column = jacobian[..., 3 + 3 * j + axis]  # a view (frames, markers, 3)
                column[:, moved] = np.where(seen[:, moved, None],
                                            np.cross(worlds[:, j, None, :, axis], lever), 0.0)
        flat = jacobian.reshape(frames, -1, 3 + 3 * count)
        normal = np.matmul(flat.transpose(0, 2, 1), flat)
        normal[:, 3:, 3:] += np.diag(prior)
        normal[:, :3, :3] += DAMPING * np.eye(3)
        gradient = np.matmul(flat.transpose(0, 2, 1), residual.reshape(frames, -1, 1))[..., 0]
        gradient[:, 3:] += prior * turned
        step = -np.stack([cho_solve(cho_factor(n), g)
                          for n, g in zip(normal, gradient, strict=True)])
        root = root + step[:, :3]
        turned += step[:, 3:]
        turns = Rotation.from_rotvec(step[:, 3:].reshape(-1, 3)).as_matrix()
        local = np.matmul(local, turns.reshape(frames, count, 3, 3))
    return local, root


def _local_rotations(skeleton, rotations):
    """Each joint's rotation in its parent's frame (frames, joints, 3, 3)."""
    out = []
    for j, joint in enumerate(skeleton.joints):
        parent = skeleton.parents[j]
        world = rotations[joint]
        out.append(world if parent < 0 else np.einsum(
            "fji,fjk->fik", rotations[skeleton.joints[parent]], world))
    return np.stack(out, axis=1)


def _forward(skeleton, local, root):
    """Joint positions (frames, joints, 3) and world rotations (frames, joints, 3, 3)."""
    frames, count = local.shape[:2]
    positions = np.empty((frames, count, 3))
    worlds = np.empty_like(local)
    for j, parent in enumerate(skeleton.parents):
        if parent < 0:
            positions[:, j], worlds[:, j] = root, local[:, j]
        else:
            positions[:, j] = positions[:, parent] + worlds[:, parent] @ skeleton.offsets[j]
            worlds[:, j] = worlds[:, parent] @ local[:, j]
    return positions, worlds


def _subtrees(skeleton):
    """Per joint, the indices (array) of it and every joint below it."""
    below = [[j] for j in range(len(skeleton.joints))]
    for j in reversed(range(len(skeleton.joints))):
        parent = skeleton.parents[j]
        if parent >= 0:
            below[parent] += below[j]
    return [np.array(b) for b in below]


def _prior(skeleton):
    """Weights (3 * joints,) m^2 per radian^2 of each joint's turn about its own axes (x, y,
    z: abduction, flexion, twist) from the starting pose."""
    values = np.full((len(skeleton.joints), 3), DAMPING)
    for j, joint in enumerate(skeleton.joints):
        if joint.rsplit("_", 1)[0] in HINGES:
            values[j, [0, 2]] = HINGE_PRIOR
    return values.ravel()
