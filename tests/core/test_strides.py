"""Footfalls, paws, footfall patterns, stride phase and range matching on the synthetic dogs."""

from dataclasses import replace

import numpy as np
import pytest

from gait_analogy import skeleton as sk
from gait_analogy.errors import GaitAnalogyError
from gait_analogy.gait import footfall_patterns as fpat
from gait_analogy.gait import footfalls as ff
from gait_analogy.gait import paws as pw
from gait_analogy.gait import phase_ranges as pr
from gait_analogy.gait import stride_phase as sp
from gait_analogy.gait import strides as st
from tools.made_up_dogs import synthetic as sy

LAB = sy.breed("labrador")
GALLOPER = replace(LAB, speed=3.0, stride_frequency=2.2, duty_factor=0.35)
TROTTER = replace(LAB, speed=1.8, stride_frequency=1.8, duty_factor=0.38)


def tips(dog, **walk):
    return ff.paw_tips(sk.canine(dog.proportions), sy.walk(dog, **walk))


def expected_touchdowns(dog, phase, offset, frames, fps):
    """Frames where a paw with touchdown phase ``offset`` lands, in a walk from ``phase``."""
    k = np.arange(-1, 10)
    times = (k + offset - phase) / dog.stride_frequency * fps
    return times[(times >= 1) & (times < frames)]


@pytest.mark.parametrize("phase", [0.0, 0.3, 0.77])
def test_touchdowns_and_duty_factor_of_a_walk_at_any_phase(phase):
    fps = 60.0
    paws = tips(LAB, strides=3.2, fps=fps, phase=phase)
    footfalls = ff.find_footfalls(paws, fps)
    for label, limb in zip(pw.PAW_LABELS, ("rear_L", "front_L", "rear_R", "front_R"),
                           strict=True):
        expected = expected_touchdowns(LAB, phase, sy.LATERAL_WALK[limb], len(paws), fps)
        found = footfalls.touchdowns(label)
        assert found.shape == expected.shape, label
        assert np.abs(found - expected).max() <= 1.0, label
        stance = footfalls.contact[found[0]: found[-1], pw.PAW_LABELS.index(label)].mean()
        assert stance == pytest.approx(LAB.duty_factor, abs=0.03), label


def test_noise_and_gaps_do_not_move_the_footfalls():
    fps = 100.0
    clean = ff.find_footfalls(tips(LAB, strides=3, fps=fps, phase=0.4), fps)
    motion = sy.add_noise(sy.walk(LAB, strides=3, fps=fps, phase=0.4), degrees=0.3, metres=0.0)
    noisy = ff.paw_tips(sk.canine(LAB.proportions), motion)
    rng = np.random.default_rng(5)
    noisy += rng.normal(scale=0.003, size=noisy.shape)
    noisy[rng.uniform(size=len(noisy)) < 0.05, 1] = np.nan  # left fore marker lost 5 %
    found = ff.find_footfalls(noisy, fps)
    for label in pw.PAW_LABELS:
        for a, b in ((clean.touchdowns(label), found.touchdowns(label)),
                     (clean.liftoffs(label), found.liftoffs(label))):
            assert a.shape == b.shape
            assert np.abs(a - b).max() / fps <= 0.04  # seconds


def test_a_paw_that_dips_below_the_floor_in_swing_still_lands():
    """An edited motion (a synthesized B') may sink a swinging paw; its plants still count."""
    fps = 60.0
    paws = tips(LAB, strides=3, fps=fps, phase=0.2)
    clean = ff.find_footfalls(paws, fps)
    sunk = paws.copy()
    lifted = sunk[:, :, 2] > 0.005
    sunk[:, :, 2] = np.where(lifted, -0.6 * sunk[:, :, 2], sunk[:, :, 2] + 0.015)
    found = ff.find_footfalls(sunk, fps)
    for label in pw.PAW_LABELS:
        assert found.touchdowns(label).shape == clean.touchdowns(label).shape, label
        assert np.abs(found.touchdowns(label) - clean.touchdowns(label)).max() <= 2, label


def test_a_paw_with_too_little_data_is_refused():
    paws = tips(LAB, strides=2)
    paws[: len(paws) * 2 // 3, 2] = np.nan
    with pytest.raises(GaitAnalogyError, match="right hind paw"):
        ff.find_footfalls(paws, 60.0)


def test_a_carried_limb_never_lands():
    paws = tips(LAB, strides=2)
    paws[:, 1, 2] += 0.1  # left fore held 10 cm up
    footfalls = ff.find_footfalls(paws, 60.0)
    assert not footfalls.contact[:, 1].any()
    assert footfalls.contact[:, 0].mean() > 0.5
    with pytest.raises(GaitAnalogyError, match="left fore"):
        fpat.footfall_pattern(footfalls)


@pytest.mark.parametrize(
    ("footfall", "dog", "name", "order"),
    [
        ("lateral_walk", LAB, "lateral-sequence walk", ("LH", "LF", "RH", "RF")),
        ("diagonal_walk", LAB, "diagonal-sequence walk", ("LH", "RF", "RH", "LF")),
        ("trot", TROTTER, "trot", None),
        ("pace", TROTTER, "pace", None),
        ("lateral_walk", replace(LAB, duty_factor=0.4, speed=1.6, stride_frequency=1.6),
         "amble", ("LH", "LF", "RH", "RF")),
        ("transverse_gallop", GALLOPER, "transverse gallop", ("LH", "RH", "LF", "RF")),
        ("rotary_gallop", GALLOPER, "rotary gallop", ("LH", "RH", "RF", "LF")),
    ],
)
def test_footfall_patterns_are_named(footfall, dog, name, order):
    fps = 60.0
    motion = sy.add_noise(sy.walk(dog, strides=3, fps=fps, phase=0.6, footfall=footfall),
                          degrees=0.3, metres=0.0)
    pattern = fpat.footfall_pattern(ff.find_footfalls(ff.paw_tips(sk.canine(dog.proportions),
                                                                motion), fps))
    assert pattern.name == name
    if order:
        assert pattern.order == order
    for limb, label in zip(("front_L", "rear_R", "front_R"), ("LF", "RH", "RF"), strict=True):
        true_lag = sy._footfall(footfall)[limb]
        assert fpat.circular(pattern.lags[label] - true_lag) < 0.05
    assert pattern.duty_factor == pytest.approx(dog.duty_factor, abs=0.04)
    assert pattern.stride_period == pytest.approx(1 / dog.stride_frequency, rel=0.03)


@pytest.mark.parametrize(
    ("name", "condition"),
    [("labrador", "hip_dysplasia"), ("golden_retriever", "muscular_dystrophy")],
)
def test_affected_walks_stay_lateral_walks_compatible_with_healthy_ones(name, condition):
    dog = sy.breed(name)
    healthy = sy.walk(dog, strides=3, phase=0.2)
    affected = sy.add_noise(sy.apply_condition(healthy, sy.condition(condition)),
                            degrees=0.3, metres=0.0)
    skeleton = sk.canine(dog.proportions)
    patterns = [fpat.footfall_pattern(ff.find_footfalls(ff.paw_tips(skeleton, m), m.fps))
                for m in (healthy, affected)]
    assert [p.name for p in patterns] == ["lateral-sequence walk"] * 2
    fpat.check_compatible(*patterns, "A", "A'")
    expected = sy.condition(condition).duration_scale / dog.stride_frequency
    assert patterns[1].stride_period == pytest.approx(expected, rel=0.03)


def pattern_of(footfall, dog=LAB):
    return fpat.footfall_pattern(ff.find_footfalls(tips(dog, strides=3, footfall=footfall), 60.0))


def test_incompatible_gaits_are_refused_with_both_duty_factors_and_lags():
    walk, gallop, trot = (pattern_of("lateral_walk"), pattern_of("transverse_gallop", GALLOPER),
                          pattern_of("trot", TROTTER))
    with pytest.raises(GaitAnalogyError, match=r"A is a lateral-sequence walk \(LH LF RH RF; "
                       r"duty factors LH 0\.6\d .*lags LF \+0\.2\d .*B is a transverse gallop "
                       r"\(.*duty factors LH 0\.3\d"):
        fpat.check_compatible(walk, gallop, "A", "B")
    with pytest.raises(GaitAnalogyError, match="B is a trot.*a walk is not a trot"):
        fpat.check_compatible(walk, trot, "A", "B")
    with pytest.raises(GaitAnalogyError, match="a trot is not a gallop"):
        fpat.check_compatible(trot, gallop)
    fpat.check_compatible(gallop, pattern_of("rotary_gallop", GALLOPER))  # both gallops
    fpat.check_compatible(walk, pattern_of("lateral_walk", sy.breed("german_shepherd")))
    fpat.check_compatible(walk, pattern_of("diagonal_walk"))  # walks of either sequence


@pytest.mark.parametrize("footfall", ["trot", "pace"])
def test_trot_and_pace_couplets_with_each_paw_down_most_of_the_stride_are_walks(footfall):
    pattern = pattern_of(footfall)  # the Labrador's paws are down 62 % of the stride
    assert pattern.gait == "walk" and pattern.name.endswith("walk")
    fpat.check_compatible(pattern, pattern_of("lateral_walk"))


@pytest.mark.parametrize("shift", [0.1, 0.2])
def test_a_walk_with_one_limb_moved_early_is_still_a_walk(shift):
    """A lame walk: the right hind lands 0.1 or 0.2 of a stride early (a lag of 0.4 or 0.3,
    where a sound walk has 0.5); it stays a walk, analogous to the sound one."""
    lame = {**sy.LATERAL_WALK, "rear_R": 0.5 - shift}
    sound, limping = pattern_of("lateral_walk"), pattern_of(lame)
    assert limping.gait == "walk" and limping.name == "lateral-sequence walk"
    assert fpat.circular(limping.lags["RH"] - (0.5 - shift)) < 0.03
    fpat.check_compatible(sound, limping, "A", "A'")


def test_gaits_at_the_border_of_the_walk_are_analogous():
    """An amble with each paw down 42 % against a walk at 48 %: one gait measured either side
    of the walk's border on the gait plot."""
    fast = replace(LAB, duty_factor=0.42, speed=1.4, stride_frequency=1.4)
    slow = replace(LAB, duty_factor=0.49, speed=1.2, stride_frequency=1.3)
    amble, walk = pattern_of("lateral_walk", fast), pattern_of("lateral_walk", slow)
    assert (amble.gait, walk.gait) == ("amble", "walk")
    fpat.check_compatible(amble, walk)
    with pytest.raises(GaitAnalogyError, match="an amble is not a walk"):
        fpat.check_compatible(amble, pattern_of("lateral_walk"))  # 0.62: far from the border


def canine_points(dog, motion, heading_deg=0.0):
    """Joint and end-site names, parents and world positions, turned about Z by heading."""
    skeleton = sk.canine(dog.proportions)
    positions, rotations = sk.forward_kinematics(skeleton, motion)
    ends = sk.end_positions(skeleton, positions, rotations)
    names = list(skeleton.joints) + [f"{j}.tail" for j in ends]
    parents = list(skeleton.parents) + [skeleton.index(j) for j in ends]
    points = np.concatenate([positions, np.stack(list(ends.values()), axis=1)], axis=1)
    a = np.radians(heading_deg)
    turn = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
    return names, parents, points @ turn.T


@pytest.mark.parametrize("heading", [0.0, 90.0, 200.0])
def test_paws_of_an_armature_are_found_and_named(heading):
    names, parents, points = canine_points(LAB, sy.walk(LAB, strides=2), heading)
    paws = pw.find_paws(names, parents, points)
    assert {label: names[j] for label, j in paws.items()} == {
        "LH": "rear_paw_L.tail", "LF": "front_paw_L.tail",
        "RH": "rear_paw_R.tail", "RF": "front_paw_R.tail",
    }


def test_paws_on_a_treadmill_and_with_toes():
    names, parents, points = canine_points(LAB, sy.walk(LAB, strides=2), 30.0)
    points = points - points[:, :1] * np.array([1.0, 1.0, 0.0])  # root held in place
    for paw in ("rear_paw_L", "front_paw_R"):  # two toes on two paws
        for k, shift in enumerate((0.015, -0.02)):
            names.append(f"{paw}.toe{k}")
            parents.append(names.index(paw))
            tip = points[:, names.index(f"{paw}.tail")]
            points = np.concatenate([points, (tip + [0.0, shift, 0.004])[:, None]], axis=1)
    paws = pw.find_paws(names, parents, points)
    assert names[paws["LH"]].startswith("rear_paw_L.")
    assert names[paws["RF"]].startswith("front_paw_R.")
    assert names[paws["LF"]] == "front_paw_L.tail"
    assert names[paws["RH"]] == "rear_paw_R.tail"


def test_paws_named_by_the_user():
    names, parents, points = canine_points(LAB, sy.walk(LAB, strides=1))
    override = pw.parse_paws("LH=rear_paw_L, LF=front_paw_L, RH=rear_paw_R, RF=front_paw_R")
    paws = pw.find_paws(names, parents, points, override=override)
    assert [names[paws[label]] for label in pw.PAW_LABELS] == [f"{p}.tail" for p in sk.PAWS]
    paws = pw.find_paws(names[:-4], parents[:-4], points[:, :-4], override=override)
    assert [names[paws[label]] for label in pw.PAW_LABELS] == list(sk.PAWS)
    with pytest.raises(GaitAnalogyError, match="no bone named 'hoof'"):
        pw.find_paws(names, parents, points, override={**override, "LH": "hoof"})
    with pytest.raises(GaitAnalogyError, match="LH=bone"):
        pw.parse_paws("LH=a,LF=b")


def test_too_few_chain_ends_is_a_clear_error():
    points = np.zeros((10, 3, 3))
    points[:, 1, 0], points[:, 2, 0] = 0.3, -0.3
    with pytest.raises(GaitAnalogyError, match="only 2 chain ends.*--paws LH=bone"):
        pw.find_paws(["root", "a", "b"], [-1, 0, 0], points)


def test_limb_chains_of_the_canine_skeleton():
    skeleton = sk.canine()
    paws = {label: skeleton.index(j) for label, j in zip(pw.PAW_LABELS, sk.PAWS, strict=True)}
    chains = pw.limb_chains(skeleton.parents, paws)
    assert [skeleton.joints[j] for j in chains["LH"]] == [
        "thigh_L", "shin_L", "hock_L", "rear_paw_L"]
    assert [skeleton.joints[j] for j in chains["RF"]] == [
        "scapula_R", "upper_arm_R", "forearm_R", "metacarpus_R", "front_paw_R"]


@pytest.mark.parametrize("phase", [0.0, 0.45, 0.9])
def test_stride_phase_counts_strides_from_the_left_hind_touchdown(phase):
    fps = 60.0
    footfalls = ff.find_footfalls(tips(LAB, strides=2.5, fps=fps, phase=phase), fps)
    stride_phase = sp.stride_phase(footfalls)
    touchdowns = footfalls.touchdowns("LH")
    np.testing.assert_allclose(stride_phase[touchdowns], np.arange(touchdowns.size))
    assert fpat.circular(stride_phase[0] - phase) < 0.02
    assert stride_phase[-1] - stride_phase[0] == pytest.approx(
        (footfalls.frames - 1) / fps * LAB.stride_frequency, abs=0.03)
    assert np.all(np.diff(stride_phase) > 0)


def test_the_stride_phase_from_every_paw_is_steadier_than_from_one():
    """A left hind touchdown found two frames late (a thirtieth of a stride) bends the left
    hind paw's phase by that much, the phase from every paw by less than half of it."""
    fps = 60.0
    footfalls = ff.find_footfalls(tips(LAB, strides=3.0, fps=fps, phase=0.3), fps)
    contact = footfalls.contact.copy()
    late = footfalls.touchdowns("LH")[1]
    contact[late: late + 2, 0] = False
    moved = ff.Footfalls(contact, fps)
    even = sp.mean_stride_phase(footfalls)
    assert np.all(np.diff(even) > 0)
    np.testing.assert_allclose(even[footfalls.touchdowns("LH")], sp.stride_phase(footfalls)[
        footfalls.touchdowns("LH")], atol=0.03)
    one = np.abs(sp.stride_phase(moved) - sp.stride_phase(footfalls)).max()
    every = np.abs(sp.mean_stride_phase(moved) - even).max()
    assert one > 0.03 and every < 0.5 * one


def test_the_phase_of_a_stretch_keeps_its_count_where_a_paw_is_missed_elsewhere():
    """A left fore swing missed early in a session (the paw taken as down from its lift-off to
    its next touchdown) slips that paw's stride count by one for the rest of the session:
    each paw's lead taken over the whole session then puts a later stretch's left hind
    touchdowns 0.09 of a stride off whole numbers; taken over the stretch, on them."""
    fps = 60.0
    footfalls = ff.find_footfalls(tips(LAB, strides=6.0, fps=fps, phase=0.3), fps)
    contact = footfalls.contact.copy()
    lifted = footfalls.liftoffs("LF")[1]
    contact[lifted:footfalls.touchdowns("LF")[footfalls.touchdowns("LF") > lifted][0], 1] = True
    missed = ff.Footfalls(contact, fps)
    left_hind = missed.touchdowns("LH")
    start, stop = int(left_hind[2]), int(left_hind[4]) + 1
    inside = left_hind[2:5]
    whole_session = sp.mean_stride_phase(missed)[inside]
    stretch = sp.stretch_phase(missed, start, stop)
    assert np.abs(fpat.circular(whole_session)).min() > 0.05
    np.testing.assert_allclose(stretch[inside], [2, 3, 4], atol=0.01)
    assert np.all(np.diff(stretch) > 0)


def test_a_paw_that_keeps_no_steady_stride_bends_the_phase_of_a_stretch_little():
    """Both right paws' second touchdowns found 12 frames late (strides of 72 and 48 frames
    where the left hind's last 60): weighed like the left hind's, they put the count 4.5
    frames off whole strides at its touchdowns; weighed by how steadily each paw keeps its
    stride, within 0.15 frames."""
    fps = 60.0
    footfalls = ff.find_footfalls(tips(LAB, strides=4.0, fps=fps, phase=0.3), fps)
    contact = footfalls.contact.copy()
    for column, paw in ((2, "RH"), (3, "RF")):
        late = footfalls.touchdowns(paw)[1]
        contact[late:late + 12, column] = False
    uneven = ff.Footfalls(contact, fps)
    left_hind = uneven.touchdowns("LH")
    phase = sp.stretch_phase(uneven, int(left_hind[0]), int(left_hind[-1]) + 1)
    frames_per_stride = fps / LAB.stride_frequency
    assert np.abs(phase[left_hind] - np.arange(left_hind.size)).max() * frames_per_stride < 0.15


def phase_of(dog, **walk):
    motion = sy.walk(dog, **walk)
    skeleton = sk.canine(dog.proportions)
    return motion, sp.stride_phase(ff.find_footfalls(ff.paw_tips(skeleton, motion), motion.fps))


def test_sources_are_cut_to_the_phases_where_the_target_starts_and_ends():
    _, target = phase_of(sy.breed("german_shepherd"), strides=2.6, phase=0.3)
    _, a = phase_of(LAB, strides=4.0, phase=0.65)
    _, a2 = phase_of(replace(LAB, stride_frequency=0.8), strides=3.5, phase=0.1)
    b_range, segments, notes = pr.match_ranges(target, {"A": a, "A'": a2})
    assert b_range == (0, len(target))
    span = target[-1] - target[0]
    for name, phase in (("A", a), ("A'", a2)):
        [(start, stop)] = segments[name]
        assert fpat.circular(phase[start] - target[0]) < 0.02
        assert phase[stop - 1] - phase[start] == pytest.approx(span, abs=0.02)
    assert span == pytest.approx(2.6, abs=0.06)
    assert any(f"{span:.2f} strides" in note for note in notes)


def test_a_short_source_repeats_whole_strides_or_is_refused():
    _, target = phase_of(LAB, strides=3.0, phase=0.5)
    motion, short = phase_of(LAB, strides=2.2, phase=0.2)
    _, segments, notes = pr.match_ranges(target, {"A": short})
    pieces = segments["A"]
    assert len(pieces) >= 2
    assert fpat.circular(short[pieces[0][0]] - target[0]) < 0.02
    for (_, stop), (start, _) in zip(pieces, pieces[1:], strict=False):
        assert fpat.circular(short[stop] - short[start]) < 0.02  # each join keeps the phase
    frames = np.concatenate([np.arange(a, b) for a, b in pieces])
    assert len(frames) == pytest.approx(len(target), abs=2)
    assert any("repeated" in note for note in notes)
    joined = pr.take(motion, pieces)
    assert joined.frames == len(frames)
    step = np.diff(joined.curve("pelvis.loc_x"))
    assert step.max() < 2 * step.mean()  # travel continues across the join
    with pytest.raises(GaitAnalogyError, match="A holds 1.[0-9]+ strides .* B spans 2.9"):
        pr.match_ranges(target, {"A": short}, repeat=False)


def test_the_stride_phase_of_repeated_strides_counts_on_across_the_joins():
    """The joined motion's phase runs from B's first phase to its last a frame a step (a join
    at whole frames may skip one), as B's does: the timing by stride phase holds across the
    joins."""
    _, target = phase_of(LAB, strides=3.0, phase=0.5)
    _, short = phase_of(LAB, strides=2.2, phase=0.2)
    _, segments, _ = pr.match_ranges(target, {"A": short})
    phase = sp.joined_phase(short, segments["A"])
    assert phase.size == sum(b - a for a, b in segments["A"])
    step = np.median(np.diff(short))
    assert np.all(np.abs(np.diff(phase) - step) < 1.5 * step)  # no stride lost or gained
    assert phase[-1] - phase[0] == pytest.approx(target[-1] - target[0], abs=0.03)


def test_a_target_range_chosen_by_the_user():
    _, target = phase_of(LAB, strides=3.0)
    _, a = phase_of(LAB, strides=3.0, phase=0.5)
    b_range, segments, _ = pr.match_ranges(target, {"A": a}, target_range=(30, 120))
    assert b_range == (30, 120)
    [(start, stop)] = segments["A"]
    assert fpat.circular(a[start] - target[30]) < 0.02
    assert stop - start == pytest.approx(90, abs=1)
    with pytest.raises(GaitAnalogyError, match="frame range 120..30"):
        pr.match_ranges(target, {"A": a}, target_range=(120, 30))


def test_bone_tails_become_the_chain_ends():
    heads = np.zeros((2, 3, 3))
    tails = np.ones((2, 3, 3))
    names, parents, points = pw.with_tails(["root", "a", "b"], [-1, 0, 0], heads, tails)
    assert names == ["root", "a", "b", "a.tail", "b.tail"]
    assert parents == [-1, 0, 0, 1, 2]
    assert points.shape == (2, 5, 3) and points[:, 3:].min() == 1.0


def test_stride_phase_of_a_motion_with_one_or_no_reference_touchdown():
    fps = 60.0
    footfalls = ff.find_footfalls(tips(LAB, strides=1.3, fps=fps, phase=0.5), fps)
    assert footfalls.touchdowns("LH").size == 1
    phase = sp.stride_phase(footfalls)
    assert phase[-1] - phase[0] == pytest.approx((footfalls.frames - 1) / fps, abs=0.03)
    assert fpat.circular(phase[0] - 0.5) < 0.02
    contact = footfalls.contact.copy()
    contact[:, 0] = True  # the left hind never lifts
    with pytest.raises(GaitAnalogyError, match="left hind paw never touches down"):
        sp.stride_phase(st.Footfalls(contact, fps))


def test_synthetic_footfall_patterns_are_checked():
    with pytest.raises(GaitAnalogyError, match="unknown footfall pattern 'canter'"):
        sy.walk(LAB, footfall="canter")
    with pytest.raises(GaitAnalogyError, match="needs a phase for each of rear_L"):
        sy.walk(LAB, footfall={"rear_L": 0.0})


def test_analyse_an_armature_from_its_bone_heads_and_tails():
    skeleton = sk.canine(LAB.proportions)
    motion = sy.walk(LAB, strides=3, phase=0.25)
    heads, rotations = sk.forward_kinematics(skeleton, motion)
    ends = sk.end_positions(skeleton, heads, rotations)
    tails = heads.copy()  # only chain-ending bones' tails are used
    for joint, tip in ends.items():
        tails[:, skeleton.index(joint)] = tip
    gait = st.analyse(skeleton.joints, skeleton.parents, heads, tails, motion.fps)
    assert [gait.names[gait.paws[label]] for label in pw.PAW_LABELS] == [
        f"{paw}.tail" for paw in sk.PAWS]
    assert gait.pattern.name == "lateral-sequence walk"
    assert gait.tips.shape == (motion.frames, 4, 3)
    assert fpat.circular(gait.phase[0] - 0.25) < 0.02


def test_soft_tissue_movement_noise_and_gaps_leave_a_walk_a_walk():
    """Marker captures of other labs: the paw markers move 1.5 cm on the skin (peak to peak,
    at 2 Hz, each its own phase), with 3 mm noise and 5 % of each paw's frames lost in gaps of
    6."""
    fps = 100.0
    clean = tips(LAB, strides=4, fps=fps, phase=0.3)
    rng = np.random.default_rng(11)
    t = np.arange(len(clean)) / fps
    wobble = 0.0075 * np.sin(2 * np.pi * 2.0 * t[:, None, None] + rng.uniform(0, 6, (1, 4, 3)))
    marked = clean + wobble * [1.0, 1.0, 0.3] + rng.normal(scale=0.003, size=clean.shape)
    for p in range(4):
        for start in rng.choice(len(clean) - 6, size=len(clean) // 120, replace=False):
            marked[start:start + 6, p] = np.nan
    truth = fpat.footfall_pattern(ff.find_footfalls(clean, fps))
    found = fpat.footfall_pattern(ff.find_footfalls(marked, fps))
    assert found.name == "lateral-sequence walk"
    assert found.duty_factor == pytest.approx(truth.duty_factor, abs=0.06)
    for label in pw.PAW_LABELS[1:]:
        assert fpat.circular(found.lags[label] - truth.lags[label]) < 0.04, label
    assert found.stride_period == pytest.approx(truth.stride_period, rel=0.03)


def test_a_planted_tips_wobble_is_measured_off_each_plants_own_line():
    """Tips on sloping plants (a ramp, a sinking pad) that wobble 2 mm up and down: the wobble
    is 2 mm whatever each plant's height and slope; plants too short to fit are left out."""
    stance = np.zeros(400, dtype=bool)
    height = np.zeros(400)
    for k, (start, slope) in enumerate(((10, 0.001), (90, -0.002), (200, 0.0), (300, 0.004))):
        frames = np.arange(start, start + 60)
        stance[frames] = True
        height[frames] = 0.01 * k + slope * (frames - start) + 0.002 * (-1.0) ** frames
    stance[380:383] = True  # too short: its middle holds fewer than 3 frames
    height[380:383] = (0.5, -0.5, 0.5)
    assert ff._wobble(stance, height) == pytest.approx(0.002, abs=3e-4)
    assert ff._wobble(np.zeros(50, dtype=bool), np.zeros(50)) == 0.0
