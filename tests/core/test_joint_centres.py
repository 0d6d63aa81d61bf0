"""The joint-centre rules one by one, and gap filling."""

import numpy as np
from scipy.spatial.transform import Rotation

from gait_analogy.capture import gaps
from gait_analogy.capture import joint_centres as jc


def test_lateral_marker_rule_moves_half_the_width_plus_a_radius_medially():
    marker = np.array([[0.10, 0.05, 0.30]])
    lateral = np.array([[0.0, 1.0, 0.0]])
    centre = jc.lateral_marker_centre(marker, lateral, width_mm=70.0, radius_m=0.00475)
    assert np.allclose(centre, [[0.10, 0.05 - 0.035 - 0.00475, 0.30]])


def test_paired_rule_moves_both_markers_inwards_by_the_fraction():
    left, right = np.array([[0.0, 0.12, 0.5]]), np.array([[0.0, -0.12, 0.5]])
    hip_l, hip_r = jc.paired_centres(left, right, 0.15)
    assert np.allclose(hip_l, [[0.0, 0.12 - 0.036, 0.5]])
    assert np.allclose(hip_r, [[0.0, -0.12 + 0.036, 0.5]])


def test_frame_is_identity_at_rest_and_follows_a_rotation():
    v0, u0 = np.array([0.04, 0.0, -0.15]), np.array([0.0, 1.0, 0.0])
    turn = Rotation.from_euler("zxy", [[30.0, -10.0, 50.0]], degrees=True)
    at_rest = jc.frame(v0[None], u0[None], v0, u0)
    turned = jc.frame(turn.apply(v0), turn.apply(u0 + 0.3 * v0), v0, u0)
    assert np.allclose(at_rest, np.eye(3))
    assert np.allclose(turned, turn.as_matrix())


def test_rigid_attach_recovers_a_point_fixed_in_a_noisy_cluster():
    rng = np.random.default_rng(0)
    frames = 200
    rotation = Rotation.from_rotvec(rng.normal(scale=0.3, size=(frames, 3)))
    origin = rng.normal(scale=0.2, size=(frames, 3))
    shape = np.array([[0.0, 0, 0], [0.1, 0, 0], [0, 0.08, 0], [0.02, 0.03, 0.09]])
    fixed = np.array([0.05, -0.04, 0.02])
    cluster = [rotation.apply(p) + origin + rng.normal(scale=0.001, size=(frames, 3))
               for p in shape]
    truth = rotation.apply(fixed) + origin
    noisy = truth + rng.normal(scale=0.005, size=(frames, 3))  # a 5 mm wobbly estimate
    noisy[10:20] = np.nan  # the estimate's marker is not seen: the cluster still places it
    attached = jc.rigid_attach(cluster, noisy)
    error = np.sqrt(np.mean(np.sum((attached - truth) ** 2, axis=1)))
    before = np.sqrt(np.nanmean(np.sum((noisy - truth) ** 2, axis=1)))
    assert np.isfinite(attached).all()
    assert error < 0.002 and error < 0.25 * before, (error, before)


def test_short_interior_gaps_are_filled_long_and_edge_gaps_are_kept():
    t = np.linspace(0, 2, 200)
    points = np.stack([np.sin(t), np.cos(t), t], axis=1)
    marker = points.copy()
    marker[50:56] = np.nan  # short
    marker[100:140] = np.nan  # long
    marker[:3] = np.nan  # at the start
    filled, done, left = gaps.fill_gaps({"L_MFEM": marker}, max_gap=10)
    assert [(g.start, g.length) for g in done] == [(50, 6)]
    assert sorted((g.start, g.length) for g in left) == [(0, 3), (100, 40)]
    assert np.abs(filled["L_MFEM"][50:56] - points[50:56]).max() < 1e-6
    assert np.isnan(filled["L_MFEM"][100:140]).all() and np.isnan(filled["L_MFEM"][:3]).all()


def test_lowpass_keeps_a_slow_motion_and_removes_fast_noise():
    rate = 100.0
    t = np.arange(400) / rate
    slow = np.stack([np.sin(2 * np.pi * t)] * 3, axis=1) * 0.1
    noisy = slow + np.random.default_rng(1).normal(scale=0.001, size=slow.shape)
    noisy[200:205] = np.nan
    smooth = gaps.lowpass(noisy, rate, 12.0)
    seen = np.isfinite(smooth).all(axis=1)
    assert np.isnan(smooth[200:205]).all()
    assert np.sqrt(np.mean((smooth[seen] - slow[seen]) ** 2)) < 0.0006
