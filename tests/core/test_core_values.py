"""The core's results at 1e-9 of the ones it gave before its speed-ups (issue 13): the
synthesis by pose alignment and by stride phase and limbs, pose space there and back, and a
banded alignment. The expected values were printed by the slower code this replaced."""

import numpy as np
import pytest

from gait_analogy import analogy, pose_space, quaternions, skeleton, synthetic, timewarp
from gait_analogy import paws as pw
from gait_analogy.motion import pose_features

COLS = [0, 3, 19, 22, 34, 40, 46]  # pelvis.loc_x, pelvis.rot_x, hip, stifle, shoulder, carpus, hip
PLAIN = dict(
    frames=215,
    motion=np.array([[0.,   1.4759107260450206, -56.57909818399059,
         68.6048496568786,  81.89058306194853,  92.30407635649075,
        -23.77636728525959],
       [0.5179652484052002,  -1.9473295535851518, -22.11748839554503,
         67.8370474873272,  46.0977051639721,  58.22024881077693,
        -56.475837592653924],
       [1.2739594838109947,   4.565993935954437, -46.02988358853544,
         96.525056837526, -10.319252974796772,  90.64439514731556,
        -44.07900356288729],
       [2.9960839174243636,   0.9210087959183233, -58.67079134725623,
         74.01131966189305,  91.1355829526084,  68.33737630066112,
        -25.702140617637074]]),
    a=np.array([[1.1005147016087091, 2.492114779113446, 0.606211736811831, 1.001100667994647,
        0.998918521902999, 1.0007217788342355, 0.6071910124923854],
       [1.1005147032451497, 2.49211477525322, 0.6062117675050382, 1.0011007488587613,
        0.9989184177646598, 1.0007217040719592, 0.6071909848344141],
       [1.1005147053211752, 2.4921147885821795, 0.606211781433326, 1.0011008722474202,
        0.9989176357425128, 1.0007213184700812, 0.6071909933303858]]),
    b=np.array([[0.1065499260457869, -0.0026259891937150852,  0.25772406897089106,
         0.1246432371910911, -0.5618363280260955,  0.4609038169587424,
        -0.015629349188580915],
       [0.10584747362897055, -0.004939422908060994,  0.13593261066496642,
         0.05137473580244921, -0.014750844100393444, -0.20748400031498054,
        -0.04272278229070752],
       [0.10708157668014065, -0.010878168664488643,  0.2553561113784066,
        -0.09898842317300098,  0.2781271807072839, -0.13571347082302657,
        -0.12565411558599246]]),
    timing=np.array([0.,  55.018145246892196, 110.08351352836036, 214.57943576759803]),
)
PRODUCT = dict(
    frames=215,
    motion=np.array([[4.0511249306142197e-06,  1.4678164380085490e+00, -5.6577274687840131e+01,
         6.8567335765753526e+01,  8.2085766012687145e+01,  9.2056447151381576e+01,
        -2.3811727856444769e+01],
       [5.1798334287960568e-01, -1.9382129727510955e+00, -2.2159335469333197e+01,
         6.7888490408527318e+01,  4.6039006826434395e+01,  5.8314099456835471e+01,
        -5.6474209936126691e+01],
       [1.2740028957321803e+00,  4.5725731532207581e+00, -4.6053274797525937e+01,
         9.6537752963748844e+01, -1.0382900719175467e+01,  9.0688999248198670e+01,
        -4.3991207596922003e+01],
       [2.9960978220265337e+00,  9.1016851328124471e-01, -5.8707218106393221e+01,
         7.4125116505454614e+01,  9.1278082386496266e+01,  6.7869453135901395e+01,
        -2.5748302488015440e+01]]),
    a=np.array([[1.1007034131875721, 2.490379358084689, 0.6047706057575296, 0.9997372012949443,
        0.997656438498345, 0.9991794977976708, 0.6058770887223369],
       [1.1007034137311926, 2.4903793683773077, 0.6047706610125348, 0.9997373067933912,
        0.9976563916103705, 0.9991794630341856, 0.6058771081203302],
       [1.1007034162005394, 2.490379412009773, 0.6047707105761094, 0.9997374184896668,
        0.997655797296809, 0.9991791752971327, 0.6058771796481867]]),
    b=np.array([[0.10607164177626012, -0.021109107944283684,  0.21660301440341656,
        -0.0025540497181550984, -0.001994354421131812,  0.10090245636069482,
        -0.05956173463765519],
       [0.10606330579172897,  0.0002994957855703365,  0.10754687552270378,
        -0.012012098906531857,  0.0834354214760903, -0.06902443971487117,
        -0.007817585396105376],
       [0.10636926438902673,  0.0065834852181812665,  0.198467827991081,
        -0.05582397011927636,  0.06083618584704074, -0.020743173490984267,
         0.0401223186116107]]),
    timing=np.array([-2.8994609669374949e-04,  5.5015052300774045e+01,  1.1006243972022321e+02,
        2.1460731837871208e+02]),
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
        np.testing.assert_allclose(found[key], expected[key], rtol=0, atol=1e-9, err_msg=key)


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
