"""Unit quaternions over many frames at once, as numpy arrays in scipy's (x, y, z, w) order.

scipy's ``Rotation`` takes milliseconds per call for some operations on 10,000 rotations
(products, ``from_euler``, ``as_rotvec``), which a long capture pays per joint, and importing
it takes about 0.14 s (with scipy.linalg); these are the same operations elementwise in numpy,
to rounding. Shapes: (n, 4) or (4,) quaternions, broadcast as numpy does; angles in radians.
"""

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from scipy.spatial.transform import Rotation

_AXES = "xyz"


def _components(quat):
    """The components of quaternions (..., 4) (or vectors (..., 3)), each as a view."""
    return np.moveaxis(np.asarray(quat, dtype=np.float64), -1, 0)


def product(a, b):
    """Hamilton products ``a b``: the rotation ``b`` then ``a``."""
    ax, ay, az, aw = _components(a)
    bx, by, bz, bw = _components(b)
    return np.stack([aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw,
                     aw * bw - ax * bx - ay * by - az * bz], axis=-1)


def inverse(quat):
    """The inverse of unit quaternions."""
    return np.asarray(quat, dtype=np.float64) * (-1.0, -1.0, -1.0, 1.0)


def change_of_frame(frame, quat):
    """``frame quat frame^-1``: the rotations ``quat`` seen from the frame turned by ``frame``."""
    return product(frame, product(quat, inverse(frame)))


def about_axis(axis, angles):
    """Turns by ``angles`` (n,) radians about the fixed axis ``axis`` ("x", "y" or "z")."""
    angles = np.asarray(angles, dtype=np.float64)
    quat = np.zeros((len(angles), 4))
    quat[:, _AXES.index(axis)] = np.sin(angles / 2)
    quat[:, 3] = np.cos(angles / 2)
    return quat


def from_euler(order, angles):
    """Rotations from Euler angles (n, 3) in radians about fixed axes (extrinsic, as scipy's
    lower-case ``order`` such as "zxy"): column k turns about ``order[k]``, the first first."""
    columns = _components(angles)
    quat = [np.zeros(columns.shape[1])] * 4  # about_axis(order[0], columns[0]), by component
    quat[_AXES.index(order[0])], quat[3] = np.sin(columns[0] / 2), np.cos(columns[0] / 2)
    for k in (1, 2):
        quat = _turned(_AXES.index(order[k]), columns[k], quat)
    return np.stack(quat, axis=-1)


def _turned(k, angles, quat):
    """The components (x, y, z, w) of ``about_axis(axis k, angles) quat`` (the product's terms
    that are not zero, in :func:`product`'s order) from those of ``quat``."""
    s, c = np.sin(angles / 2), np.cos(angles / 2)
    i, j = (k + 1) % 3, (k + 2) % 3
    out = [None] * 4
    out[k] = c * quat[k] + s * quat[3]
    out[i] = c * quat[i] - s * quat[j]
    out[j] = c * quat[j] + s * quat[i]
    out[3] = c * quat[3] - s * quat[k]
    return out


def rotation_vectors(quat):
    """Rotation vectors (n, 3) in radians, angles within [0, pi], of unit quaternions (n, 4)."""
    x, y, z, w = _components(quat)
    flipped = w < 0  # -quat: the same rotation, by at most half a turn
    sine = np.sqrt(x * x + y * y + z * z)
    angle = 2 * np.arctan2(sine, np.where(flipped, -w, w))
    scale = np.full_like(angle, 2.0)  # angle / sine tends to 2 towards no rotation
    turned = sine > 1e-12
    scale[turned] = angle[turned] / sine[turned]
    scale[flipped] *= -1.0
    return np.stack([x * scale, y * scale, z * scale], axis=-1)


def from_rotation_vectors(vectors):
    """Unit quaternions (n, 4) of rotation vectors (n, 3) in radians (undoes
    :func:`rotation_vectors`)."""
    x, y, z = _components(vectors)
    angle = np.sqrt(x * x + y * y + z * z)
    # sin(angle / 2) / angle, which tends to 1/2 towards no rotation
    scale = np.divide(np.sin(angle / 2), angle, out=np.full_like(angle, 0.5), where=angle > 0)
    return np.stack([x * scale, y * scale, z * scale, np.cos(angle / 2)], axis=-1)


def matrices(quat):
    """(n, 3, 3) rotation matrices of quaternions (n, 4), normalised first."""
    quat = np.asarray(quat, dtype=np.float64)
    x, y, z, w = np.moveaxis(quat / np.linalg.norm(quat, axis=-1, keepdims=True), -1, 0)
    out = np.empty(quat.shape[:-1] + (3, 3))
    out[..., 0, 0] = 1 - 2 * (y * y + z * z)
    out[..., 0, 1] = 2 * (x * y - z * w)
    out[..., 0, 2] = 2 * (x * z + y * w)
    out[..., 1, 0] = 2 * (x * y + z * w)
    out[..., 1, 1] = 1 - 2 * (x * x + z * z)
    out[..., 1, 2] = 2 * (y * z - x * w)
    out[..., 2, 0] = 2 * (x * z - y * w)
    out[..., 2, 1] = 2 * (y * z + x * w)
    out[..., 2, 2] = 1 - 2 * (x * x + y * y)
    return out


def to_euler(order, quat):
    """Euler angles (n, 3) in radians, each within [-pi, pi], of unit quaternions (n, 4) about
    fixed axes (extrinsic; ``order`` of three different axes, as scipy's lower-case
    ``order`` such as "zxy"): undoes :func:`from_euler` as scipy's ``as_euler`` does
    (Bernardes and Viollet's method), the third angle 0 where the second is within 1e-7 of
    0 or pi (gimbal lock)."""
    i, j, k = (_AXES.index(axis) for axis in order)
    sign = (i - j) * (j - k) * (k - i) // 2
    q = _components(quat)
    a, b = q[3] - q[j], q[i] + q[k] * sign
    c, d = q[j] + q[3], q[k] * sign - q[i]
    half_sum, half_diff = np.arctan2(b, a), np.arctan2(d, c)
    middle = 2 * np.arctan2(np.hypot(c, d), np.hypot(a, b))
    near_zero, near_half = np.abs(middle) <= 1e-7, np.abs(middle - np.pi) <= 1e-7
    regular = ~(near_zero | near_half)
    first = np.where(regular, half_sum - half_diff,
                     np.where(near_zero, 2 * half_sum, -2 * half_diff))
    third = np.where(regular, half_sum + half_diff, 0.0) * sign
    angles = np.stack([first, middle - np.pi / 2, third], axis=-1)
    return (angles + np.pi) % (2 * np.pi) - np.pi


def rotate(quat, vectors):
    """``vectors`` (..., 3) turned by unit quaternions (..., 4), as scipy's ``apply``."""
    return np.einsum("...ij,...j->...i", matrices(quat), vectors)


def mean(quat):
    """The mean rotation (4,) of quaternions (n, 4), as scipy's ``Rotation.mean``: the
    eigenvector of the largest eigenvalue of their mean outer product (its sign is either)."""
    quat = np.asarray(quat, dtype=np.float64)
    quat = quat / np.linalg.norm(quat, axis=-1, keepdims=True)
    return np.linalg.eigh(quat.T @ quat / len(quat))[1][:, -1]


def from_matrices(matrix):
    """Unit quaternions (..., 4) of rotation matrices (..., 3, 3), as scipy's
    ``from_matrix``: a matrix not orthogonal to 1e-12 (float32 data, say) is first replaced
    by the nearest orthogonal one."""
    matrix = np.array(matrix, dtype=np.float64)
    crooked = ~np.all(np.isclose(matrix @ np.swapaxes(matrix, -1, -2), np.eye(3), rtol=0,
                                 atol=1e-12), axis=(-2, -1))
    if np.any(crooked):
        u, _, vt = np.linalg.svd(matrix[crooked])
        matrix[crooked] = u @ vt
    m = matrix
    trace = m[..., 0, 0] + m[..., 1, 1] + m[..., 2, 2]
    cases = np.stack([  # Shepperd's four ways, the one of the largest of its terms taken
        [1 - trace + 2 * m[..., 0, 0], m[..., 1, 0] + m[..., 0, 1],
         m[..., 2, 0] + m[..., 0, 2], m[..., 2, 1] - m[..., 1, 2]],
        [m[..., 1, 0] + m[..., 0, 1], 1 - trace + 2 * m[..., 1, 1],
         m[..., 2, 1] + m[..., 1, 2], m[..., 0, 2] - m[..., 2, 0]],
        [m[..., 2, 0] + m[..., 0, 2], m[..., 2, 1] + m[..., 1, 2],
         1 - trace + 2 * m[..., 2, 2], m[..., 1, 0] - m[..., 0, 1]],
        [m[..., 2, 1] - m[..., 1, 2], m[..., 0, 2] - m[..., 2, 0],
         m[..., 1, 0] - m[..., 0, 1], 1 + trace]])  # (case, component, ...)
    choice = np.argmax(np.stack([m[..., 0, 0], m[..., 1, 1], m[..., 2, 2], trace]), axis=0)
    quat = np.moveaxis(np.take_along_axis(cases, choice[None, None], axis=0)[0], 0, -1)
    return quat / np.linalg.norm(quat, axis=-1, keepdims=True)


def compose(a: "Rotation", b: "Rotation") -> "Rotation":
    """``a * b`` of scipy rotations (one or many each), by :func:`product`."""
    from scipy.spatial.transform import Rotation

    return Rotation.from_quat(product(a.as_quat(), b.as_quat()))
