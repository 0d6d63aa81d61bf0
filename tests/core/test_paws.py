"""The paws, pelvis, shoulders and head of any rig, and the steady stretches of uncut sessions.

Rigs are the canine skeleton's joints with extra chains added: a tail and ears that hang lower
than the paws, toes on every paw, misleading names.
"""

from dataclasses import replace

import numpy as np
import pytest

from gait_analogy import skeleton as sk
from gait_analogy.errors import GaitAnalogyError
from gait_analogy.gait import footfalls as ff
from gait_analogy.gait import paws as pw
from gait_analogy.gait import phase_ranges as pr
from gait_analogy.gait import stride_matching as sm
from gait_analogy.gait import stride_phase as sp
from gait_analogy.gait import strides as st
from gait_analogy.gait.landmarks import find_trunk
from tests.core.test_strides import canine_points
from tools.made_up_dogs import synthetic as sy

LAB = sy.breed("labrador")
FPS = 60.0


def rig(motion, heading_deg=0.0):
    """Names, parents and (frames, points, 3) positions of the Labrador's joints and end
    sites, turned about Z by ``heading_deg``."""
    return canine_points(LAB, motion, heading_deg)


def add_chain(names, parents, points, parent, name, path):
    """A chain of points hanging from ``parent``: ``path`` (frames, links, 3) positions."""
    for k in range(path.shape[1]):
        names.append(f"{name}{k}")
        parents.append(names.index(parent) if k == 0 else len(names) - 2)
        points = np.concatenate([points, path[:, k: k + 1]], axis=1)
    return names, parents, points


def with_low_tail_and_ears(motion):
    """A tail that sweeps along the ground behind the pelvis, 1 cm below the paws' level,
    and two ears hanging to the ground from the head: lower than any paw in swing."""
    names, parents, points = rig(motion)
    pelvis, head = points[:, names.index("pelvis")], points[:, names.index("head")]
    t = np.arange(motion.frames) / FPS
    tail = pelvis[:, None] + np.array([[-0.15, 0, -0.2], [-0.3, 0, -0.4]])[None]
    tail[:, 1, 2] = -0.01 + 0.005 * np.sin(2 * np.pi * t)
    tail[:, 1, 1] += 0.05 * np.sin(2 * np.pi * 2 * t)
    names, parents, points = add_chain(names, parents, points, "pelvis", "Tail", tail)
    for side, y in (("L", 0.06), ("R", -0.06)):
        ear = head[:, None] + np.array([[0.02, y, -0.1]])[None]
        ear[:, 0, 2] = -0.005
        names, parents, points = add_chain(names, parents, points, "head", f"Ear_{side}", ear)
    return names, parents, points


def found(names, paws):
    return {label: names[j] for label, j in paws.items()}


PAW_TAILS = {"LH": "rear_paw_L.tail", "LF": "front_paw_L.tail", "RH": "rear_paw_R.tail",
             "RF": "front_paw_R.tail"}


@pytest.mark.parametrize("heading", [0.0, 140.0])
def test_never_the_tail_or_the_ears_even_when_they_hang_lower(heading):
    names, parents, points = with_low_tail_and_ears(sy.walk(LAB, strides=3, fps=FPS))
    a = np.radians(heading)
    turn = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
    points = points @ turn.T
    ends = pw.chain_ends(parents)
    lowest = sorted(ends, key=lambda e: np.percentile(points[:, e, 2], 10))[:4]
    assert {names[e] for e in lowest} & {"Tail1", "Ear_L0", "Ear_R0"}  # the old trap
    paws = pw.find_paws(names, parents, points)
    assert found(names, paws) == PAW_TAILS
    trunk = find_trunk(parents, points, paws)
    assert [names[j] for j in (trunk.pelvis, trunk.thorax, trunk.head, trunk.nose)] == \
        ["pelvis", "thorax", "head", "head.tail"]


def test_toes_on_every_paw_and_names_that_mislead():
    names, parents, points = rig(sy.walk(LAB, strides=3, fps=FPS), 30.0)
    for paw in sk.PAWS:  # three toes a paw, 1.5 cm apart
        tip = points[:, names.index(f"{paw}.tail")]
        for k, shift in enumerate((-0.015, 0.0, 0.015)):
            names.append(f"{paw}.toe{k}")
            parents.append(names.index(paw))
            points = np.concatenate([points, (tip + [0.01, shift, 0.003 * k])[:, None]], axis=1)
    # the legs' bones named like a head and a tail, the head named like a paw: names are hints
    misleading = {"rear_paw_L": "TailTip", "front_paw_R": "Head_end", "head": "Paw"}
    names = [misleading.get(n, n) for n in names]
    paws = found(names, pw.find_paws(names, parents, points))
    assert paws["LH"].startswith("rear_paw_L.")  # points of the bone named "TailTip"
    assert paws["RF"].startswith("front_paw_R.")  # ... of "Head_end"
    assert paws["LF"].startswith("front_paw_L.") and paws["RH"].startswith("rear_paw_R.")


def test_a_rig_whose_legs_cannot_be_told_names_the_candidates_and_the_override():
    still = sy.walk(LAB, strides=1, fps=FPS).crop(0, 1)
    motion = still.with_values(np.repeat(still.values, 60, axis=0))  # standing
    names, parents, points = rig(motion)
    with pytest.raises(GaitAnalogyError, match=r"does not move.*rear_paw_L\.tail.*head\.tail"
                       r".*--paws LH=bone,LF=bone,RH=bone,RF=bone"):
        pw.find_paws(names, parents, points)
    names, parents, points = rig(sy.walk(LAB, strides=3, fps=FPS))
    pelvis, tip = names.index("pelvis"), names.index("rear_paw_L.tail")
    points[:, tip] = points[:, pelvis] + points[0, tip] - points[0, pelvis]  # a carried leg
    with pytest.raises(GaitAnalogyError, match=r"found 3 legs.*rear_paw_L\.tail 1\.0 low / 1\.0 "
                       r"lifted.*head\.tail 1\.1 low / 1\.1 lifted.*--paws"):
        pw.find_paws(names, parents, points)


def bone_positions(motion):
    """Bone heads and tails (frames, bones, 3) of the canine skeleton, as Blender gives them."""
    skeleton = sk.canine(LAB.proportions)
    heads, rotations = sk.forward_kinematics(skeleton, motion)
    tails = heads.copy()
    for joint, tip in sk.end_positions(skeleton, heads, rotations).items():
        tails[:, skeleton.index(joint)] = tip
    return skeleton, heads, tails


def session():
    """An uncut session: 1.5 s standing, 3 strides walking, 1 s standing, 6 strides walking
    faster, 1 s standing; (motion, first and last frame of the long walk)."""
    slow, fast = LAB, replace(LAB, speed=0.9, stride_frequency=1.15)
    pieces, marks = [], []
    for dog, strides, stand in ((slow, 3, 90), (fast, 6, 60)):
        walk = sy.walk(dog, strides=strides, fps=FPS)
        values = walk.values.copy()
        if pieces:
            x = walk.index("pelvis.loc_x")
            values[:, x] += pieces[-1][-1, x]
        first = np.repeat(values[:1], stand, axis=0)
        marks.append(sum(len(p) for p in pieces) + stand)
        pieces += [first, values]
    pieces.append(np.repeat(pieces[-1][-1:], 60, axis=0))
    motion = sy.walk(LAB, strides=1, fps=FPS)
    return motion.with_values(np.concatenate(pieces)), marks[1]


def test_the_steady_stretch_of_an_uncut_session_is_found_and_said():
    motion, long_walk = session()
    skeleton, heads, tails = bone_positions(motion)
    gait = st.analyse(skeleton.joints, skeleton.parents, heads, tails, FPS)
    longest = gait.stretches[0]
    assert longest.strides == 5  # 6 strides walked, 5 between the first and last touchdown
    assert gait.used == (longest.start, longest.stop)
    start_frame = long_walk + 0.0
    assert start_frame <= longest.start < start_frame + FPS / 1.15 + 2
    assert longest.speed == pytest.approx(0.9, rel=0.03)
    assert "the longest steady stretch" in gait.why and "5 strides at 0.90 m/s" in gait.why
    assert gait.pattern.name == "lateral-sequence walk"
    assert gait.pattern.stride_period == pytest.approx(1 / 1.15, rel=0.03)
    assert gait.pattern.duty_factor == pytest.approx(LAB.duty_factor, abs=0.04)


def test_a_capture_that_walks_throughout_is_used_whole():
    motion = sy.walk(LAB, strides=3.4, fps=FPS, phase=0.7)
    skeleton, heads, tails = bone_positions(motion)
    gait = st.analyse(skeleton.joints, skeleton.parents, heads, tails, FPS)
    assert gait.used == (0, motion.frames)
    assert "moves in its gait through all" in gait.why


def test_the_source_is_cut_from_its_own_steady_stretch():
    motion, long_walk = session()
    skeleton, heads, tails = bone_positions(motion)
    source = st.analyse(skeleton.joints, skeleton.parents, heads, tails, FPS)
    target = sp.stride_phase(source.footfalls)[source.used[0]: source.used[0] + 100]
    _, segments, notes = pr.match_ranges(target, {"A": source.phase},
                                         source_ranges={"A": source.used})
    (a, b), = segments["A"]
    assert source.used[0] <= a < b <= source.used[1]
    assert f"frames {a}-{b - 1}" in notes[-1]


def analysed(motion):
    skeleton, heads, tails = bone_positions(motion)
    return st.analyse(skeleton.joints, skeleton.parents, heads, tails, FPS)


@pytest.mark.parametrize("walk, speed", [("slow", LAB.speed), ("fast", 0.9)])
def test_a_source_is_cut_from_the_strides_most_like_the_target(walk, speed):
    """An uncut session walks 3 strides slowly and 6 fast: a target walking like either is
    matched to that walk's strides, not to the longest stretch."""
    motion, long_walk = session()
    source = analysed(motion)
    dog = LAB if walk == "slow" else replace(LAB, speed=0.9, stride_frequency=1.15)
    target = analysed(sy.walk(dog, strides=3.3, fps=FPS, phase=0.4))
    like = target.strides_within(target.used)
    (start, stop), chosen = sm.matching_strides(source, like, target.size, 0.4, 1.6)
    assert len(chosen) == 2
    assert (start >= long_walk) == (walk == "fast")
    assert all(s.speed == pytest.approx(speed, rel=0.05) for s in chosen)
    assert all(abs(s.turn) < 2 for s in chosen)
    assert chosen[0].start == start and chosen[-1].stop == stop - 1


def test_a_source_holding_fewer_strides_gives_its_most_alike_stretch_whole():
    motion, _ = session()
    source = analysed(motion)
    like = source.strides_within(source.used)
    assert sm.matching_strides(source, like, source.size, 0.0, 5.5) is None
    (start, stop), chosen = sm.matching_strides(source, like, source.size, 0.0, 5.5,
                                                fewer=True)
    assert (start, stop - 1) == (source.used[0], source.used[1])  # all 5 of the 6 needed
    assert pr.holds(source.phase[slice(*source.used)], 0.0, 4.9)
    assert not pr.holds(source.phase[slice(*source.used)], 0.0, 5.5)
    assert sm.describe_strides(like[:2]) == (
        f"2 strides at 0.90 m/s, {like[0].duration:.2f} s each, turning 0 degrees a stride")


def test_soft_tissue_movement_noise_and_gaps_leave_the_steady_stretches_of_a_session():
    """A marker capture of another lab of the uncut session: the paw and pelvis markers move
    1.5 cm on the skin (peak to peak, at 2 Hz, each its own phase), with 3 mm noise and 5 %
    of each paw's frames lost in gaps of 6: the same steady stretches, the same strides."""
    motion, _ = session()
    skeleton, heads, _ = bone_positions(motion)
    clean = analysed(motion)
    rng = np.random.default_rng(5)
    t = np.arange(motion.frames)[:, None, None] / FPS

    def marked(points):
        wobble = 0.0075 * np.sin(2 * np.pi * 2.0 * t + rng.uniform(0, 6, (1,) + points.shape[1:]))
        return points + wobble * [1.0, 1.0, 0.3] + rng.normal(scale=0.003, size=points.shape)

    marked_tips = marked(clean.tips)
    for p in range(4):
        for start in rng.choice(motion.frames - 6, size=motion.frames // 120, replace=False):
            marked_tips[start:start + 6, p] = np.nan
    pelvis = marked(heads[:, [skeleton.index("pelvis")]])[:, 0]
    stretches = st.steady_stretches(ff.find_footfalls(marked_tips, FPS), pelvis, clean.size)
    assert [s.strides for s in stretches] == [s.strides for s in clean.stretches]
    for found, truth in zip(stretches, clean.stretches, strict=True):
        assert abs(found.start - truth.start) <= 2 and abs(found.stop - truth.stop) <= 2
        assert found.speed == pytest.approx(truth.speed, rel=0.03)
