"""The synthesis operator on armatures: new results, untouched inputs, clear refusals."""

import re
from dataclasses import replace

import bpy
import numpy as np
import pytest
from gait_analogy_extension.gait_analogy import skeleton
from gait_analogy_extension.gait_analogy.analogy.fit import Weights
from gait_analogy_extension.gait_analogy.analogy.timewarp import resample
from gait_analogy_extension.operators.synthesize import GAIT_OT_synthesize
from gait_analogy_extension.scene import animation, armature, synthesis
from gait_analogy_extension.scene.keys import RESULT_KEY

from tests.blender.roles import armatures
from tools.made_up_dogs import synthetic


def dog(scene, name, breed_name, condition=None, seed=0):
    breed = synthetic.breed(breed_name)
    motion = synthetic.walk(breed, strides=2)
    if condition:
        motion = synthetic.apply_condition(motion, synthetic.condition(condition), breed)
    motion = synthetic.add_noise(motion, degrees=0.2, metres=0.0, seed=seed)
    return armature.create_armature(bpy.context, scene.collection, name,
                                    skeleton.canine(breed.proportions), motion)


def snapshot(obj):
    """Everything of an input an analogy must leave alone."""
    action = obj.animation_data.action
    keys = {}
    for fcurve in animation.fcurves(action, obj):
        co = np.empty(2 * len(fcurve.keyframe_points))
        fcurve.keyframe_points.foreach_get("co", co)
        keys[(fcurve.data_path, fcurve.array_index)] = co
    bones = {b.name: tuple(b.head_local) + tuple(b.tail_local) for b in obj.data.bones}
    return obj.name, action.name, tuple(obj.matrix_world.col[3]), bones, keys


def same(a, b):
    return a[:4] == b[:4] and a[4].keys() == b[4].keys() and all(
        np.array_equal(a[4][k], b[4][k]) for k in a[4]
    )


def test_b_prime_is_a_new_armature_and_the_inputs_stay_as_they_were(scene):
    inputs = [dog(scene, "Lab", "labrador", seed=1),
              dog(scene, "Lab HD", "labrador", "hip_dysplasia", seed=2),
              dog(scene, "GSD", "german_shepherd", seed=3)]
    before = [snapshot(o) for o in inputs]
    result = bpy.ops.gait.synthesize(**armatures("Lab", "Lab HD", "GSD"))
    assert result == {"FINISHED"}
    made = [o for o in bpy.data.objects if RESULT_KEY in o]
    assert [o.name for o in made] == ["GSD as Lab HD"]
    b_prime = made[0]
    assert b_prime.animation_data.action.name not in {s[1] for s in before}
    assert [b.name for b in b_prime.data.bones] == [b.name for b in inputs[2].data.bones]
    assert all(same(s, snapshot(o)) for s, o in zip(before, inputs, strict=True))
    motion = armature.read_motion(b_prime)
    target = armature.read_motion(inputs[2])
    ratio = motion.frames / target.frames
    assert abs(ratio - 1.10) < 0.03, f"hip dysplasia walks 10 % slower; B' is {ratio:.3f} x B"
    assert "UNDO" in GAIT_OT_synthesize.bl_options


def test_every_combination_and_a_standard(scene):
    for i in (1, 2):
        dog(scene, f"Golden {i}", "golden_retriever", seed=i)
    for i in (1, 2, 3):
        dog(scene, f"Golden MD {i}", "golden_retriever", "muscular_dystrophy", seed=10 + i)
    dog(scene, "Lab", "labrador", seed=20)
    goldens = [f"Golden {i}" for i in (1, 2)], [f"Golden MD {i}" for i in (1, 2, 3)]
    bpy.ops.gait.synthesize(**armatures(*goldens, "Lab"))
    assert len([o for o in bpy.data.objects if RESULT_KEY in o]) == 6
    for obj in [o for o in bpy.data.objects if RESULT_KEY in o]:
        bpy.data.objects.remove(obj)
    bpy.ops.gait.synthesize(**armatures(*goldens, "Lab"), standard_affected=True)
    made = [o for o in bpy.data.objects if RESULT_KEY in o]
    assert len(made) == 2
    assert "standard(Golden MD 1+Golden MD 2+Golden MD 3)" in made[0][RESULT_KEY]


def test_armatures_with_other_bones_are_refused_by_name(scene):
    dog(scene, "Lab", "labrador")
    dog(scene, "Lab HD", "labrador", "hip_dysplasia")
    target = dog(scene, "GSD", "german_shepherd")
    target.data.bones["head"].name = "skull"
    with pytest.raises(RuntimeError, match="'GSD' and 'Lab' do not share their bones"):
        bpy.ops.gait.synthesize(**armatures("Lab", "Lab HD", "GSD"))
    assert not [o for o in bpy.data.objects if RESULT_KEY in o]


def test_a_script_names_armatures_with_commas_as_items(scene):
    for name, breed, condition in (("Dog, left", "labrador", None),
                                   ("Dog, left (HD)", "labrador", "hip_dysplasia"),
                                   ("GSD, right", "german_shepherd", None)):
        dog(scene, name, breed, condition)
    assert bpy.ops.gait.synthesize(**armatures("Dog, left", "Dog, left (HD)", "GSD, right")) == {
        "FINISHED"}
    assert [o.name for o in bpy.data.objects if RESULT_KEY in o] == [
        "GSD, right as Dog, left (HD)"]
    with pytest.raises(RuntimeError, match="healthy 'Dog' is not an armature"):
        bpy.ops.gait.synthesize(**armatures(["Dog", " left"], "Dog, left (HD)", "GSD, right"))


def test_missing_inputs_are_named(scene):
    dog(scene, "Lab", "labrador")
    with pytest.raises(RuntimeError, match="affected 'Nobody' is not an armature"):
        bpy.ops.gait.synthesize(**armatures("Lab", "Nobody", "Lab"))


def test_frame_ranges_choose_the_frames_that_correspond(scene):
    dog(scene, "Lab", "labrador", seed=1)
    dog(scene, "Lab HD", "labrador", "hip_dysplasia", seed=2)
    target = dog(scene, "GSD", "german_shepherd", seed=3)
    stride = round(60 / synthetic.breed("german_shepherd").stride_frequency)
    lab_stride = round(60 / synthetic.breed("labrador").stride_frequency)
    bpy.ops.gait.synthesize(**armatures("Lab", "Lab HD", "GSD"), healthy_range=(1, lab_stride),
                            affected_range=(1, round(1.1 * lab_stride)),
                            target_range=(1, stride))
    made = next(o for o in bpy.data.objects if RESULT_KEY in o)
    motion = armature.read_motion(made)
    assert target.animation_data.action.frame_range[1] >= 2 * stride
    assert abs(motion.frames / stride - 1.10) < 0.05, motion.frames


def joint_error_cm(obj, truth_motion, breed):
    """RMS joint-position error (cm) of an armature against a true motion, time-normalized."""
    skel = skeleton.canine(breed.proportions)
    truth, _ = skeleton.forward_kinematics(skel, truth_motion)
    motion = armature.read_motion(obj)
    names, heads, _ = armature.joint_positions(obj, *armature.frame_span(obj))
    heads = heads[:, [names.index(j) for j in skel.joints]].reshape(motion.frames, -1)
    times = np.linspace(0, motion.frames - 1, truth_motion.frames)
    heads = resample(heads, times).reshape(truth.shape)
    return 100 * float(np.sqrt(np.mean(np.sum((heads - truth) ** 2, axis=2))))


@pytest.mark.parametrize(("a_strides", "a2_strides"), [(4.2, 3.7), (1.6, 1.5)])
def test_captures_of_any_start_phase_and_length_are_matched_by_strides(scene, a_strides,
                                                                      a2_strides):
    """A, A' and B start at different phases; B' spans all of B, repeating A's strides if short."""
    lab, gsd = synthetic.breed("labrador"), synthetic.breed("german_shepherd")
    hip_dysplasia = synthetic.condition("hip_dysplasia")
    healthy = synthetic.walk(lab, strides=a_strides, phase=0.3)
    affected = synthetic.apply_condition(synthetic.walk(lab, strides=a2_strides, phase=0.55),
                                         hip_dysplasia, lab)
    target = synthetic.walk(gsd, strides=2.6, phase=0.7)
    for name, motion, breed in (("A", healthy, lab), ("A'", affected, lab), ("B", target, gsd)):
        armature.create_armature(bpy.context, scene.collection, name,
                                 skeleton.canine(breed.proportions), motion)
    bpy.ops.gait.synthesize(**armatures("A", "A'", "B"))
    b_prime = next(o for o in bpy.data.objects if RESULT_KEY in o)
    truth = synthetic.apply_condition(target, hip_dysplasia, gsd)
    frames = armature.read_motion(b_prime).frames
    assert abs(frames - truth.frames) <= 2, (frames, truth.frames)
    error = joint_error_cm(b_prime, truth, gsd)
    assert error < 2.0, f"B' is {error:.2f} cm RMS from the true affected dog"


def test_a_with_fewer_strides_than_b_repeats_the_same_strides_of_a_and_a2(scene):
    """A from 30 % of a stride, B from 70 %, five strides each: from B's phase A holds 4.6 of
    B's 5 strides, so a piece of A is repeated; A''s pieces are the same strides, and B'
    carries the condition as where no stride is repeated."""
    lab, gsd = synthetic.breed("labrador"), synthetic.breed("german_shepherd")
    hip_dysplasia = synthetic.condition("hip_dysplasia")
    healthy = synthetic.walk(lab, strides=5, phase=0.3)
    affected = synthetic.apply_condition(healthy, hip_dysplasia, lab)
    target = synthetic.walk(gsd, strides=5, phase=0.7)
    for name, motion, breed in (("A", healthy, lab), ("A'", affected, lab), ("B", target, gsd)):
        armature.create_armature(bpy.context, scene.collection, name,
                                 skeleton.canine(breed.proportions), motion)
    notes = []
    b_prime, = synthesis.synthesize(
        bpy.context, {"healthy": ["A"], "affected": ["A'"], "target": ["B"]},
        ranges=dict.fromkeys(synthesis.ROLES, (0, 0)),
        standards={"healthy": False, "affected": False}, weights=Weights(), report=notes.append)
    assert any("A holds only" in note and "repeated" in note for note in notes), notes
    truth = synthetic.apply_condition(target, hip_dysplasia, gsd)
    frames = armature.read_motion(b_prime).frames
    assert abs(frames - truth.frames) <= 2, (frames, truth.frames)
    error = joint_error_cm(b_prime, truth, gsd)
    assert error < 1.5, f"B' is {error:.2f} cm RMS from the true affected dog"


def uncut_session(pieces, condition=None):
    """A session of walks with a second's standing before each: ``pieces`` of (breed,
    strides), the condition applied to each walk."""
    parts, template = [], None
    for breed, strides in pieces:
        walk = synthetic.walk(breed, strides=strides, phase=0.4)
        if condition is not None:
            walk = synthetic.apply_condition(walk, condition, breed)
        template = walk
        values = walk.values.copy()
        if parts:
            x = walk.index("pelvis.loc_x")
            values[:, x] += parts[-1][-1, x]
        parts += [np.repeat(values[:1], 60, axis=0), values]
    return template.with_values(np.concatenate(parts))


@pytest.mark.parametrize("like", [0, 1])
def test_uncut_sessions_are_matched_by_their_strides(scene, like):
    """A and A' are sessions of one dog walking slowly, standing, walking faster; B walks like
    one of the two walks: A's strides are cut from that walk and A''s from the same strides,
    so B' carries the condition (the same bound as cut captures)."""
    lab = synthetic.breed("labrador")
    walks = [lab, replace(lab, speed=1.5 * lab.speed, stride_frequency=1.3 * lab.stride_frequency)]
    hip_dysplasia = synthetic.condition("hip_dysplasia")
    target = synthetic.walk(walks[like], strides=2.6, phase=0.7)
    for name, motion in (("A", uncut_session([(walks[0], 5.3), (walks[1], 5.6)])),
                         ("A'", uncut_session([(walks[0], 5.3), (walks[1], 5.6)], hip_dysplasia)),
                         ("B", target)):
        armature.create_armature(bpy.context, scene.collection, name,
                                 skeleton.canine(lab.proportions), motion)
    notes = []
    (b_prime,) = synthesis.synthesize(
        bpy.context, {"healthy": ["A"], "affected": ["A'"], "target": ["B"]},
        ranges=dict.fromkeys(synthesis.ROLES, (0, 0)),
        standards={"healthy": False, "affected": False}, weights=Weights(), report=notes.append)
    second_walk = {"A": 60 + 5.3 * 60 + 60, "A'": 1.1 * (60 + 5.3 * 60) + 60}  # first frames
    for name in ("A", "A'"):
        (first,) = [int(re.match(rf"{name}: frames (\d+)-", n)[1]) for n in notes
                    if n.startswith(f"{name}: frames")
                    and ("most like" in n or "of its session" in n)]
        assert (first > second_walk[name]) == (like == 1), (name, first, notes)
    truth = synthetic.apply_condition(target, hip_dysplasia, lab)
    frames = armature.read_motion(b_prime).frames
    assert abs(frames - truth.frames) <= 2, (frames, truth.frames)
    error = joint_error_cm(b_prime, truth, lab)
    assert error < 2.0, f"B' is {error:.2f} cm RMS from the true affected dog"
