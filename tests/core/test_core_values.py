"""The core's results at 1e-9 of the ones it gave before its speed-ups (issue 13): the
synthesis by pose alignment and by stride phase and limbs, pose space there and back, and a
banded alignment. The expected values were printed by the slower code this replaced; PLAIN
and PRODUCT were printed again by the code when the spatial fit began to carry a change as a
scale only where a scale explains it (``analogy.SCALE_SHARE``, issue 11), PRODUCT when B'
began to start with B's first frame wherever A''s rhythm puts it (issue 11), and PRODUCT when
the change began to be carried as what changes over strides and what repeats in every stride
(``over_strides.change_over_strides``, issue 11), again after the root's rotation change was moved
to B's phase of the stride (``root_change.root_turns_at_phase``, issue 11). The syntheses are
compared at 1e-6 since the fit's banded systems are solved by cyclic reduction in numpy, not
by LAPACK (their smoothness weights make them ill-conditioned enough that two exact solvers'
roundings differ by up to 1e-7 here)."""

import numpy as np
import pytest

from gait_analogy import quaternions, skeleton
from gait_analogy.analogy import pose_space, timewarp
from gait_analogy.analogy import transfer as analogy
from gait_analogy.gait import paws as pw
from gait_analogy.motion import pose_features
from tools.made_up_dogs import synthetic

COLS = [0, 3, 19, 22, 34, 40, 46]  # pelvis.loc_x, pelvis.rot_x, hip, stifle, shoulder, carpus, hip
PLAIN = dict(
    frames=215,
    motion=np.array([[0.0, 1.4759403517028862, -56.57886193544414,
        68.60977084852834, 81.90567187776635, 92.31282929638395,
        -23.776675338602757],
       [0.5179652484052002, -1.947334710095802, -22.117503380840507,
        67.83876083167947, 46.09948005038506, 58.218741367597445,
        -56.47523158193459],
       [1.2739594838109947, 4.56599389398796, -46.03012456563358,
        96.52258990981876, -10.331963218832081, 90.64275024535551,
        -44.07919240389684],
       [2.9960839174243636, 0.9209950326671049, -58.670931221258854,
        74.01752636671364, 91.14224958178923, 68.32594836952715,
        -25.70206089238959]]),
    a=np.array([[1.1005147016087091, 2.492114779113446, 0.6062117368118314,
        1.0, 1.0, 1.0,
        0.6071910124923854],
       [1.1005147032451497, 2.49211477525322, 0.6062117675050388,
        1.0, 1.0, 1.0,
        0.6071909848344141],
       [1.1005147053211752, 2.4921147885821795, 0.6062117814333269,
        1.0, 1.0, 1.0,
        0.6071909933303858]]),
    b=np.array([[0.1065499260457869, -0.0026259891937150852, 0.25772406897089634,
        0.11305659069074502, -0.5648944583958251, 0.5207293287001905,
        -0.015629349188580915],
       [0.10584747362897055, -0.004939422908060994, 0.13593261066498408,
        0.059277209738940524, -0.0549691227293379, -0.2443051241897947,
        -0.04272278229070752],
       [0.10708157668014065, -0.010878168664488643, 0.25535611137840686,
        -0.09406945309640002, 0.3135108074563523, -0.11380885495870226,
        -0.12565411558599246]]),
    timing=np.array([0.0, 55.018145246892196, 110.08351352836036,
        214.57943576759803]),
)
PRODUCT = dict(
    frames=215,
    motion=np.array([[  0.                ,   1.471733483519887 , -56.57707202659466  ,
         68.55692079645776  ,  82.12727790575903  ,  92.04251541332745  ,
        -23.79196201673582  ],
       [  0.5180378745283768,  -1.940990662121477 , -22.152942411199035 ,
         67.89254582427648  ,  46.03732480572124  ,  58.279388421040466 ,
        -56.472801693057264 ],
       [  1.2743040591368846,   4.573768579021986 , -46.0589830405731   ,
         96.54123781968434  , -10.367322209096736 ,  90.69362719393284  ,
        -43.999141666182304 ],
       [  2.996188087576416 ,   0.9080846854394574, -58.71360969826303  ,
         74.10052332232405  ,  91.32191036741136  ,  67.89010054423589  ,
        -25.74584322740062  ]]),
    a=np.array([[1.1007034131875721, 2.490379358084689 , 0.6047706057575296,
        1.                , 1.                , 1.                ,
        0.6058770887223369],
       [1.1007034137311926, 2.4903793683773077, 0.6047706610125348,
        1.                , 1.                , 1.                ,
        0.6058771081203302],
       [1.1007034162005394, 2.490379412009773 , 0.6047707105761094,
        1.                , 1.                , 1.                ,
        0.6058771796481867]]),
    b=np.array([[ 0.10604394330738365  , -0.02100969966735904  ,
         0.2181909336434081   ,  0.014522237455052652 ,
        -0.008509799245927204 ,  0.009344789012262673 ,
        -0.07379363803099333  ],
       [ 0.10613728598403939  , -0.0009859586153744503,
         0.12807021591601184  ,  0.010849624373794905 ,
         0.05319494761238666  ,  0.019383554094051604 ,
        -0.013323311709109355 ],
       [ 0.10661506766238035  ,  0.0019858144290855473,
         0.20279620882440047  , -0.06664713879645681  ,
         0.1693357091019629   , -0.0707074579029762   ,
         0.036277224948041045 ]]),
    timing=np.array([-2.8994609669374949e-04,  5.5015052300774045e+01,
        1.1006243972022321e+02,  2.1460731837871208e+02]),
)

POSE = np.array([[0.,   0.7993558768579514, -19.57855423439965,
        -15.615552226009468,  29.19983607340318,  47.39042510329411,
         27.50967727007188],
       [0.5689444444444444,   1.7360205009817031,  -3.6068801392196033,
          6.18557300523849, -38.713270346121064,  29.060645569558883,
         -7.194107205728888],
       [1.6304166666666668,   1.965172008536096, -14.30293834752131,
          2.351440305817814, -47.96094282999291,  86.48282445022605,
         34.66509893687691]])
BACK = np.array([[1.1666666666666665e-02,  7.8752234232055573e-01, -6.0165524451275004e+01,
         6.8891334434970702e+01,  6.9715332502906307e+01,  9.8898332640937753e+01,
        -1.3166073200040470e+01],
       [8.9833333333333654e-01,  1.7460359777877879e+00, -4.4350724870666653e+01,
         9.0731662187340660e+01,  1.5370963738680434e+00,  8.0558711502770350e+01,
        -4.7849514546689271e+01],
       [1.5166666666666639e+00,  1.9502115441513685e+00, -5.5129393519683205e+01,
         8.6917763088262348e+01, -7.5679756532352318e+00,  1.3798346704977422e+02,
        -5.8812140370437902e+00]])
LONG_PATH_STEPS, LONG_PATH_SUM = 1074, 1315378
LONG_TIMES = np.array([99.,  580.5838669669052,  949.0951242567932, 1199.])


@pytest.fixture(scope="module")
def dogs():
    lab, gsd = synthetic.breed("labrador"), synthetic.breed("german_shepherd")
    healthy = synthetic.walk(lab, strides=3)
    affected = synthetic.apply_condition(healthy, synthetic.condition("hip_dysplasia"), lab)
    return lab, gsd, healthy, affected, synthetic.walk(gsd, strides=3)


def _sampled(result):
    rows = [0, 37, 91, result.motion.frames - 1]
    return dict(frames=result.motion.frames, motion=result.motion.values[np.ix_(rows, COLS)],
                a=result.fit.a[np.ix_([3, 60, 150], COLS)],
                b=result.fit.b[np.ix_([3, 60, 150], COLS)],
                timing=result.timing[[0, 50, 100, -1]])


def _assert_same(found, expected):
    assert found["frames"] == expected["frames"]
    for key in ("motion", "a", "b", "timing"):
        np.testing.assert_allclose(found[key], expected[key], rtol=0, atol=1e-6, err_msg=key)


def test_the_synthesis_by_pose_alignment_is_as_it_was(dogs):
    _, _, healthy, affected, target = dogs
    _assert_same(_sampled(analogy.synthesize(healthy, affected, target)), PLAIN)


def test_the_synthesis_by_stride_phase_and_limbs_is_as_it_was(dogs):
    lab, gsd, healthy, affected, target = dogs
    rig = skeleton.canine(lab.proportions)
    paws = {label: rig.index(p) for label, p in zip(pw.PAW_LABELS, skeleton.PAWS, strict=True)}
    limbs = [[rig.joints[j] for j in chain]
             for chain in pw.limb_chains(rig.parents, paws).values()]
    phases = (np.arange(healthy.frames) / 60.0 * lab.stride_frequency,
              np.arange(target.frames) / 60.0 * gsd.stride_frequency)
    result = analogy.synthesize(healthy, affected, target, stride_phases=phases, limbs=limbs)
    _assert_same(_sampled(result), PRODUCT)


def test_pose_space_there_and_back_is_as_it_was(dogs):
    _, _, healthy, affected, _ = dogs
    reference = pose_space.reference(affected)
    there = pose_space.to_pose_space(healthy, reference)
    back = pose_space.from_pose_space(there, reference)
    rows = [1, 77, 130]
    np.testing.assert_allclose(there.values[np.ix_(rows, COLS)], POSE, rtol=0, atol=1e-9)
    np.testing.assert_allclose(back.values[np.ix_(rows, COLS)], BACK, rtol=0, atol=1e-9)


def test_a_motion_in_its_own_pose_space_is_the_one_its_reference_gives(dogs):
    """The synthesis converts A's and B's joints once for their reference and pose space."""
    _, _, healthy, _, _ = dogs
    there, reference = pose_space.to_own_pose_space(healthy)
    alone = pose_space.reference(healthy)
    np.testing.assert_allclose(there.values, pose_space.to_pose_space(healthy, alone).values,
                               rtol=0, atol=1e-12)
    assert reference.joints == alone.joints
    for joint in reference.joints:
        for ours, theirs in ((reference.mean, alone.mean), (reference.body, alone.body)):
            np.testing.assert_allclose(quaternions.matrices(ours[joint]),
                                       quaternions.matrices(theirs[joint]), rtol=0, atol=1e-14)


def test_a_banded_alignment_is_as_it_was():
    healthy = pose_features(synthetic.walk(synthetic.breed("labrador"), strides=20))
    target = pose_features(synthetic.walk(synthetic.breed("german_shepherd"), strides=20))
    alignment = timewarp.align(healthy, target)
    assert (alignment.path.shape[0], int(alignment.path.sum())) == (LONG_PATH_STEPS,
                                                                     LONG_PATH_SUM)
    np.testing.assert_allclose(timewarp.refine(healthy, target, alignment)[[100, 500, 900, 1303]],
                               LONG_TIMES, rtol=0, atol=1e-9)


def test_euler_angles_unwrap_as_numpy_does():
    """Columns that pass +-180 degrees, wrap at 0 / 360, or never jump: as np.unwrap gives."""
    rng = np.random.default_rng(0)
    angles = np.cumsum(rng.normal(0.0, 60.0, (2000, 4)), axis=0)
    angles[:, 0] = np.mod(angles[:, 0], 360.0) - 180.0
    angles[:, 1] = np.mod(angles[:, 1], 360.0)
    angles[:, 2] = rng.normal(0.0, 5.0, 2000)
    expected = np.unwrap(angles, period=360.0, axis=0)
    assert np.abs(expected - angles).max() > 300  # two columns jump
    np.testing.assert_array_equal(skeleton.unwrap_degrees(angles), expected)


@pytest.mark.parametrize("order", ["zxy", "xyz", "yzx", "zyx"])
def test_euler_quaternions_are_the_products_of_their_axis_turns(order):
    angles = np.random.default_rng(1).uniform(-7.0, 7.0, (500, 3))
    expected = quaternions.about_axis(order[0], angles[:, 0])
    for k in (1, 2):
        expected = quaternions.product(quaternions.about_axis(order[k], angles[:, k]), expected)
    np.testing.assert_array_equal(quaternions.from_euler(order, angles), expected)
