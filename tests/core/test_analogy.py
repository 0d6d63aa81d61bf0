"""The analogy A : A' :: B : B' on motion curves: the properties the method must have."""

from dataclasses import replace

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from gait_analogy import skeleton
from gait_analogy.analogy import fit as analogy_fit
from gait_analogy.analogy import (
    limb_change,
    limb_rhythm,
    over_strides,
    pose_space,
    root_change,
    timewarp,
    timing,
)
from gait_analogy.analogy import transfer as analogy
from gait_analogy.analogy.timewarp import resample
from gait_analogy.gait import paws as pw
from gait_analogy.motion import Motion, scale_locations
from tools.made_up_dogs import synthetic


def rotation_rms(result, truth):
    """RMS joint-angle error in degrees after bringing both to the truth's length."""
    values = resample(result.values, np.linspace(0, result.frames - 1, truth.frames))
    mask = truth.rotation_mask()
    return float(np.sqrt(np.mean((values[:, mask] - truth.values[:, mask]) ** 2)))


def test_fit_recovers_a_constant_scale_and_offset():
    t = np.linspace(0, 6 * np.pi, 360)[:, None]
    healthy = 20 * np.sin(t) + 5
    fit = analogy_fit.fit(healthy, 0.6 * (healthy - healthy.mean()) + healthy.mean() + 4.0)
    assert np.allclose(fit.a, 0.6, atol=1e-3)
    assert np.allclose(fit.b, 4.0, atol=1e-2)


def mid_swing_change(degrees=12.0):
    """Three strides of a joint's swing (degrees, (180, 1)) and the same with ``degrees`` more
    flexion for a fifth of each stride around mid-swing (a paw lifted higher), plus noise."""
    phase = np.arange(180)[:, None] / 60.0
    healthy = 20 * np.sin(2 * np.pi * phase) + 6 * np.sin(4 * np.pi * phase + 1.0)
    distance = (phase - 0.8 + 0.5) % 1.0 - 0.5
    window = np.where(np.abs(distance) < 0.2, np.cos(np.pi * distance / 0.4) ** 2, 0.0)
    noise = np.random.default_rng(2).normal(0.0, 0.3, phase.shape)
    return healthy, healthy + degrees * window + noise, window


def test_a_change_at_some_phases_is_carried_as_it_is_not_as_a_scale():
    """A change that comes and goes with the stride is carried to a dog that swings 40 % further
    at those phases only: within 1.5 degrees there, within 1 degree elsewhere. Fitted with
    a(t) (the change in part taken for a scale of the whole swing) it moved the other phases
    of the bigger swing by up to 2.4 degrees (a = 0.71)."""
    healthy, affected, window = mid_swing_change()
    target = 1.4 * healthy
    for share, elsewhere in ((analogy.SCALE_SHARE, 1.0), (0.0, 2.0)):
        change = analogy_fit.fit(healthy, affected, min_scale_share=share).apply(target) - target
        outside = np.abs(change[window == 0]).max()
        if share:
            assert outside < elsewhere, outside
            assert np.abs(change - 12.0 * window).max() < 1.5
        else:
            assert outside > elsewhere, outside


def test_a_change_of_range_is_still_carried_as_a_scale():
    """A swing cut by a third (with capture noise) is a scale: a = 0.65 within 0.02."""
    healthy, _, _ = mid_swing_change()
    noise = np.random.default_rng(3).normal(0.0, 0.3, healthy.shape)
    fit = analogy_fit.fit(healthy, 0.65 * healthy + noise, min_scale_share=analogy.SCALE_SHARE)
    assert np.allclose(fit.a, 0.65, atol=0.02)


def test_the_travel_keeps_what_repeats_in_every_stride_not_what_differs(labrador):
    """b(t) of the root's travel with a steady change of speed (2 cm a stride), a lurch in
    every stride (3 mm) and a wobble that differs from stride to stride (the alignment's
    tenths of a frame at a trot, 5 mm): the trend and the lurch stay within 1 mm RMS, the
    wobble is cut to a quarter of its RMS, the other DOFs keep their b(t)."""
    frames = np.arange(labrador.frames, dtype=np.float64)
    phase = frames / 50.0  # a stride of 50 frames
    b = np.random.default_rng(4).normal(size=labrador.values.shape)
    travel = [labrador.index(f"{labrador.root}.loc_{axis}") for axis in "xy"]
    kept_part = 0.02 * phase + 0.003 * np.sin(2 * np.pi * phase + 0.5)
    wobble = 0.005 * np.sin(2 * np.pi * 2.5 * phase)
    b[:, travel[0]] = kept_part + wobble
    b[:, travel[1]] = wobble
    spatial = analogy_fit.Fit(a=np.ones_like(b), b=b, source_mean=np.zeros(b.shape[1]))
    kept = over_strides.travel_over_strides(spatial, labrador, phase)

    def rms(values):
        return float(np.sqrt(np.mean(values**2)))

    assert rms(kept.b[:, travel[0]] - kept_part) < 0.001
    assert rms(kept.b[:, travel[1]]) < 0.25 * rms(wobble)
    others = np.setdiff1d(np.arange(b.shape[1]), travel)
    np.testing.assert_array_equal(kept.b[:, others], b[:, others])


def test_the_trunks_roll_with_the_stride_moves_to_bs_phase(labrador):
    """b(t) of the root's roll: 3 degrees with A's stride phase, where A's phase at B's
    frames leads B's by a fifth of a stride (a pose alignment of two unlike walks), plus a
    steady change of 1 degree a stride; then with that lead wandering by 0.1 of a stride
    along the walk. The roll comes at B's phase (within 0.05 degree RMS), the steady change
    stays; with a lead of 0.03 of a stride (the footfalls' own precision) b(t) stays as it
    is, as do the other DOFs' b(t)."""
    frames = np.arange(labrador.frames, dtype=np.float64)
    phase = frames / 50.0
    roll = labrador.index(f"{labrador.root}.rot_x")
    b = np.random.default_rng(5).normal(size=labrador.values.shape)
    steady = phase - phase.mean()
    spatial = analogy_fit.Fit(a=np.ones_like(b), b=b, source_mean=np.zeros(b.shape[1]))
    wandering = 0.2 + 0.1 * np.sqrt(2) * np.sin(2 * np.pi * frames / frames[-1])
    for lead, expected in ((0.2, 3 * np.sin(2 * np.pi * phase)),
                           (wandering, 3 * np.sin(2 * np.pi * phase)), (0.03, None)):
        b[:, roll] = 3 * np.sin(2 * np.pi * (phase + lead)) + steady
        moved = root_change.root_turns_at_phase(spatial, labrador, phase + lead, phase)
        if expected is None:
            np.testing.assert_array_equal(moved.b, b)
            continue
        assert np.sqrt(np.mean((moved.b[:, roll] - steady - expected) ** 2)) < 0.05
        others = np.setdiff1d(np.arange(b.shape[1]),
                              [labrador.index(f"{labrador.root}.rot_{axis}") for axis in "xyz"])
        np.testing.assert_array_equal(moved.b[:, others], b[:, others])


def test_a_limbs_change_is_made_by_bs_own_swing(labrador):
    """A's hind limb, at B's frames through a pose alignment of two unlike walks, swings
    30 degrees a fifth of a stride ahead of B's 20 (B's own limbs keep other lags), a
    forelimb 0.03 of a stride; the condition cuts each limb's range to 0.7, plays it 0.05 of
    a stride ahead and flexes it 2 degrees more. B' gets B's own swing cut to 0.7, 0.05 of
    B's stride ahead and 2 degrees more in both limbs (within 0.1 degree RMS; A's change as
    it is 8.6 degrees RMS off at the knee, moved to B's phase but sized for A's swing 2.8).
    The DOFs of no limb keep their change, and where every limb is within 0.035 of a stride
    of B's (walks the alignment matches) nothing changes."""
    frames = np.arange(labrador.frames, dtype=np.float64)
    phase = 3 * frames / labrador.frames + 0.3  # three strides
    hind, fore = ("thigh_L", "shin_L"), ("scapula_L",)
    dofs = {limb: [f"{joint}.rot_{axis}" for joint in limb for axis in "xyz"]
            for limb in (hind, fore)}

    def swing(size, lead, k):
        return size * np.sin(2 * np.pi * (phase + lead) + k)

    def made(lags):
        values = labrador.values.copy()
        healthy, affected = values.copy(), values.copy()
        for limb, lag in zip((hind, fore), lags, strict=True):
            for k, dof in enumerate(dofs[limb]):
                column = labrador.index(dof)
                values[:, column] = swing(20, 0, k)
                healthy[:, column] = swing(30, lag, k)
                affected[:, column] = 0.7 * swing(30, lag + 0.05, k) + 2
        b = np.random.default_rng(7).normal(size=values.shape)
        spatial = analogy_fit.Fit(a=np.ones_like(b), b=b, source_mean=np.zeros(b.shape[1]))
        return b, values, limb_change.limbs_at_their_phase(
            spatial, labrador.with_values(values), healthy, affected, phase, (hind, fore))

    b, values, result = made((0.2, 0.03))
    limb_columns = [labrador.index(dof) for limb in (hind, fore) for dof in dofs[limb]]
    for limb in (hind, fore):
        for k, dof in enumerate(dofs[limb]):
            column = labrador.index(dof)
            at_b = 0.7 * swing(20, 0.05, k) + 2 - values[:, column]
            assert np.sqrt(np.mean((result.b[:, column] - at_b) ** 2)) < 0.1, dof
    assert np.all(result.a[:, limb_columns] == 1.0)
    knee = labrador.index("shin_L.rot_y")
    as_it_is = 0.7 * swing(30, 0.25, 4) - swing(30, 0.2, 4) + 2
    assert np.sqrt(np.mean((as_it_is - (0.7 * swing(20, 0.05, 4) + 2 - values[:, knee])) ** 2)) > 8
    others = np.setdiff1d(np.arange(b.shape[1]), limb_columns)
    np.testing.assert_array_equal(result.b[:, others], b[:, others])
    b, _, result = made((0.035, 0.03))
    np.testing.assert_array_equal(result.b, b)
    np.testing.assert_array_equal(result.a, 1.0)


def test_the_limbs_are_judged_by_their_lag_together(labrador):
    """Four limbs, A's at B's frames each swinging some share of a stride off B's. As on the
    uncut real sessions (0.155, 0.10, 0.095 and 0.115 of a stride: 0.13 together) and on a
    stretch where every limb is a little under a tenth (0.095, 0.095, 0.09, 0.095), every
    limb's change is made by B's own swing; as on the noisy marker captures (0.04, 0.01,
    0.03, 0.01: 0.02 together) or with every limb within 0.05, the change stays as it is.
    Each side of the cut-off by 0.02 of a stride is decided the same way."""
    frames = np.arange(labrador.frames, dtype=np.float64)
    phase = 3 * frames / labrador.frames + 0.3  # three strides
    limbs = (("thigh_L", "shin_L"), ("scapula_L", "upper_arm_L"), ("thigh_R", "shin_R"),
             ("scapula_R", "upper_arm_R"))

    def changed(lags):
        values = labrador.values.copy()
        healthy, affected = values.copy(), values.copy()
        for limb, lag in zip(limbs, lags, strict=True):
            for k, column in enumerate(labrador.index(f"{joint}.rot_{axis}")
                                       for joint in limb for axis in "xyz"):
                values[:, column] = 20 * np.sin(2 * np.pi * phase + k)
                healthy[:, column] = 30 * np.sin(2 * np.pi * (phase + lag) + k)
                affected[:, column] = 0.7 * healthy[:, column] + 2
        b = np.random.default_rng(3).normal(size=values.shape)
        spatial = analogy_fit.Fit(a=np.ones_like(b), b=b, source_mean=np.zeros(b.shape[1]))
        result = limb_change.limbs_at_their_phase(spatial, labrador.with_values(values), healthy,
                                              affected, phase, limbs)
        return not np.array_equal(result.b, b)

    assert changed((-0.155, -0.10, -0.095, -0.115))
    assert changed((0.095, 0.095, 0.09, 0.095))
    assert not changed((-0.04, 0.01, -0.03, 0.01))
    assert not changed((0.05, 0.05, 0.05, 0.05))
    assert changed((limb_change.LIMB_LAG + 0.02,) * 4)
    assert not changed((limb_change.LIMB_LAG - 0.02,) * 4)


def test_a_still_dof_gets_the_constant_change(labrador):
    """A DOF that A does not move, offset by 3 degrees in A': B gets the 3 degrees, whatever
    B's own curve does (no scale or lead is found in a curve that does not move)."""
    frames = np.arange(100, dtype=np.float64)
    healthy = np.full((100, 1), 4.0)
    target = 10 * np.sin(frames / 8)[:, None]
    change = limb_change.change_by_own_motion(healthy, healthy + 3, target)
    np.testing.assert_allclose(change, 3.0, atol=1e-9)


def _knee(frames, stride, duty, rise=0.0, swing=0.5):
    """A walking leg of two segments 1 long: the knee's flexion (degrees, (frames,)) from the
    hip-to-paw distance, 1.8 and straighter at mid-stance, ``swing`` shorter at mid-swing,
    with the hip ``rise`` higher and the paw kept on the floor through the stance (reached
    over 3 frames after touchdown and before lift-off); and the stance (frames,)."""
    into = np.mod(np.arange(frames) / stride, 1.0)
    stance = into < duty
    planted = np.clip(np.minimum(into, duty - into) * stride / 3, 0, 1)
    distance = np.where(stance, 1.8 + 0.1 * np.sin(np.pi * into / duty) + rise * planted,
                        1.8 - swing * np.sin(np.pi * (into - duty) / (1 - duty)))
    return 180 - np.degrees(np.arccos((2 - distance ** 2) / 2)), stance


def test_a_planted_stance_and_a_stiffer_swing_land_on_bs_longer_stance():
    """The knee of a leg kept planted with the hip 8 % of the leg higher, its swing flexing
    40 % less: A with each paw down 0.6 of a 50-frame stride, B 0.75 of 64 frames. Made
    separately in stance and swing (from the paws' contacts), B's knee gets its own change
    (15 degrees RMS) within 2.5 degrees RMS, where one fit over the whole stride is 4.7 off."""
    healthy, a_stance = _knee(128, 50, 0.6)
    affected, _ = _knee(128, 50, 0.6, rise=0.08, swing=0.3)
    target, b_stance = _knee(128, 64, 0.75)
    truth, _ = _knee(128, 64, 0.75, rise=0.08, swing=0.3)
    weights = [limb_change.stance_weights(np.column_stack([stance] * 4), 60.0)[:, 0]
               for stance in (a_stance, b_stance)]
    change = limb_change.change_by_stance_and_swing(healthy[:, None], affected[:, None],
                                                target[:, None], *weights)[:, 0]
    single = limb_change.change_by_own_motion(healthy[:, None], affected[:, None],
                                          target[:, None])[:, 0]

    def rms(values):
        return np.sqrt(np.mean(values ** 2))

    assert rms(truth - target) > 14
    assert rms(change - (truth - target)) < 2.5
    assert rms(single - (truth - target)) > 4.5


def test_with_the_paws_contacts_the_hind_limbs_change_lands_on_bs_stance(labrador):
    """Every limb of A at B's frames a fifth of a stride ahead of B's (an alignment of two
    unlike walks), each paw down 0.6 of A's stride and 0.75 of B's; the condition holds each
    joint 5 degrees further through its stance (reached in 3 frames) and swings it 30 % less
    about its mean. With the paws' contacts the hind limbs get their own change (4.7 degrees
    RMS) within 1.1 degrees RMS, where one fit over the stride is 2.7 off; the forelimbs
    the change of one fit."""
    rig = skeleton.canine(synthetic.breed("labrador").proportions)
    paws = {label: rig.index(paw) for label, paw in zip(pw.PAW_LABELS, skeleton.PAWS, strict=True)}
    limbs = [[rig.joints[j] for j in chain] for chain in pw.limb_chains(rig.parents,
                                                                          paws).values()]
    frames = np.arange(labrador.frames, dtype=np.float64)
    phase = 3 * frames / labrador.frames

    def held(lag, duty):  # the stance (frames,) and its share of the 5 degrees, in 3 frames
        into = np.mod(phase + lag, 1.0)
        return into < duty, np.clip(np.minimum(into, duty - into) * labrador.frames / 9, 0, 1)

    def affected_by(curve, held_share):
        return curve + 5 * held_share - 0.3 * (curve - curve.mean()) * (1 - held_share)

    (a_stance, a_held), (b_stance, b_held) = held(0.2, 0.6), held(0.0, 0.75)
    values = labrador.values.copy()
    healthy, affected, truth = values.copy(), values.copy(), values.copy()
    for limb in limbs:
        for k, column in enumerate(labrador.index(f"{joint}.rot_{axis}") for joint in limb
                                   for axis in "xyz"):
            values[:, column] = 20 * np.sin(2 * np.pi * phase + k)
            healthy[:, column] = 30 * np.sin(2 * np.pi * (phase + 0.2) + k)
            affected[:, column] = affected_by(healthy[:, column], a_held)
            truth[:, column] = affected_by(values[:, column], b_held)
    stances = [limb_change.stance_weights(np.column_stack([stance] * 4), labrador.fps)
               for stance in (a_stance, b_stance)]
    spatial = analogy_fit.Fit(a=np.ones_like(values), b=np.zeros_like(values),
                          source_mean=np.zeros(values.shape[1]))
    result = limb_change.limbs_at_their_phase(spatial, labrador.with_values(values), healthy,
                                          affected, phase, limbs, stances=stances)
    for paw, limb in enumerate(limbs):
        columns = [labrador.index(f"{joint}.rot_{axis}") for joint in limb for axis in "xyz"]
        single = limb_change.change_by_own_motion(healthy[:, columns], affected[:, columns],
                                              values[:, columns])
        if paw in (0, 2):
            true = truth[:, columns] - values[:, columns]
            assert np.sqrt(np.mean((result.b[:, columns] - true) ** 2)) < 1.1
            assert np.sqrt(np.mean((single - true) ** 2)) > 2.5
        else:
            np.testing.assert_array_equal(result.b[:, columns], single)


def test_a_change_alike_in_stance_and_swing_keeps_the_single_fit():
    """A hip's range cut to 0.7 throughout the stride, on noisy curves: the split explains
    hardly more of A' - A than one fit, and B gets the change of one fit as it is."""
    rng = np.random.default_rng(3)
    healthy, a_stance = _knee(128, 50, 0.6)
    target, b_stance = _knee(128, 64, 0.75)
    affected = 0.7 * (healthy - healthy.mean()) + healthy.mean() + rng.normal(0, 0.5, 128)
    weights = [limb_change.stance_weights(np.column_stack([stance] * 4), 60.0)[:, 0]
               for stance in (a_stance, b_stance)]
    curves = healthy[:, None], affected[:, None], target[:, None]
    np.testing.assert_array_equal(limb_change.change_by_stance_and_swing(*curves, *weights),
                                  limb_change.change_by_own_motion(*curves))


def test_stance_weights_blend_at_touchdown_and_liftoff():
    """A stance of frames 10-49 at 60 fps: full weight from 8 frames (0.13 s) inside it, none
    8 frames into the swing, a half between the last swing frame and touchdown."""
    contact = np.zeros((60, 4), dtype=bool)
    contact[10:50] = True
    weights = limb_change.stance_weights(contact, 60.0)
    assert np.all(weights[18:42] > 0.99) and np.all(weights[:2] < 0.01)
    np.testing.assert_allclose(limb_change.stance_weights(contact, 60.0, np.array([9.5, 49.5])),
                               0.5, atol=1e-9)


def test_the_change_keeps_what_repeats_in_every_stride_not_the_skin_movement(labrador):
    """b(t) over five strides of 60 frames from phase 0.3: a hip flexed 5 degrees more
    around 70 % of every stride, and skin movement at 1.13 and 2.26 cycles a stride (not
    locked to it, 3 degrees peak) on the hip and on a stifle that the condition leaves alone.
    Alone, the hip's change is kept within 0.05 degrees RMS; with the movement, within half
    the movement's RMS; the stifle's movement is cut to a third; the travel keeps its b."""
    phase = np.arange(300) / 60.0 + 0.3
    rng = np.random.default_rng(5)

    def skin():
        start = rng.uniform(0, 2 * np.pi, 2)
        return 1.5 * (np.sin(2 * np.pi * 1.13 * phase + start[0])
                      + np.sin(2 * np.pi * 2.26 * phase + start[1]))

    def rms(values):
        return float(np.sqrt(np.mean(values**2)))

    def kept(b):
        spatial = analogy_fit.Fit(a=np.ones_like(b), b=b, source_mean=np.zeros(b.shape[1]))
        return over_strides.change_over_strides(spatial, labrador, phase).b

    hip, stifle = labrador.index("thigh_L.rot_y"), labrador.index("shin_L.rot_y")
    travel = [labrador.index(f"{labrador.root}.loc_{axis}") for axis in "xy"]
    change = 5.0 * np.exp(2.0 * (np.cos(2 * np.pi * (phase - 0.7)) - 1.0))
    b = np.zeros((phase.size, labrador.values.shape[1]))
    b[:, hip] = change
    assert rms(kept(b)[:, hip] - change) < 0.05
    hip_skin, stifle_skin = skin(), skin()
    b[:, hip] += hip_skin
    b[:, stifle] = stifle_skin
    b[:, travel] = rng.normal(size=(phase.size, 2))
    result = kept(b)
    assert rms(result[:, hip] - change) < 0.5 * rms(hip_skin)
    assert rms(result[:, stifle]) < rms(stifle_skin) / 3
    np.testing.assert_array_equal(result[:, travel], b[:, travel])


def test_a_constant_dof_gives_a_one_and_the_offset():
    healthy = np.full((200, 1), 12.0)
    affected = np.full((200, 1), 15.0)
    fit = analogy_fit.fit(healthy, affected)
    assert np.all(np.isfinite(fit.a)) and np.all(np.isfinite(fit.b))
    assert np.allclose(fit.a, 1.0, atol=1e-6)
    assert np.allclose(fit.b, 3.0, atol=1e-6)
    target = np.linspace(0, 10, 200)[:, None]
    assert np.allclose(fit.apply(target), target + 3.0, atol=1e-6)


def test_noisy_dofs_stay_finite_and_bounded():
    rng = np.random.default_rng(0)
    healthy = rng.normal(size=(500, 3)) * [1e-6, 1.0, 50.0]
    affected = healthy + rng.normal(size=(500, 3))
    fit = analogy_fit.fit(healthy, affected)
    result = fit.apply(rng.normal(size=(500, 3)))
    assert np.all(np.isfinite(result))
    assert np.abs(result).max() < 1e3


def test_weights_are_unit_free():
    """The same motion in degrees or radians gives the same fit (b in its own units)."""
    t = np.linspace(0, 6 * np.pi, 300)[:, None]
    rng = np.random.default_rng(1)
    healthy = 30 * np.sin(t) + rng.normal(size=t.shape)
    affected = 18 * np.sin(t + 0.2) + 7 + rng.normal(size=t.shape)
    degrees = analogy_fit.fit(healthy, affected)
    radians = analogy_fit.fit(np.radians(healthy), np.radians(affected))
    assert np.allclose(degrees.a, radians.a, atol=1e-9)
    assert np.allclose(np.radians(degrees.b), radians.b, atol=1e-9)


def test_the_fit_goes_from_healthy_to_affected_and_b_equal_a_gives_a_prime(labrador):
    affected = synthetic.apply_condition(labrador, synthetic.condition("hip_dysplasia"))
    result = analogy.synthesize(labrador, affected, labrador).motion
    error = rotation_rms(result, affected)
    assert abs(result.frames - affected.frames) <= 1, (result.frames, affected.frames)
    assert error < 0.5, f"B = A should give A': {error:.2f} degrees RMS"


def test_no_change_gives_b_back(labrador, shepherd):
    result = analogy.synthesize(labrador, labrador, shepherd).motion
    assert result.frames == shepherd.frames
    assert np.abs(result.values - shepherd.values).max() < 1e-3


def with_hierarchy(motion):
    return replace(motion, joint_parents=skeleton.canine().joint_parents())


def rest_turned(motion, changes):
    """The same motion over another rest pose: joint j's frame turned by ``changes[j]``
    (R_j becomes C_p^-1 R_j C_j)."""
    values = motion.values.copy()
    parents = dict(motion.joint_parents)
    for joint, change in changes.items():
        columns = [motion.index(f"{joint}.rot_{a}") for a in "xyz"]
        local = skeleton.rotations_from_euler(motion.values[:, columns])
        parent = changes.get(parents[joint], Rotation.identity())
        values[:, columns] = skeleton.euler_from_rotations(parent.inv() * local * change)
    return motion.with_values(values)


def test_another_rest_pose_of_the_rig_gives_the_same_b_prime(labrador, golden):
    """Each joint's rest frame turned by its own constant rotation, in A, A' and B alike."""
    labrador, golden = with_hierarchy(labrador), with_hierarchy(golden)
    affected = synthetic.apply_condition(labrador, synthetic.condition("muscular_dystrophy"))
    base = analogy.synthesize(labrador, affected, golden).motion
    joints = skeleton.canine().joints
    turns = Rotation.random(len(joints), random_state=3)
    changes = {joint: Rotation.from_rotvec(turns[k].as_rotvec() * 0.5)
               for k, joint in enumerate(joints)}
    moved = analogy.synthesize(*(rest_turned(m, changes) for m in (labrador, affected, golden)))
    back = rest_turned(moved.motion, {j: c.inv() for j, c in changes.items()})
    back_rotations = skeleton.rotations_from_euler(back.values[:, 3:].reshape(-1, 3))
    base_rotations = skeleton.rotations_from_euler(base.values[:, 3:].reshape(-1, 3))
    assert back.frames == base.frames
    assert np.degrees((back_rotations.inv() * base_rotations).magnitude()).max() < 1e-6
    assert np.allclose(back.values[:, :3], base.values[:, :3], atol=1e-9)


def test_result_does_not_depend_on_where_in_the_room_b_walked(labrador, shepherd):
    affected = synthetic.apply_condition(labrador, synthetic.condition("hip_dysplasia"))
    base = analogy.synthesize(labrador, affected, shepherd).motion
    values = shepherd.values.copy()
    values[:, shepherd.index("pelvis.loc_x")] += 4.0
    values[:, shepherd.index("pelvis.loc_y")] -= 2.5
    moved = analogy.synthesize(labrador, affected, shepherd.with_values(values)).motion
    shift = moved.values - base.values
    assert np.allclose(shift[:, moved.index("pelvis.loc_x")], 4.0, atol=1e-9)
    assert np.allclose(shift[:, moved.index("pelvis.loc_y")], -2.5, atol=1e-9)


@pytest.mark.parametrize(
    ("condition", "max_degrees"), [("hip_dysplasia", 1.0), ("muscular_dystrophy", 1.6)]
)
def test_known_condition_is_recovered_on_another_breed(labrador, shepherd, condition, max_degrees):
    """Labrador : affected Labrador :: German Shepherd gives the affected German Shepherd."""
    cond = synthetic.condition(condition)
    lab, gsd = synthetic.breed("labrador"), synthetic.breed("german_shepherd")
    size = synthetic.relative_size(gsd) / synthetic.relative_size(lab)
    affected = synthetic.apply_condition(labrador, cond, lab)
    truth = synthetic.apply_condition(shepherd, cond, gsd)
    healthy, affected = (scale_locations(m, size) for m in (labrador, affected))
    result = analogy.synthesize(healthy, affected, shepherd).motion
    error = rotation_rms(result, truth)
    duration_error = 100 * (result.duration / truth.duration - 1)
    assert error < max_degrees, f"{condition}: {error:.2f} degrees RMS against the true B'"
    assert abs(duration_error) < 1.5, f"{condition}: duration off by {duration_error:+.2f} %"


def _root_columns(motion):
    return [motion.index(f"{motion.root}.rot_{axis}") for axis in "xyz"]


def _on_a_curve(motion, degrees):
    """``motion`` walking an S-curve: its steps and root turned about the vertical by up to
    ``degrees`` either side, one full wave over the walk; and that turn (radians, (frames,))."""
    turn = np.radians(degrees) * np.sin(2 * np.pi * np.arange(motion.frames) / (motion.frames - 1))
    values = motion.values.copy()
    travel = [motion.index(f"{motion.root}.loc_{axis}") for axis in "xy"]
    steps = np.diff(values[:, travel], axis=0)
    c, s = np.cos(turn[:-1]), np.sin(turn[:-1])
    steps = np.column_stack([c * steps[:, 0] - s * steps[:, 1], s * steps[:, 0] + c * steps[:, 1]])
    values[:, travel] = values[0, travel] + np.vstack([np.zeros(2), np.cumsum(steps, axis=0)])
    root = _root_columns(motion)
    values[:, root] = skeleton.euler_from_rotations(
        Rotation.from_rotvec(np.outer(turn, [0.0, 0.0, 1.0]))
        * skeleton.rotations_from_euler(values[:, root]))
    return motion.with_values(values), turn


def _pitched(motion, turn, degrees):
    """``motion`` with its trunk pitched nose-down by ``degrees`` about the dog's left, the
    left of its travel turned by ``turn`` (radians, (frames,)) from +Y."""
    values = motion.values.copy()
    root = _root_columns(motion)
    left = np.column_stack([-np.sin(turn), np.cos(turn), np.zeros_like(turn)])
    values[:, root] = skeleton.euler_from_rotations(
        Rotation.from_rotvec(left * np.radians(degrees))
        * skeleton.rotations_from_euler(values[:, root]))
    return motion.with_values(values)


def test_a_turning_dogs_trunk_pitch_reaches_b_about_bs_own_left(labrador, shepherd):
    """A walks an S-curve, its travel turning 40 degrees either side of its heading; the
    condition pitches its trunk 3 degrees nose-down about the dog's own left. B' of the
    German Shepherd walking straight has its root within 0.25 degree RMS of B pitched 3
    degrees about B's left (the root's pose-space curves fitted as they are: 0.74, the pitch
    taken in part for a roll where A's travel turned)."""
    lab, gsd = synthetic.breed("labrador"), synthetic.breed("german_shepherd")
    size = synthetic.relative_size(gsd) / synthetic.relative_size(lab)
    healthy, turn = _on_a_curve(labrador, 40.0)
    affected = _pitched(healthy, turn, 3.0)
    truth = _pitched(shepherd, np.zeros(shepherd.frames), 3.0)
    result = analogy.synthesize(scale_locations(healthy, size), scale_locations(affected, size),
                                shepherd).motion
    assert result.frames == truth.frames
    off = skeleton.rotations_from_euler(truth.values[:, _root_columns(truth)]) * \
        skeleton.rotations_from_euler(result.values[:, _root_columns(result)]).inv()
    assert np.degrees(np.sqrt(np.mean(off.magnitude() ** 2))) < 0.25


def test_a_slower_affected_dog_gives_a_longer_b_prime(labrador, golden):
    slower = synthetic.Condition("20 % slower", duration_scale=1.2)
    affected = synthetic.apply_condition(labrador, slower)
    result = analogy.synthesize(labrador, affected, golden).motion
    ratio = result.duration / golden.duration
    assert abs(ratio - 1.2) < 0.02, f"B' is {100 * (ratio - 1):.1f} % longer than B, not 20 %"


def test_noisy_captures_give_a_finite_result(labrador, shepherd):
    affected = synthetic.apply_condition(labrador, synthetic.condition("hip_dysplasia"))
    noisy = [synthetic.add_noise(m, degrees=1.0, metres=0.002, seed=s)
             for s, m in enumerate((labrador, affected, shepherd))]
    values = noisy[0].values.copy()
    values[:, noisy[0].index("head.rot_x")] = 3.0  # a DOF that does not move in A
    noisy[0] = noisy[0].with_values(values)
    result = analogy.synthesize(*noisy).motion
    assert np.all(np.isfinite(result.values))
    truth = synthetic.apply_condition(shepherd, synthetic.condition("hip_dysplasia"))
    assert rotation_rms(result, truth) < 2.5


def test_motions_with_different_dofs_are_refused(labrador):
    fewer = Motion(labrador.values[:, :-3], labrador.dof_names[:-3], fps=labrador.fps)
    with pytest.raises(ValueError, match="same DOFs"):
        analogy.synthesize(labrador, labrador, fewer)


def test_a_dog_swinging_further_is_aligned_by_the_phase_of_its_swing():
    """A faster walk swings a joint through a larger range; frames of the same phase of the
    swing still correspond (within a frame), as they do not on the features as they are."""
    phase = np.linspace(0, 3, 181)[:, None] * 2 * np.pi  # three strides, 60 frames each
    slow = np.hstack([20 * np.sin(phase), 10 * np.cos(phase) ** 3])
    fast = np.hstack([45 * np.sin(phase), 12 * np.cos(phase) ** 3])
    matched = timewarp.align(*pose_space.matched_spreads(slow, fast))
    as_they_are = timewarp.align(slow, fast)
    frames = np.arange(181)
    assert np.abs(matched.source_time - frames).max() <= 1.0
    assert np.abs(as_they_are.source_time - frames).max() > 3.0


def test_a_rhythm_locked_to_the_stride_is_carried_to_the_same_phase_of_another_dogs_stride():
    """A' takes 10 % longer a stride and hurries through the first half of each (4 frames at
    most); B takes 30 frames a stride where A takes 50, starts a quarter of a stride later and
    ends beyond A's last phase: B' stretches B's clock by 10 % and adds 0.6 times A''s rhythm
    at B's own phases, to its first and last frame (within 0.05 frames)."""
    a_frames, b_frames = np.arange(201.0), np.arange(181.0)
    a_phase, b_phase = a_frames / 50, 0.25 + b_frames / 30

    def rhythm(phase):  # A' frames behind A's stretched clock at this stride phase
        return -4 * np.sin(2 * np.pi * phase)

    affected_on_healthy = 1.1 * a_frames + rhythm(a_phase)
    clock, affected = timing.phase_timing(a_phase, b_phase, affected_on_healthy,
                                           fps=(100.0, 100.0))
    stretch, _ = timing.stride_rhythm(a_phase, affected_on_healthy)
    assert stretch == pytest.approx(1.1, abs=1e-6)
    np.testing.assert_allclose(clock, b_frames / 100)
    np.testing.assert_allclose(affected * 100, 1.1 * b_frames + 0.6 * rhythm(b_phase), atol=0.05)


def test_a_limb_swinging_early_leaves_the_rhythm_its_other_limbs_keep(labrador):
    """A' is A with the left hind limb six frames ahead (a tenth of a stride): the whole pose
    puts A' off A's frames, the limbs together keep them within a fifth of a frame."""
    rig = skeleton.canine(synthetic.breed("labrador").proportions)
    paws = {label: rig.index(paw) for label, paw in zip(pw.PAW_LABELS, skeleton.PAWS, strict=True)}
    limbs = [[rig.joints[j] for j in chain] for chain in pw.limb_chains(rig.parents,
                                                                          paws).values()]
    lame = [labrador.index(f"{joint}.rot_{axis}") for joint in limbs[0] for axis in "xyz"]
    frames = np.arange(labrador.frames, dtype=np.float64)
    affected = labrador.values.copy()
    affected[:, lame] = resample(labrador.values[:, lame], np.clip(frames + 6, 0, frames[-1]))
    healthy = labrador.values * labrador.rotation_mask()
    affected = affected * labrador.rotation_mask()
    alignment, by_limb = limb_rhythm.align_limbs(affected, healthy, labrador, limbs)
    whole = timewarp.refine(affected, healthy, alignment)
    shared = limb_rhythm.shared_rhythm(whole, by_limb)
    inner = slice(12, -12)
    assert np.abs(shared - frames)[inner].max() < 0.2
    assert np.abs(whole - frames)[inner].max() > 1.0
    carried = limb_rhythm.carried_by_limbs(labrador, limbs)
    assert carried[labrador.index("pelvis.loc_x")] and carried[lame].all()
    assert not carried[labrador.index("head.rot_y")]
