"""The compare layout (placement, phase, inputs untouched, markers, labels) and the preview
body's binding, on the sample skeleton and on a real dog's captures."""

import json
import math
from pathlib import Path

import bpy
import numpy as np
import pytest
from gait_analogy_extension.gait_analogy import body as shapes
from gait_analogy_extension.gait_analogy import skeleton
from gait_analogy_extension.gait_analogy.gait import strides
from gait_analogy_extension.scene import animation, armature, body, compare, gaits
from mathutils import Matrix

from tools.made_up_dogs import synthetic

ROOT = Path(__file__).resolve().parents[2]
CAPTURES = ROOT.parent / "shared" / "dog-captures"
REAL_PAWS = {"LH": "LeftFoot", "LF": "LeftHand", "RH": "RightFoot", "RF": "RightHand"}


def add_dog(scene, name, breed, *, phase, condition=None):
    dog = synthetic.breed(breed)
    motion = synthetic.walk(dog, strides=3, phase=phase)
    if condition:
        motion = synthetic.apply_condition(motion, synthetic.condition(condition), dog)
    obj = armature.create_armature(bpy.context, scene.collection, name,
                                   skeleton.canine(dog.proportions), motion)
    obj[armature.FPS_KEY] = motion.fps
    return obj


@pytest.fixture
def dogs(scene):
    """Four walks starting at different stride phases; A walks elsewhere in the room, turned
    by 120 degrees."""
    roles = {
        "A": add_dog(scene, "Lab", "labrador", phase=0.1),
        "A'": add_dog(scene, "Lab HD", "labrador", phase=0.7, condition="hip_dysplasia"),
        "B": add_dog(scene, "GSD", "german_shepherd", phase=0.35),
        "B'": add_dog(scene, "GSD HD", "german_shepherd", phase=0.55,
                      condition="hip_dysplasia"),
    }
    roles["A"].matrix_world = Matrix.Translation((3.0, -2.0, 0.0)) @ Matrix.Rotation(
        math.radians(120), 4, "Z")
    bpy.context.view_layer.update()
    return roles


def fingerprint(obj):
    """What must not change on an input: transform, action, its keys, NLA tracks."""
    action = obj.animation_data.action
    keys = [tuple(k.co) for fc in animation.fcurves(action, obj) for k in fc.keyframe_points]
    return (tuple(map(tuple, obj.matrix_world)), action.name, len(keys), keys[::97],
            len(obj.animation_data.nla_tracks), obj.data.name, len(obj.data.bones))


def test_layout_lanes_start_line_and_direction(scene, dogs):
    before = {role: fingerprint(obj) for role, obj in dogs.items()}
    layout = compare.build_layout(bpy.context, dogs)
    assert {role: fingerprint(obj) for role, obj in dogs.items()} == before
    first, last = layout.frames
    assert (scene.frame_start, scene.frame_end) == (first, last)
    b_prime = dogs["B'"].animation_data.action.frame_range
    assert last - first == int(b_prime[1] - b_prime[0])  # B' plays all of its frames
    lanes = []
    for role in compare.ROLES:
        copy = layout.copies[role]
        assert copy.name == f"{role}: {dogs[role].name}"
        assert copy.data != dogs[role].data and copy.animation_data.action is None
        names, heads, _ = layout.positions[role]
        root = heads[:, names.index(armature.root_bone(copy).name)]
        assert abs(root[0, 0]) < 0.01, role  # everybody starts on the line X = 0
        travel = root[-1, :2] - root[0, :2]
        assert travel[0] > 1.0 and abs(travel[1]) < 0.1, role  # ... and walks along +X
        lanes.append(root[0, 1])
        assert {bone.color.palette for bone in copy.data.bones} == {compare.PALETTES[role]}
    # A, A', B, B' from the far lane to the near one, a lane apart, wider than the dogs
    assert np.diff(lanes) == pytest.approx([-layout.lane_m] * 3, abs=0.05)
    assert layout.lane_m > 1.0
    labels = sorted(o.data.body for o in layout.collection.objects if o.type == "FONT")
    assert labels == sorted(f"{role}: {dogs[role].name}" for role in compare.ROLES)


def test_layout_starts_in_step_and_marks_b_prime_touchdowns(scene, dogs):
    layout = compare.build_layout(bpy.context, dogs)
    phases, gaits_of = {}, {}
    for role, copy in layout.copies.items():
        names, heads, tails = layout.positions[role]
        played = int(copy.animation_data.nla_tracks[0].strips[0].frame_end) - layout.frames[0]
        gait = strides.analyse(names, gaits.bone_parents(copy, names), heads[:played],
                               tails[:played], armature.frame_rate(dogs[role]))
        phases[role] = gait.phase[0] % 1.0
        gaits_of[role] = gait
    reference = phases["B'"]
    for role, phase in phases.items():
        gap = abs((phase - reference + 0.5) % 1.0 - 0.5)
        assert gap < 0.03, (role, phase, reference)
    markers = {}
    for marker in scene.timeline_markers:
        markers.setdefault(marker.name, []).append(marker.frame)
    for paw in strides.PAW_LABELS:
        found = gaits_of["B'"].footfalls.touchdowns(paw) + layout.frames[0]
        wanted = sorted(markers[f"B' {paw} touchdown"])
        assert len(wanted) == len(found), paw
        assert np.abs(np.array(wanted) - found).max() <= 1, paw


def evaluated_vertices(obj):
    """World positions (n, 3) of a mesh object's vertices after its modifiers."""
    depsgraph = bpy.context.evaluated_depsgraph_get()
    evaluated = obj.evaluated_get(depsgraph)
    mesh = evaluated.to_mesh()
    co = np.empty(len(mesh.vertices) * 3)
    mesh.vertices.foreach_get("co", co)
    evaluated.to_mesh_clear()
    return co.reshape(-1, 3) @ np.array(obj.matrix_world)[:3, :3].T + np.array(
        obj.matrix_world)[:3, 3]


def assert_body_follows_bones(scene, arm, shown, frames):
    rest = np.array([v.co for v in shown.data.vertices])
    groups = {g.index: g.name for g in shown.vertex_groups}
    bone_of = np.array([groups[v.groups[0].group] for v in shown.data.vertices])
    assert all(len(v.groups) == 1 for v in shown.data.vertices)
    assert set(bone_of) <= {b.name for b in arm.data.bones}
    for frame in frames:
        scene.frame_set(frame)
        moved = evaluated_vertices(shown)
        for name in set(bone_of):
            pose = arm.pose.bones[name]
            deform = np.array(arm.matrix_world @ pose.matrix @ pose.bone.matrix_local.inverted())
            mine = bone_of == name
            wanted = rest[mine] @ deform[:3, :3].T + deform[:3, 3]
            assert np.abs(moved[mine] - wanted).max() < 1e-4, (frame, name)
    return bone_of


def test_preview_body_follows_the_bones_of_the_sample_skeleton(scene, dogs):
    gsd = dogs["B"]
    shown = body.add_preview_body(gsd, scene.collection, (0.2, 0.6, 0.2, 1.0))
    assert shown.parent == gsd and shown.modifiers[0].object == gsd
    bone_of = assert_body_follows_bones(scene, gsd, shown, (1, 37, 90))
    # a dog's shape: the trunk far thicker than a shin, every bone covered
    assert set(bone_of) == {b.name for b in gsd.data.bones if b.length > 1e-6}
    rest = np.array([v.co for v in shown.data.vertices])

    def thickness(name):
        bone = gsd.data.bones[name]
        points = rest[bone_of == name] - np.array(bone.head_local)
        axis = np.array((bone.tail_local - bone.head_local).normalized())
        return np.linalg.norm(points - np.outer(points @ axis, axis), axis=1).max()

    assert thickness("thorax") > 2.5 * thickness("shin_L")
    assert thickness("lumbar") == pytest.approx(shapes.RADIUS_OF_LEG["trunk"] * shapes.leg_length(
        np.array([b.head_local for b in gsd.data.bones]),
        np.array([b.tail_local for b in gsd.data.bones]),
        [gsd.data.bones.find(n) for n in ("thigh_L", "shin_L", "hock_L", "rear_paw_L")]),
        rel=0.05)


def import_real(name):
    """A real dog's capture (centimetres) as an armature in metres."""
    path = CAPTURES / f"{name}.bvh"
    assert path.is_file(), f"the shared dog captures are missing: {path}"
    before = set(bpy.data.objects)
    bpy.ops.import_anim.bvh(filepath=str(path), global_scale=0.01, frame_start=1,
                            use_fps_scale=False, update_scene_fps=False,
                            update_scene_duration=False, rotate_mode="NATIVE",
                            axis_forward="-Z", axis_up="Y")
    obj = next(o for o in bpy.data.objects if o not in before)
    obj[armature.FPS_KEY] = 60.0
    return obj


def test_preview_body_and_report_on_a_real_dog(scene, tmp_path):
    walk, trot = import_real("D1_008_KAN01_001"), import_real("D1_009_KAN01_002")
    shown = body.add_preview_body(walk, scene.collection, (1.0, 0.5, 0.0, 1.0), paws=REAL_PAWS)
    bone_of = assert_body_follows_bones(scene, walk, shown, (200, 640))
    assert {"Head", "Spine1", "LeftLeg", "RightForeArm"} <= set(bone_of)
    roles = {"A": walk, "A'": trot, "B": trot, "B'": walk}
    json_path, png_path, pdf_path = gaits.write_report(tmp_path / "real.json", roles,
                                                       paws=REAL_PAWS)
    written = json.loads(json_path.read_text())
    joints = [sorted(m["joint_angles"]) for m in written["motions"]]
    doffed = [sorted(m["range_of_motion"]) for m in written["motions"]]
    assert all(j == joints[0] for j in joints) and len(joints[0]) == 12
    assert all(d == doffed[0] for d in doffed)
    walking, trotting = written["motions"][0], written["motions"][1]
    # the shared captures' README: a walk at about 0.9 m/s with stops, a trot at 1.9 m/s
    assert walking["pattern"].startswith("lateral-sequence walk")
    assert 0.5 < walking["speed_m_s"] < 1.0 and 1.5 < trotting["speed_m_s"] < 2.3
    assert trotting["paws"]["LH"]["stance_duty_factor"] < 0.4
    assert walking["symmetry"]["vertical"]["pelvis"]["strides"] > 10
    for motion in written["motions"]:
        for joint, angle in motion["joint_angles"].items():
            if motion["paws"][angle["paw"]]["strides"]:
                assert 10 < angle["range_deg"] < 180, (motion["name"], joint)
            else:  # a paw whose strides were not found has no gait cycle
                assert angle["range_deg"] is None
    assert png_path.is_file() and pdf_path.stat().st_size > 20_000


def test_compare_and_render_preview_operators(scene, dogs, tmp_path):
    from gait_analogy_extension.scene.keys import INPUT_KEYS, RESULT_KEY

    b_prime = dogs["B'"]
    bpy.context.view_layer.objects.active = dogs["B"]
    with pytest.raises(RuntimeError, match="poll"):
        bpy.ops.gait.compare()  # B is not a synthesized B'
    with pytest.raises(RuntimeError, match="poll"):
        bpy.ops.gait.render_preview(filepath=str(tmp_path / "x.mp4"))  # no layout yet
    b_prime[RESULT_KEY] = "Lab : Lab HD :: GSD"
    for role, key in INPUT_KEYS.items():
        b_prime[key] = dogs[role].name
    bpy.context.view_layer.objects.active = b_prime
    assert bpy.ops.gait.compare(motion_paths=True) == {"FINISHED"}
    layout = bpy.data.collections[f"Gait Compare: {b_prime.name}"]
    paths = [o for o in layout.objects if o.type == "CURVE"]
    assert len(paths) == 16  # four paws of four dogs
    assert len([o for o in layout.objects if o.type == "MESH" and body.BODY_KEY in o]) == 4
    video = tmp_path / "preview.mp4"
    assert bpy.ops.gait.render_preview(filepath=str(video), size=(96, 54),
                                       frame_range=(3, 12)) == {"FINISHED"}
    clip = bpy.data.movieclips.load(str(video))
    assert clip.frame_duration == 10 and tuple(clip.size) == (192, 54)
    assert [s.name for s in bpy.data.scenes] == [scene.name]  # its scenes are gone again
    cameras = sorted(o.name for o in layout.objects if o.type == "CAMERA")
    assert cameras == ["Gait Compare side view", "Gait Compare top view"]


def test_keys_share_one_prefix_and_differ():
    from gait_analogy_extension.scene import keys

    names = [value for name, value in vars(keys).items() if name.endswith("_KEY")]
    names += list(keys.INPUT_KEYS.values())
    assert len(names) == 15 and len(set(names)) == len(names)
    assert all(name.startswith("gait_analogy_") for name in names)
    assert set(keys.OLD_NAMES) <= set(names)


def test_a_b_prime_saved_with_the_old_keys_still_compares(scene, dogs):
    """A B' made by an older version holds its keys under their former names: it still opens
    in Compare, its frame rate is still read and its kept footskate helpers are still found."""
    from gait_analogy_extension.scene import footskate, keys, preview_video

    def to_old_names(block):
        for key, old in keys.OLD_NAMES.items():
            if key in block:
                block[old] = block[key]
                del block[key]

    b_prime = dogs["B'"]
    scene.render.fps = 24
    b_prime[keys.FPS_KEY] = 50.0
    assert armature.frame_rate(b_prime) == 50.0
    b_prime[keys.RESULT_KEY] = "Lab : Lab HD :: GSD"
    for role, key in keys.INPUT_KEYS.items():
        b_prime[keys.OLD_NAMES[key]] = dogs[role].name
    bpy.context.view_layer.objects.active = b_prime
    assert bpy.ops.gait.clean_footskate(keep_helpers=True) == {"FINISHED"}
    helpers = [o for o in bpy.data.objects if keys.holds(o, keys.HELPER_KEY)]
    assert len(helpers) > 8
    for helper in helpers:
        to_old_names(helper)
    assert not [o for o in bpy.data.objects if keys.HELPER_KEY in o]
    to_old_names(b_prime)

    assert bpy.ops.gait.compare() == {"FINISHED"}
    layout = bpy.data.collections[f"Gait Compare: {b_prime.name}"]
    assert set(preview_video.layout_copies(layout)) == {"A", "A'", "B", "B'"}
    to_old_names(layout)
    for obj in layout.objects:
        to_old_names(obj)
    assert keys.find_layout(scene) == layout
    assert set(preview_video.layout_copies(layout)) == {"A", "A'", "B", "B'"}
    assert keys.read(b_prime, keys.PLANTS_KEY) is not None  # the cleanup's plants, old name

    footskate.remove_helpers(bpy.context, b_prime)
    assert not [o for o in bpy.data.objects if keys.holds(o, keys.HELPER_KEY)]
    assert not any(pb.constraints for pb in b_prime.pose.bones)
