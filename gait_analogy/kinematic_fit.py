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
from scipy.spatial.transform import Rotation

from . import skeleton as sk

ITERATIONS = 4  # Gauss-Newton steps: from the segment-by-segment frames 3 settle it to 0.1 mm
HINGES = ("shin", "hock", "rear_paw", "forearm", "metacarpus", "front_paw")
# m^2 per radian^2 of a hinge's abduction and twist from its segment frames' (a degree weighs
# as 0.55 mm of marker distance): the markers turn a hinge off its flexion axis only where
# they agree on it, never by following the skin of one of them
HINGE_PRIOR = 1e-3
DAMPING = 1e-6  # m^2 per radian^2 (m^2 per m^2 for the root): of any other turn or move
CHUNK = 1024  # frames fitted together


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
    subtrees = _subtrees(skeleton)
    below = np.stack([np.isin(carrier, joints_below) for joints_below in subtrees]).astype(float)
    pairs = _ancestor_pairs(skeleton)
    prior = _prior(skeleton)
    for start in range(0, root.shape[0], CHUNK):
        part = slice(start, start + CHUNK)
        local[part], root[part] = _fitted(skeleton, local[part], root[part], observed[part],
                                          seen[part], carrier, offsets, below, pairs,
                                          prior)
    worlds = _forward(skeleton, local, root)[1]
    return {joint: worlds[:, j] for j, joint in enumerate(joints)}, root


def _fitted(skeleton, local, root, observed, seen, carrier, offsets, below, pairs, prior):
    """(local rotations (frames, joints, 3, 3), root (frames, 3)) after :data:`ITERATIONS`
    Gauss-Newton steps on the markers ``observed`` (frames, markers, 3) where ``seen``,
    each carried by the joint ``carrier`` (markers,) at ``offsets`` (markers, 3) in its
    frame; ``below`` (joints, markers) 1 where the joint turns the marker; ``pairs`` the
    joints (ancestor, descendant or itself) of :func:`_ancestor_pairs`; ``prior``
    (3 * joints,) the weights of each joint's turn from where it started (the sum of its
    steps' rotation vectors). All frames' steps are solved at once, their normal equations
    made from sums over each joint's markers (:func:`_normal_equations`)."""
    frames, count = root.shape[0], len(skeleton.joints)
    turned = np.zeros((frames, 3 * count))
    weight = seen.astype(float)
    prior_blocks = prior.reshape(count, 3)[:, :, None] * np.eye(3)
    chains = _chains(skeleton)
    for _ in range(ITERATIONS):
        positions, worlds = _forward(skeleton, local, root)
        placed = positions[:, carrier] + np.matmul(worlds[:, carrier],
                                                   offsets[..., None])[..., 0]
        residual = np.where(seen[..., None], placed - observed, 0.0)  # (frames, markers, 3)
        blocks, gradient = _normal_equations(positions, worlds, placed, residual, weight,
                                             below, pairs)
        blocks[:, 1:, 1:][:, np.arange(count), np.arange(count)] += prior_blocks
        blocks[:, 0, 0] += DAMPING * np.eye(3)
        gradient[:, 1:] += prior.reshape(count, 3) * turned.reshape(frames, count, 3)
        step = -_tree_solve(blocks, gradient, chains).reshape(frames, -1)
        root = root + step[:, :3]
        turned += step[:, 3:]
        turns = Rotation.from_rotvec(step[:, 3:].reshape(-1, 3)).as_matrix()
        local = np.matmul(local, turns.reshape(frames, count, 3, 3))
    return local, root


def _normal_equations(positions, worlds, placed, residual, weight, below, pairs):
    """(J^T J (frames, 3 + 3 * joints, 3 + 3 * joints), J^T r (frames, 3 + 3 * joints)) of
    the markers ``placed`` (frames, markers, 3) with ``residual`` (frames, markers, 3) and
    ``weight`` (frames, markers) 1 where seen, over the root's position and each joint's
    turn about its world axes (``worlds`` (frames, joints, 3, 3), at ``positions``
    (frames, joints, 3)).

    A turn of joint j about its axis a moves a marker m below it by w_a x (p_m - P_j): the
    blocks of J^T J are W_j^T [(l_j . l_k) I - l_k l_j^T] W_k summed over the markers below
    both joints (those of the lower one k, l = p_m - P), so they come from the sums over each
    joint's markers of 1, p, p p^T, r and p x r, not from the Jacobian itself.
    """
    frames, count = positions.shape[:2]
    features = np.concatenate([
        weight[..., None], placed * weight[..., None],
        (placed[..., :, None] * placed[..., None, :]).reshape(frames, -1, 9) * weight[..., None],
        residual, np.cross(placed, residual)], axis=2)
    sums = np.matmul(below, features)  # (frames, joints, 19)
    seen, point, square = sums[..., 0], sums[..., 1:4], sums[..., 4:13].reshape(frames, count, 3, 3)
    pulled, turning = sums[..., 13:16], sums[..., 16:19]
    upper, lower = pairs
    # sum over the lower joint's markers of l_k l_j^T, l_k = p - P_k, l_j = p - P_j
    outer = (square[:, lower] - point[:, lower, :, None] * positions[:, upper, None, :]
             - positions[:, lower, :, None] * point[:, lower, None, :]
             + seen[:, lower, None, None] * positions[:, lower, :, None]
             * positions[:, upper, None, :])
    levers = np.trace(outer, axis1=2, axis2=3)[..., None, None] * np.eye(3) - outer
    coupled = np.matmul(worlds[:, upper].transpose(0, 1, 3, 2), np.matmul(levers,
                                                                           worlds[:, lower]))
    blocks = np.zeros((frames, count + 1, count + 1, 3, 3))
    blocks[:, 1 + lower, 1 + upper] = coupled.transpose(0, 1, 3, 2)
    blocks[:, 1 + upper, 1 + lower] = coupled
    moved = point - seen[..., None] * positions  # sum of l_j over each joint's markers
    across = -np.matmul(_cross_matrices(moved), worlds)  # (frames, joints, 3, 3)
    blocks[:, 0, 1:] = across
    blocks[:, 1:, 0] = across.transpose(0, 1, 3, 2)
    blocks[:, 0, 0] = seen[:, 0, None, None] * np.eye(3)
    torque = turning - np.cross(positions, pulled)
    gradient = np.concatenate(
        [pulled[:, :1], np.matmul(worlds.transpose(0, 1, 3, 2), torque[..., None])[..., 0]],
        axis=1)
    return blocks, gradient


def _tree_solve(blocks, gradient, chains):
    """x (frames, nodes, 3) with sum_k blocks[:, i, k] x[:, k] = gradient[:, i] for the
    symmetric positive definite ``blocks`` (frames, nodes, nodes, 3, 3), whose block (i, k)
    is zero unless one of i, k is above the other in the tree whose ``chains`` list each
    node's ancestors (node 0 the root's position, above all). Nodes are eliminated from the
    leaves up, which fills in no other block (a node's ancestors are already all coupled),
    then solved from the root down."""
    blocks, gradient = blocks.copy(), gradient.copy()
    for node in reversed(range(1, blocks.shape[1])):
        above = chains[node]
        coupling = blocks[:, above, node]  # (frames, ancestors, 3, 3)
        inverse = np.linalg.inv(blocks[:, node, node])
        carried = np.matmul(coupling, inverse[:, None])
        blocks[:, above[:, None], above] -= np.matmul(
            carried[:, :, None], blocks[:, node, above][:, None])
        gradient[:, above] -= np.matmul(carried, gradient[:, node, None, :, None])[..., 0]
        blocks[:, node, node] = inverse
    solved = np.empty_like(gradient)
    solved[:, 0] = np.linalg.solve(blocks[:, 0, 0], gradient[:, 0, :, None])[..., 0]
    for node in range(1, blocks.shape[1]):
        above = chains[node]
        rest = gradient[:, node] - np.einsum("faij,faj->fi", blocks[:, node, above],
                                             solved[:, above])
        solved[:, node] = np.matmul(blocks[:, node, node], rest[..., None])[..., 0]
    return solved


def _chains(skeleton):
    """Per node (0 the root's position, 1 + j joint j) the indices (array) of the nodes
    above it, nearest first."""
    chains = [np.array([], dtype=int)]
    for parent in skeleton.parents:
        chains.append(np.concatenate([[1 + parent], chains[1 + parent]]) if parent >= 0
                      else np.array([0]))
    return chains


def _cross_matrices(vectors):
    """The matrices (..., 3, 3) of the cross product with each of ``vectors`` (..., 3)."""
    x, y, z = np.moveaxis(vectors, -1, 0)
    zero = np.zeros_like(x)
    return np.stack([np.stack([zero, -z, y], -1), np.stack([z, zero, -x], -1),
                     np.stack([-y, x, zero], -1)], -2)


def _ancestor_pairs(skeleton):
    """(upper, lower) joint indices (pairs,): every joint with itself and each of its
    ancestors, the pairs whose turns move some of the same markers."""
    upper, lower = [], []
    for k in range(len(skeleton.joints)):
        j = k
        while j >= 0:
            upper.append(j)
            lower.append(k)
            j = skeleton.parents[j]
    return np.array(upper), np.array(lower)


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
