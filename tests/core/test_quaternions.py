"""The numpy quaternion operations give scipy's rotations, to rounding."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from gait_analogy import quaternions

RNG = np.random.default_rng(7)


def _matrices(quat):
    return Rotation.from_quat(quat).as_matrix()


@pytest.mark.parametrize("order", ["zxy", "xyz", "zyx", "yzx"])
def test_from_euler_is_scipys_extrinsic_rotation(order):
    angles = RNG.uniform(-np.pi, np.pi, (500, 3))
    ours = _matrices(quaternions.from_euler(order, angles))
    np.testing.assert_allclose(ours, Rotation.from_euler(order, angles).as_matrix(), atol=1e-12)


def test_products_of_one_and_many_rotations():
    many, others = Rotation.random(300, random_state=1), Rotation.random(300, random_state=2)
    one = Rotation.random(random_state=3)
    for a, b in [(many, others), (one, many), (many, one)]:
        np.testing.assert_allclose(quaternions.compose(a, b).as_matrix(), (a * b).as_matrix(),
                                   atol=1e-12)
    turned = quaternions.change_of_frame(one.as_quat(), many.as_quat())
    np.testing.assert_allclose(_matrices(turned), (one * many * one.inv()).as_matrix(),
                               atol=1e-12)


def test_rotation_vectors_from_no_turn_to_half_a_turn():
    axes = RNG.normal(size=(400, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    angles = np.concatenate([[0.0, 1e-10, 1e-6], RNG.uniform(0, np.pi, 396), [np.pi]])
    rotations = Rotation.from_rotvec(axes * angles[:, None])
    for quat in (rotations.as_quat(), -rotations.as_quat()):  # both signs of each rotation
        vectors = quaternions.rotation_vectors(quat)
        np.testing.assert_allclose(_matrices(Rotation.from_rotvec(vectors).as_quat()),
                                   rotations.as_matrix(), atol=1e-12)
        np.testing.assert_allclose(np.linalg.norm(vectors, axis=1), angles, atol=1e-9)


def test_quaternions_of_rotation_vectors_from_no_turn_to_more_than_a_turn():
    axes = RNG.normal(size=(400, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    angles = np.concatenate([[0.0, 1e-10, 1e-6], RNG.uniform(0, 3 * np.pi, 396), [np.pi]])
    vectors = axes * angles[:, None]
    quat = quaternions.from_rotation_vectors(vectors)
    np.testing.assert_allclose(np.linalg.norm(quat, axis=1), 1.0, atol=1e-15)
    np.testing.assert_allclose(quat, Rotation.from_rotvec(vectors).as_quat(), atol=1e-15)


def test_matrices_of_quaternions_of_any_length():
    rotations = Rotation.random(200, random_state=4)
    np.testing.assert_allclose(quaternions.matrices(3.0 * rotations.as_quat()),
                               rotations.as_matrix(), atol=1e-12)


@pytest.mark.parametrize("order", ["zxy", "xyz", "zyx", "yzx", "xzy", "yxz"])
def test_euler_angles_are_scipys_also_in_gimbal_lock(order):
    rotations = Rotation.random(500, random_state=5)
    np.testing.assert_allclose(quaternions.to_euler(order, rotations.as_quat()),
                               rotations.as_euler(order), rtol=0, atol=1e-12)
    locked = Rotation.from_euler(order, [[0.3, np.pi / 2, 0.2], [-1.0, -np.pi / 2, 0.4]])
    with pytest.warns(UserWarning, match="Gimbal lock"):
        expected = locked.as_euler(order)
    np.testing.assert_allclose(quaternions.to_euler(order, locked.as_quat()), expected,
                               rtol=0, atol=1e-12)
    back = quaternions.from_euler(order, quaternions.to_euler(order, rotations.as_quat()))
    np.testing.assert_allclose(_matrices(back), rotations.as_matrix(), atol=1e-12)


def test_vectors_turned_mean_rotations_and_rotations_of_matrices_are_scipys():
    rotations = Rotation.random(300, random_state=6)
    vectors = RNG.normal(size=(300, 3))
    np.testing.assert_allclose(quaternions.rotate(rotations.as_quat(), vectors),
                               rotations.apply(vectors), atol=1e-12)
    np.testing.assert_allclose(quaternions.rotate(rotations[0].as_quat(), vectors),
                               rotations[0].apply(vectors), atol=1e-12)
    near = Rotation.from_rotvec(0.3 * RNG.normal(size=(300, 3))) * rotations[0]
    np.testing.assert_allclose(_matrices(quaternions.mean(near.as_quat())),
                               near.mean().as_matrix(), atol=1e-12)
    float32 = rotations.as_matrix().astype(np.float32)  # not orthogonal to 1e-12
    np.testing.assert_allclose(quaternions.from_matrices(float32),
                               Rotation.from_matrix(float32).as_quat(), atol=1e-12)
    one = rotations[1].as_matrix()
    np.testing.assert_allclose(quaternions.from_matrices(one),
                               Rotation.from_matrix(one).as_quat(), atol=1e-12)
