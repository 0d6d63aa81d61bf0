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

from .. import skeleton as sk

ITERATIONS = 4  # Gauss-Newton steps: from the segment-by-segment frames 3 settle it to 0.1 mm
HINGES = ("shin", "hock", "rear_paw", "forearm", "metacarpus", "front_paw")
# m^2 per radian^2 of a hinge's abduction and twist from its segment frames' (a degree weighs
# as 0.55 mm of marker distance): the markers turn a hinge off its flexion axis only where
# they agree on it, never by following the skin of one of them
HINGE_PRIOR = 1e-3
DAMPING = 1e-6  # m^2 per radian^2 (m^2 per m^2 for the root): of any other turn or move
CHUNK = 256  # frames fitted together (their arrays stay in the processor's caches)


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
    pairs, plan = _ancestor_pairs(skeleton), _elimination(skeleton)
    prior = _prior(skeleton)
    for start in range(0, root.shape[0], CHUNK):
        part = slice(start, start + CHUNK)
        local[part], root[part] = _fitted(skeleton, local[part], root[part], observed[part],
                                          seen[part], carrier, offsets, below, pairs,
                                          plan, prior)
    worlds = _forward(skeleton, local, root)[1]
    return {joint: worlds[:, j] for j, joint in enumerate(joints)}, root


def _fitted(skeleton, local, root, observed, seen, carrier, offsets, below, pairs, plan,
            prior):
    """(local rotations (frames, joints, 3, 3), root (frames, 3)) after :data:`ITERATIONS`
    Gauss-Newton steps on the markers ``observed`` (frames, markers, 3) where ``seen``,
    each carried by the joint ``carrier`` (markers,) at ``offsets`` (markers, 3) in its
    frame; ``below`` (joints, markers) 1 where the joint turns the marker; ``pairs`` the
    joints (ancestor, descendant or itself) of :func:`_ancestor_pairs`, ``plan`` the
    solve's of :func:`_elimination`; ``prior`` (3 * joints,) the weights of each joint's
    turn about its own axes from where it started (the sum of its steps' rotation vectors).
    All frames' steps are solved at once, about the world axes, their normal equations made
    from sums over each joint's markers (:func:`_normal_equations`)."""
    frames, count = root.shape[0], len(skeleton.joints)
    weights = prior.reshape(count, 3)
    turned = np.zeros((frames, count, 3))
    weight = seen.astype(float)
    diagonal = 1 + count + np.flatnonzero(pairs[0] == pairs[1])  # each joint's own block
    for _ in range(ITERATIONS):
        positions, worlds = _forward(skeleton, local, root)
        placed = positions[:, carrier] + _times(worlds[:, carrier], offsets)
        residual = np.where(seen[..., None], placed - observed, 0.0)  # (frames, markers, 3)
        blocks, gradient = _normal_equations(positions, placed, residual, weight, below, pairs)
        # the prior is on each joint's turn about its own axes: in world axes W diag(w) W^T
        axes = worlds.transpose(1, 2, 3, 0)  # (joints, 3, 3, frames)
        blocks[diagonal] += np.einsum("jikf,jk,jlkf->jilf", axes, weights, axes)
        blocks[0] += DAMPING * np.eye(3)[..., None]
        gradient[1:] += np.einsum("jikf,jkf->jif", axes,
                                  (weights * turned).transpose(1, 2, 0))
        step = -_tree_solve(blocks, gradient, plan)
        root = root + step[:, 0]
        own = np.einsum("fjki,fjk->fji", worlds, step[:, 1:])  # each turn in its joint's axes
        turned += own
        turns = Rotation.from_rotvec(own.reshape(-1, 3)).as_matrix()
        local = np.einsum("fjik,fjkl->fjil", local, turns.reshape(frames, count, 3, 3))
    return local, root


def _normal_equations(positions, placed, residual, weight, below, pairs):
    """(J^T J's blocks (1 + joints + pairs, 3, 3, frames) in the order of
    :func:`_elimination`, J^T r (1 + joints, 3, frames)) of the markers ``placed`` (frames,
    markers, 3) with ``residual`` (frames, markers, 3) and ``weight`` (frames, markers) 1
    where seen, over the root's position (node 0) and each joint's turn about the world axes
    at its ``positions`` (frames, joints, 3).

    A turn of joint j about the axis a moves a marker m below it by a x (p_m - P_j): the
    blocks of J^T J are (l_j . l_k) I - l_k l_j^T summed over the markers below both joints
    (those of the lower one k, l = p_m - P), so they come from the sums over each joint's
    markers of 1, p, p p^T, r and p x r, not from the Jacobian itself.
    """
    frames, count = positions.shape[:2]
    # frames last, along which numpy's products of 3 x 3 matrices are fastest
    at, placed, residual = (np.ascontiguousarray(a.transpose(2, 1, 0))
                            for a in (positions, placed, residual))  # (3, joints or markers,
    weight = np.ascontiguousarray(weight.T)  # frames)
    features = np.concatenate([
        weight[None], placed * weight, (placed[:, None] * placed[None]).reshape(9, -1, frames)
        * weight, residual, np.cross(placed, residual, axis=0)])  # (19, markers, frames)
    sums = np.matmul(below, features)  # (19, joints, frames)
    seen, point, square = sums[0], sums[1:4], sums[4:13].reshape(3, 3, count, frames)
    pulled, turning = sums[13:16], sums[16:19]
    moved = point - seen * at  # sum of l_j = p - P_j over each joint's markers
    centred = (square - point[:, None] * at[None] - at[:, None] * point[None]
               + seen * at[:, None] * at[None])  # sum of l_j l_j^T
    upper, lower = pairs
    # sum over the lower joint's markers of l_k l_j^T = l_k l_k^T + l_k (P_k - P_j)^T
    outer = centred[:, :, lower] + moved[:, None, lower] * (at[None, :, lower]
                                                            - at[None, :, upper])
    coupled = -outer
    coupled[[0, 1, 2], [0, 1, 2]] += outer[0, 0] + outer[1, 1] + outer[2, 2]
    x, y, z = moved
    zero = np.zeros_like(x)
    across = np.stack([np.stack([zero, z, -y]), np.stack([-z, zero, x]),
                       np.stack([y, -x, zero])])  # -[moved]x
    own = seen[0] * np.eye(3)[..., None]
    blocks = np.concatenate([own[:, :, None], across, coupled], axis=2)
    torque = turning - np.cross(at, pulled, axis=0)
    gradient = np.concatenate([pulled[:, :1], torque], axis=1)
    return (np.ascontiguousarray(blocks.transpose(2, 0, 1, 3)),
            np.ascontiguousarray(gradient.transpose(1, 0, 2)))


def _tree_solve(blocks, gradient, plan):
    """x (frames, nodes, 3) of J^T J x = J^T r, from ``blocks`` (blocks, 3, 3, frames) of
    J^T J (symmetric positive definite) and ``gradient`` (nodes, 3, frames) J^T r, both
    overwritten, in the order of :func:`_elimination` ``plan``: nodes eliminated from the
    leaves up, which fills in no block (a node's ancestors are already all coupled), then
    solved from the root down."""
    steps, top = plan
    for node, above, column, own, higher, nearer, updated in steps:
        coupling = blocks[column]  # (ancestors, 3, 3, frames): blocks (ancestor, node)
        inverse = _inverse(blocks[own])
        carried = np.einsum("aijf,jkf->aikf", coupling, inverse)
        blocks[updated] -= np.einsum("pijf,pkjf->pikf", carried[higher], coupling[nearer])
        gradient[above] -= np.einsum("aijf,jf->aif", carried, gradient[node])
        blocks[own] = inverse
    solved = np.empty_like(gradient)
    solved[0] = np.einsum("ijf,jf->if", _inverse(blocks[top]), gradient[0])
    for node, above, column, own, *_ in reversed(steps):
        rest = gradient[node] - np.einsum("ajif,ajf->if", blocks[column], solved[above])
        solved[node] = np.einsum("ijf,jf->if", blocks[own], rest)
    return solved.transpose(2, 0, 1)


def _inverse(matrices):
    """The inverses (3, 3, frames) of ``matrices`` (3, 3, frames), by their cofactors."""
    (a, b, c), (d, e, f), (g, h, i) = matrices
    cofactors = np.array([[e * i - f * h, c * h - b * i, b * f - c * e],
                          [f * g - d * i, a * i - c * g, c * d - a * f],
                          [d * h - e * g, b * g - a * h, a * e - b * d]])
    return cofactors / (a * cofactors[0, 0] + b * cofactors[1, 0] + c * cofactors[2, 0])


def _elimination(skeleton):
    """(steps, index of the root position's own block): per joint, from the last up to the
    root, its node, the nodes above it (0 the root's position, 1 + j joint j; nearest first), the
    indices of their blocks with it, of its own block, and of the pairs of them (higher,
    nearer: positions among the nodes above) with the indices of their blocks, for
    :func:`_tree_solve`. Blocks are ordered as :func:`_normal_equations` makes them: the
    root position's own, its blocks with each joint, then the joints'
    :func:`_ancestor_pairs`."""
    count = len(skeleton.joints)
    upper, lower = _ancestor_pairs(skeleton)
    index = {pair: i for i, pair in enumerate(
        [(0, 0)] + [(0, 1 + j) for j in range(count)]
        + list(zip((1 + upper).tolist(), (1 + lower).tolist(), strict=True)))}
    chains = []
    for parent in skeleton.parents:
        chains.append(np.concatenate([[1 + parent], chains[parent]]) if parent >= 0
                      else np.array([0]))
    steps = []
    for node in reversed(range(1, count + 1)):
        above = chains[node - 1]
        higher, nearer = np.tril_indices(len(above))
        steps.append((node, above, np.array([index[a, node] for a in above.tolist()]),
                      index[node, node], higher, nearer,
                      np.array([index[pair] for pair in zip(above[higher].tolist(),
                                                            above[nearer].tolist(),
                                                            strict=True)])))
    return steps, index[0, 0]


def _times(matrices, vectors):
    """Each of ``matrices`` (..., 3, 3) times its vector of ``vectors`` (..., 3)."""
    return np.einsum("...ij,...j->...i", matrices, vectors)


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
