"""Footskate cleanup on armatures: paws held during plants, the rest of the motion left alone.

Figures are printed (run with -s to see them) and asserted:
- paw sliding during plants (mean horizontal paw-tip speed, cm/s) falls by at least 90 %;
- off the plants and their blend frames, no bone rotates by more than 0.05 degrees;
- knees and elbows: what the cleanup changes in their angle moves by at most 8 degrees a
  frame at 60 fps (13 where paws that slid 40 cm/s are held through their whole stance), their
  largest frame-to-frame change over the four limbs grows by at most 1 degree, and each
  limb's by at most 2.
"""

from pathlib import Path

import bpy
import numpy as np
import pytest
from gait_analogy_extension.gait_analogy import skeleton
from gait_analogy_extension.gait_analogy.gait import footfalls, footplant
from gait_analogy_extension.gait_analogy.gait.paws import PAW_LABELS
from gait_analogy_extension.scene import animation, armature, files, footskate
from gait_analogy_extension.scene.keys import FOOTSKATE_KEY, PLANTS_KEY
from mathutils import Matrix

import batch
from tests.blender.roles import armatures
from tools.made_up_dogs import synthetic

FPS = 60
BREED = synthetic.breed("labrador")
SKELETON = skeleton.canine(BREED.proportions)
BLEND = 6  # frames: the default 0.1 s at 60 fps


def make_dog(scene, name, motion, skel=SKELETON):
    scene.render.fps = FPS
    obj = armature.create_armature(bpy.context, scene.collection, name, skel, motion)
    bpy.context.view_layer.objects.active = obj
    return obj


def hip_dysplasia():
    """The Labrador with hip dysplasia: its rear paws slide ~38 cm/s, its front paws ~14."""
    walk = synthetic.walk(BREED, strides=3, fps=FPS)
    return synthetic.apply_condition(walk, synthetic.condition("hip_dysplasia"))


SLIDE_M, SLIDE_HZ = 0.015, 2.0


def known_slide():
    """The healthy walk with the root shaken back and forth: every planted paw slides with it,
    at a mean speed of 4 * amplitude * frequency = 12 cm/s."""
    motion = synthetic.walk(BREED, strides=3, fps=FPS)
    values = motion.values.copy()
    t = np.arange(motion.frames) / FPS
    values[:, motion.index("pelvis.loc_x")] += SLIDE_M * np.sin(2 * np.pi * SLIDE_HZ * t)
    return motion.with_values(values)


def chains_of(obj, paws=None):
    """The paw bones {"LH": bone, ...} and limb chains the cleanup finds on ``obj``."""
    start, end = (int(round(f)) for f in obj.animation_data.action.frame_range)
    return footskate.limbs(obj, *armature.joint_positions(obj, start, end), paws)


def measure(obj, plants=None):
    """Paw tips and knee/elbow angles per frame; plants found on the tips (the stances the
    contact detector finds) if not given."""
    fps = obj.get(armature.FPS_KEY, FPS)
    action = obj.animation_data.action
    start, end = (int(round(f)) for f in action.frame_range)
    names, heads, tails = armature.joint_positions(obj, start, end)
    at = {n: i for i, n in enumerate(names)}
    bones, chains = footskate.limbs(obj, names, heads, tails)
    tips = {paw: tails[:, at[paw]] for paw in chains}
    if plants is None:
        found = footfalls.find_footfalls(np.stack([tips[bones[p]] for p in PAW_LABELS], axis=1),
                                         fps, rolling=True)
        plants = {bones[p]: footplant.plants_of(found.stances(p), tips[bones[p]])
                  for p in PAW_LABELS}
    sliding = {paw: footplant.sliding_speed(tips[paw], fps, plants[paw]) for paw in chains}
    knees = {paw: footplant.joint_angle(heads[:, at[c[0]]], heads[:, at[c[1]]],
                                        tails[:, at[c[1]]]) for paw, c in chains.items()}
    return plants, sliding, knees, tips


def rotations(motion, bone):
    angles = np.stack([motion.curve(f"{bone}.rot_{a}") for a in "xyz"], axis=1)
    return skeleton.rotations_from_euler(angles)


def largest_turn_off_plants(obj, plants, tips, before, after):
    """Largest rotation (deg) of a bone between two motions on frames where no hold of its
    limb is on (every frame for bones outside the limb chains); ``tips``: the paw tips before."""
    _, chains = chains_of(obj)
    free = {bone: np.ones(before.frames, bool) for bone in SKELETON.joints}
    for paw, chain in chains.items():
        held = footskate.hold_weights(obj, chains, tips[paw], plants[paw], FPS, BLEND).sum(
            axis=0) > 0
        for bone in chain:
            free[bone] = ~held
    return max(np.degrees((rotations(before, b).inv() * rotations(after, b)).magnitude())
               [free[b]].max(initial=0.0) for b in SKELETON.joints)


def check_cleanup(obj, label, pop_bound):
    before_motion = armature.read_motion(obj)
    plants, before, knees_before, tips = measure(obj)
    assert bpy.ops.gait.clean_footskate() == {"FINISHED"}
    _, after, knees_after, _ = measure(obj, plants)
    after_motion = armature.read_motion(obj)
    slide_before = np.mean(list(before.values())) * 100
    slide_after = np.mean(list(after.values())) * 100
    turned = largest_turn_off_plants(obj, plants, tips, before_motion, after_motion)
    added = max(np.abs(np.diff(knees_after[p] - knees_before[p])).max() for p in plants)
    pop_before = max(np.abs(np.diff(k)).max() for k in knees_before.values())
    pop_after = max(np.abs(np.diff(k)).max() for k in knees_after.values())
    print(f"\n{label}: paw sliding {slide_before:.1f} -> {slide_after:.2f} cm/s "
          f"({100 * (1 - slide_after / slide_before):.1f} % less); largest rotation off the "
          f"plants {turned:.4f} deg; knee/elbow change added {added:.2f} deg/frame; largest "
          f"knee/elbow step {pop_before:.1f} -> {pop_after:.1f} deg/frame")
    for paw in plants:
        print(f"  {paw}: {len(plants[paw])} plants "
              f"{[(p.start, p.stop) for p in plants[paw]]}, {before[paw] * 100:.1f} -> "
              f"{after[paw] * 100:.2f} cm/s")
    assert slide_after <= 0.1 * slide_before
    assert all(after[p] <= 0.1 * before[p] + 0.002 for p in plants)  # each paw, within 2 mm/s
    assert turned < 0.05
    assert added <= pop_bound
    assert pop_after <= pop_before + 1.0
    assert_knees_and_elbows_smooth(knees_before, knees_after)
    return slide_before, slide_after


def assert_knees_and_elbows_smooth(before, after):
    """Each knee and elbow (angles per paw bone, degrees per frame) steps by at most 2 degrees
    a frame more than it did before the cleanup: no pop of a leg."""
    for paw in before:
        steps = [float(np.abs(np.diff(k)).max()) for k in (before[paw], after[paw])]
        print(f"  {paw}: largest knee/elbow step {steps[0]:.1f} -> {steps[1]:.1f} deg/frame")
        assert steps[1] <= steps[0] + 2.0, paw


def test_hip_dysplasia_paws_stop_sliding(scene):
    obj = make_dog(scene, "Lab HD", hip_dysplasia())
    slide_before, _ = check_cleanup(obj, "hip dysplasia", pop_bound=13.0)
    assert slide_before > 20.0  # the fixture does slide: ~26 cm/s over the four paws
    assert "paw sliding" in obj[FOOTSKATE_KEY]
    shown = obj[PLANTS_KEY].to_dict()  # the plants as the action's frame numbers (from 1)
    ranges = [tuple(map(int, r.split("-"))) for r in shown["rear_paw_L"].split(", ")]
    # the true stances: 62 % of each 66-frame stride (60 frames, 10 % slower), from frame 1;
    # each plant holds the whole stance and at most the 4 frames either side where the paw,
    # touching down or rolling off, is already (still) at its ground level
    truth = [(1, 41), (67, 107), (133, 173)]
    assert len(ranges) == 3
    assert all(ta - 4 <= a <= ta + 2 and tb - 2 <= b <= tb + 4
               for (a, b), (ta, tb) in zip(ranges, truth, strict=True)), ranges


def test_a_known_slide_is_taken_out(scene):
    scene.frame_start = 11  # an action that does not start at frame 1
    obj = make_dog(scene, "Lab slide", known_slide())
    assert obj.animation_data.action.frame_range[0] == 11
    slide_before, _ = check_cleanup(obj, "known slide", pop_bound=8.0)
    assert slide_before == pytest.approx(4 * SLIDE_M * SLIDE_HZ * 100, rel=0.2)


def test_a_noisy_capture_is_cleaned_too(scene):
    noisy = synthetic.add_noise(hip_dysplasia(), degrees=0.3, metres=0.001, seed=4)
    obj = make_dog(scene, "Lab HD noisy", noisy)
    check_cleanup(obj, "hip dysplasia with 0.3 deg and 1 mm noise", pop_bound=15.0)


def test_the_root_is_lowered_where_a_plant_is_out_of_reach(scene):
    motion = synthetic.walk(BREED, strides=3, fps=FPS)
    values = motion.values.copy()  # an 8 cm shake at 1 Hz stretches the legs past their reach
    values[:, motion.index("pelvis.loc_x")] += 0.08 * np.sin(2 * np.pi * np.arange(
        motion.frames) / FPS)
    obj = make_dog(scene, "Lab shaken", motion.with_values(values))
    before = armature.read_motion(obj)
    plants, _, _, _ = measure(obj)
    result = footskate.clean_footskate(bpy.context, obj)
    after = armature.read_motion(obj)
    _, sliding, _, tips = measure(obj, plants)
    lowering = before.curve("pelvis.loc_z") - after.curve("pelvis.loc_z")
    print(f"\nshaken: root lowered up to {result.lowered * 100:.1f} cm; paw sliding "
          f"{np.mean(list(result.sliding_before.values())) * 100:.1f} -> "
          f"{np.mean(list(sliding.values())) * 100:.2f} cm/s")
    assert result.lowered > 0.01
    assert lowering.min() > -1e-6 and lowering.max() == pytest.approx(result.lowered, abs=1e-5)
    assert np.abs(np.diff(lowering)).max() <= result.lowered / BLEND + 1e-6  # eased in and out
    for paw, paw_plants in result.plants.items():  # every held paw stands where it is held
        stance = sum(p.frames for p in plants[paw])
        print(f"  {paw}: held {sum(p.frames for p in paw_plants)} of its {stance} stance "
              "frames (the others out of the leg's reach)")
        assert sum(p.frames for p in paw_plants) >= 0.9 * stance
        for plant in paw_plants:
            gap = np.linalg.norm(tips[paw][plant.start : plant.stop, :2] - plant.target[:2],
                                 axis=1)
            assert gap.max() < 0.001


def test_helpers_are_removed_unless_kept(scene):
    obj = make_dog(scene, "Lab", hip_dysplasia())
    objects, actions = set(bpy.data.objects), set(bpy.data.actions)
    assert bpy.ops.gait.clean_footskate() == {"FINISHED"}
    assert set(bpy.data.objects) == objects and set(bpy.data.actions) == actions
    assert not any(pb.constraints for pb in obj.pose.bones)
    paths = [fc.data_path for fc in animation.fcurves(obj.animation_data.action, obj)]
    assert not [p for p in paths if "constraints" in p]
    assert not [p for p in paths if p.endswith(".location") and "pelvis" not in p]

    other = make_dog(scene, "Lab 2", hip_dysplasia())
    plants, _, _, tips = measure(other)
    baked_result = bpy.ops.gait.clean_footskate(keep_helpers=True)
    assert baked_result == {"FINISHED"}
    helpers = [o for o in bpy.data.objects if o.get(footskate.HELPER_KEY) == other.name]
    count = sum(len(p) for p in plants.values())
    assert len(helpers) == count + 2 * len(plants)  # a spot per plant, a target and pole a paw
    kept = [c for pb in other.pose.bones for c in pb.constraints]
    assert len(kept) == 4 and all(c.type == "IK" and not c.enabled for c in kept)
    _, sliding, _, _ = measure(other, plants)  # the baked action plays as cleaned
    assert max(sliding.values()) < 0.005
    spot = bpy.data.objects[f"{other.name} rear_paw_L plant 2"]
    np.testing.assert_allclose(spot.location, plants["rear_paw_L"][1].target, atol=1e-6)
    # a second run clears the kept helpers first and does not stack new ones on them
    assert bpy.ops.gait.clean_footskate() == {"FINISHED"}
    assert not [o for o in bpy.data.objects if o.get(footskate.HELPER_KEY) == other.name]
    assert not any(pb.constraints for pb in other.pose.bones)


def snapshot(obj):
    keys = {}
    for fcurve in animation.fcurves(obj.animation_data.action, obj):
        co = np.empty(2 * len(fcurve.keyframe_points))
        fcurve.keyframe_points.foreach_get("co", co)
        keys[(fcurve.data_path, fcurve.array_index)] = co
    return obj.animation_data.action.name, tuple(obj.matrix_world.col[3]), keys


def test_only_the_active_armature_and_its_limb_chains_change(scene):
    bystander = make_dog(scene, "Bystander", hip_dysplasia())
    untouched = snapshot(bystander)
    obj = make_dog(scene, "Lab", hip_dysplasia())
    before = snapshot(obj)[2]
    assert bpy.ops.gait.clean_footskate() == {"FINISHED"}
    after = snapshot(bystander)
    assert after[:2] == untouched[:2] and after[2].keys() == untouched[2].keys()
    assert all(np.array_equal(after[2][k], untouched[2][k]) for k in untouched[2])
    _, chains = chains_of(obj)
    limb_bones = {b for c in chains.values() for b in c}
    changed = {path.split('"')[1] for (path, _), co in snapshot(obj)[2].items()
               if not np.array_equal(co, before[(path, _)])}
    assert changed <= limb_bones | {"pelvis"}
    assert changed & limb_bones


def test_a_shared_action_is_copied_not_changed_for_the_others(scene):
    obj = make_dog(scene, "Lab", hip_dysplasia())
    twin = make_dog(scene, "Twin", synthetic.walk(BREED, strides=1, fps=FPS))
    shared = obj.animation_data.action
    twin.animation_data.action = shared
    if bpy.app.version >= (4, 4, 0):  # layered actions: the twin takes the same slot
        twin.animation_data.action_slot = obj.animation_data.action_slot
    untouched = snapshot(twin)
    bpy.context.view_layer.objects.active = obj
    plants, _, _, _ = measure(obj)
    assert bpy.ops.gait.clean_footskate() == {"FINISHED"}
    assert obj.animation_data.action != shared and twin.animation_data.action == shared
    after = snapshot(twin)
    assert all(np.array_equal(after[2][k], untouched[2][k]) for k in untouched[2])
    assert "the action was shared" in obj[FOOTSKATE_KEY]
    _, sliding, _, _ = measure(obj, plants)
    assert max(sliding.values()) < 0.005


def test_the_last_step_of_a_synthesis_cleans_b_prime_only(scene):
    samples = Path(batch.ROOT) / "samples"
    inputs = [files.import_bvh(bpy.context, samples / f"{stem}.bvh") for stem in
              ("labrador_healthy", "labrador_hip_dysplasia", "german_shepherd_healthy")]
    files.set_scene_rate(scene, FPS)
    before = set(bpy.data.objects)
    names = (obj.name for obj in inputs)
    assert bpy.ops.gait.synthesize(**armatures(*names)) == {"FINISHED"}
    (b_prime,) = set(bpy.data.objects) - before
    assert bpy.context.active_object == b_prime
    untouched = [snapshot(obj) for obj in inputs]
    plants, sliding, knees_before, _ = measure(b_prime)
    assert bpy.ops.gait.clean_footskate() == {"FINISHED"}
    _, after, knees_after, _ = measure(b_prime, plants)
    print(f"\nB' {b_prime.name!r}: paw sliding {np.mean(list(sliding.values())) * 100:.1f} -> "
          f"{np.mean(list(after.values())) * 100:.2f} cm/s")
    assert np.mean(list(after.values())) <= 0.1 * np.mean(list(sliding.values()))
    assert_knees_and_elbows_smooth(knees_before, knees_after)
    for obj, was in zip(inputs, untouched, strict=True):
        now = snapshot(obj)
        assert now[:2] == was[:2] and all(np.array_equal(now[2][k], was[2][k]) for k in was[2])


def renamed_skeleton():
    """The canine skeleton with BVH-style names, so nothing is found by name."""
    names = tuple(f"Bone{j:02d}" for j in range(len(SKELETON.joints)))
    ends = {names[SKELETON.index(j)]: v for j, v in SKELETON.end_sites.items()}
    return skeleton.Skeleton(names, SKELETON.parents, SKELETON.offsets, ends)


def renamed_motion(motion, skel):
    mapping = dict(zip(SKELETON.joints, skel.joints, strict=True))
    names = tuple(mapping[n.split(".")[0]] + "." + n.split(".")[1] for n in motion.dof_names)
    return type(motion)(motion.values, names, fps=motion.fps, root=mapping[motion.root])


def bvh_dog(scene, tmp_path, name):
    """The dysplastic dog with BVH-style bone names, through a BVH file (Euler XYZ bones, the
    importer's bone rolls), its object turned and moved away from the origin."""
    skel = renamed_skeleton()
    made = make_dog(scene, name, renamed_motion(hip_dysplasia(), skel), skel)
    frames = int(made.animation_data.action.frame_range[1])
    path = files.export_bvh(bpy.context, made, tmp_path / f"{name}.bvh", FPS, frames)
    bpy.data.objects.remove(made)
    scene.render.fps = 24  # the capture's own rate (60) is kept on the object
    obj = files.import_bvh(bpy.context, path)
    obj.matrix_world = Matrix.Translation((3.0, 1.0, 0.0)) @ Matrix.Rotation(1.0, 4, "Z")
    bpy.context.view_layer.objects.active = obj
    bpy.context.view_layer.update()
    return skel, obj


def test_any_armature_by_lowest_chains_or_by_named_paws(scene, tmp_path):
    skel, obj = bvh_dog(scene, tmp_path, "BVH dog")
    assert {pb.rotation_mode for pb in obj.pose.bones} == {"XYZ"}
    bones, chains = chains_of(obj)
    expected = {skel.joints[SKELETON.index(p)] for p in skeleton.PAWS}
    assert set(chains) == expected and all(len(c) == 4 for c in chains.values())
    _, before, _, _ = measure(obj)
    assert bpy.ops.gait.clean_footskate() == {"FINISHED"}
    _, after, _, _ = measure(obj)
    print(f"\nBVH dog: paw sliding {np.mean(list(before.values())) * 100:.1f} -> "
          f"{np.mean(list(after.values())) * 100:.2f} cm/s")
    assert np.mean(list(after.values())) <= 0.1 * np.mean(list(before.values()))

    _, other = bvh_dog(scene, tmp_path, "BVH dog 2")
    named = ",".join(f"{label}={bone}" for label, bone in bones.items())
    assert bpy.ops.gait.clean_footskate(paws=named) == {"FINISHED"}
    assert "on 4 paws" in other[FOOTSKATE_KEY]
    with pytest.raises(RuntimeError, match="no bone named 'LeftToe'"):
        bpy.ops.gait.clean_footskate(paws=named.replace(bones["LH"], "LeftToe"))
    with pytest.raises(RuntimeError, match="LH=bone,LF=bone,RH=bone,RF=bone"):
        bpy.ops.gait.clean_footskate(paws=bones["LH"])


def test_refusals_say_what_is_wrong(scene):
    bpy.context.view_layer.objects.active = None
    assert not bpy.ops.gait.clean_footskate.poll()
    empty = bpy.data.objects.new("Rig", bpy.data.armatures.new("Rig"))
    scene.collection.objects.link(empty)
    bpy.context.view_layer.objects.active = empty
    assert not bpy.ops.gait.clean_footskate.poll()  # no action
    # a dog that glides 3 m/s over the floor with its legs still never plants a paw
    frames = 60
    still = synthetic.walk(BREED, strides=1, fps=FPS).crop(0, 1)
    values = np.repeat(still.values, frames, axis=0)
    values[:, still.index("pelvis.loc_x")] = 3.0 * np.arange(frames) / FPS
    glider = make_dog(scene, "Glider", still.with_values(values))
    untouched = snapshot(glider)
    with pytest.raises(RuntimeError, match="found 0 legs.*--paws"):
        bpy.ops.gait.clean_footskate()
    assert not any(pb.constraints for pb in glider.pose.bones)
    assert not [o for o in bpy.data.objects if o.get(footskate.HELPER_KEY)]
    assert snapshot(glider)[2].keys() == untouched[2].keys()
    # a limb bone with a constraint of the user's would be baked twice: refused, nothing changed
    obj = make_dog(scene, "Constrained", hip_dysplasia())
    obj.pose.bones["shin_L"].constraints.new("LIMIT_ROTATION")
    untouched = snapshot(obj)
    with pytest.raises(RuntimeError, match="'shin_L' of armature 'Constrained' has constraints"):
        bpy.ops.gait.clean_footskate()
    after = snapshot(obj)
    assert after[2].keys() == untouched[2].keys()
    assert all(np.array_equal(after[2][k], untouched[2][k]) for k in untouched[2])
