"""gait.import_c3d with the bpy module, on real corpus files and on files written here."""

from pathlib import Path

import bpy
import numpy as np
import pytest
from gait_analogy_extension.gait_analogy.capture import c3d_file
from gait_analogy_extension.operators import import_c3d
from gait_analogy_extension.scene import animation, keys

from tests.conftest import SHARED

ROOT = Path(__file__).resolve().parents[2]
CORPUS = SHARED / "c3d-corpus"
needs_corpus = pytest.mark.shared_data("c3d-corpus")


def curves(obj):
    action = obj.animation_data.action
    return {(f.data_path, f.array_index): f for f in animation.fcurves(action, obj)}


def key_frames(fcurve):
    co = np.empty(2 * len(fcurve.keyframe_points))
    fcurve.keyframe_points.foreach_get("co", co)
    return co.reshape(-1, 2)


@needs_corpus
def test_eb015pi_markers_as_empties_with_gaps(scene):
    path = CORPUS / "c3d-org" / "Eb015pi.c3d"
    capture = c3d_file.read_c3d(path)
    assert bpy.ops.gait.import_c3d(filepath=str(path), frame_rate="SET",
                                   keys="CAPTURE") == {"FINISHED"}
    assert scene.render.fps == 50 and scene.render.fps_base == 1.0
    collection = bpy.data.collections["Eb015pi"]
    assert [o.name for o in collection.objects] == list(capture.labels)
    assert all(o.type == "EMPTY" for o in collection.objects)
    if bpy.app.version >= (4, 4, 0):  # one action, a slot per empty
        assert len(bpy.data.actions) == 1 and len(bpy.data.actions[0].slots) == 26
    gapped = 0
    for index, obj in enumerate(collection.objects):
        seen = capture.valid[:, index]
        fcurves = curves(obj)
        keys = key_frames(fcurves[("location", 2)])
        assert len(keys) == seen.sum()  # one key per seen frame, none at a gap
        np.testing.assert_allclose(keys[:, 0], 1 + np.flatnonzero(seen))
        np.testing.assert_allclose(keys[:, 1], capture.positions[seen, index, 2], atol=1e-6)
        # linear between neighbouring keys (the midpoint of a gap's two ends is elsewhere)
        middle = animation.sample_curve(fcurves[("location", 2)], keys[:-1, 0] + 0.5)
        halves = (keys[:-1, 1] + keys[1:, 1]) / 2
        next_frame = np.diff(keys[:, 0]) == 1
        np.testing.assert_allclose(middle[next_frame], halves[next_frame], atol=1e-6)
        if not seen.all():
            gapped += 1
            hide = fcurves[("hide_viewport", 0)]
            assert {k.interpolation for k in hide.keyframe_points} == {"CONSTANT"}
            gap = 1 + int(np.flatnonzero(~seen)[0])
            back = 1 + int(np.flatnonzero(seen)[0])
            assert hide.evaluate(gap) == 1.0 and hide.evaluate(back) == 0.0
            scene.frame_set(gap)
            assert obj.hide_viewport and obj.hide_render
            scene.frame_set(back)
            assert not obj.hide_viewport
    assert gapped == 10
    assert (scene.frame_start, scene.frame_end) == (1, 450)
    assert [(m.name, m.frame) for m in scene.timeline_markers][:3] == [
        ("RIC", 137), ("RHS", 271), ("RTO", 367)]  # 1 + seconds * 50


@needs_corpus
def test_keep_scene_rate_places_keys_at_capture_times(scene):
    scene.render.fps = 24
    bpy.ops.gait.import_c3d(filepath=str(CORPUS / "c3d-org" / "Eb015pr.c3d"), keys="CAPTURE")
    assert scene.render.fps == 24
    keys = key_frames(curves(bpy.data.objects["RFT1"])[("location", 0)])
    np.testing.assert_allclose(keys[:, 0], 1 + np.arange(450) * 24 / 50)
    assert (scene.frame_start, scene.frame_end) == (1, 217)
    assert scene.timeline_markers["RIC"].frame == round(1 + 2.72 * 24)


@needs_corpus
def test_y_up_file_and_scale(scene):
    path = CORPUS / "ezc3d-testfiles" / "BTS.c3d"
    capture = c3d_file.read_c3d(path)
    bpy.ops.gait.import_c3d(filepath=str(path), frame_rate="SET", scale=10.0, keys="CAPTURE")
    index = int(np.argmax(capture.valid.sum(axis=0)))  # the marker seen most
    seen = capture.valid[:, index]
    fcurves = curves(bpy.data.objects[capture.labels[index]])
    z = key_frames(fcurves[("location", 2)])[:, 1]
    y = key_frames(fcurves[("location", 1)])[:, 1]
    np.testing.assert_allclose(z, 10 * capture.positions[seen, index, 1], atol=1e-5)  # Y up
    np.testing.assert_allclose(y, -10 * capture.positions[seen, index, 2], atol=1e-5)
    assert "r should" in bpy.data.objects


@needs_corpus
def test_vicon_labels_and_subjects(scene):
    bpy.ops.gait.import_c3d(filepath=str(CORPUS / "ezc3d-testfiles" / "Vicon.c3d"))
    collection = bpy.data.collections["Vicon"]
    assert len(collection.objects) == 51
    assert collection.objects["ASISr"][keys.LABEL_KEY] == "Daphnee:ASISr"


@needs_corpus
def test_capture_frame_numbers_or_scene_start(scene):
    path = str(CORPUS / "ezc3d-testfiles" / "FP_Type3.c3d")
    bpy.ops.gait.import_c3d(filepath=path, frame_rate="SET", keys="CAPTURE")
    keys = key_frames(curves(bpy.data.objects["LPSIS"])[("location", 0)])
    assert list(keys[:, 0]) == [1166.0, 1167.0] and scene.frame_start == 1166
    bpy.ops.gait.import_c3d(filepath=path, frame_rate="SET", frame_start="SCENE", keys="CAPTURE")
    keys = key_frames(curves(bpy.data.objects["LPSIS.001"])[("location", 0)])
    assert list(keys[:, 0]) == [1166.0, 1167.0]  # the scene now starts at 1166
    scene.frame_start = 10
    bpy.ops.gait.import_c3d(filepath=path, frame_rate="SET", frame_start="SCENE", keys="CAPTURE")
    keys = key_frames(curves(bpy.data.objects["LPSIS.002"])[("location", 0)])
    assert list(keys[:, 0]) == [10.0, 11.0]


@needs_corpus
def test_markers_never_seen_are_hidden_empties_without_keys(scene):
    bpy.ops.gait.import_c3d(filepath=str(CORPUS / "c3d-org" / "basketball.c3d"))
    objects = bpy.data.collections["basketball"].objects
    assert len(objects) == 22 and all(o.hide_viewport and o.animation_data is None
                                      for o in objects)
    assert len(bpy.data.actions) == 0


@needs_corpus
def test_a_bad_file_is_an_error_and_changes_nothing(scene):
    path = CORPUS / "c3d-org" / "bad_parameter_section.c3d"
    with pytest.raises(RuntimeError, match="bad_parameter_section.c3d: not a readable C3D"):
        bpy.ops.gait.import_c3d(filepath=str(path))
    assert len(bpy.data.collections) == 0 and len(bpy.data.objects) == 0


@needs_corpus
def test_dropped_files_import_even_if_one_of_them_is_bad(scene):
    good, bad = CORPUS / "c3d-org" / "Eb015pi.c3d", CORPUS / "c3d-org" / "bad_parameter_section.c3d"
    assert bpy.ops.gait.import_c3d(directory=str(good.parent), files=[
        {"name": bad.name}, {"name": good.name}]) == {"FINISHED"}
    assert [c.name for c in bpy.data.collections] == ["Eb015pi"]


def test_events_become_timeline_markers(scene, tmp_path):
    path = tmp_path / "trot.c3d"
    positions = np.random.default_rng(1).uniform(0, 1, (200, 2, 3))
    events = [c3d_file.Event("Foot Strike", "Left", 0.5), c3d_file.Event("Foot Off", "Right", 1.25)]
    c3d_file.write_c3d(path, ["A", "B"], positions, 100.0, events=events)
    scene.render.fps = 25
    bpy.ops.gait.import_c3d(filepath=str(path))
    markers = scene.timeline_markers
    assert [(m.name, m.frame) for m in markers] == [("Left Foot Strike", 14),
                                                     ("Right Foot Off", 32)]


def test_several_files_at_once_and_undo(scene, tmp_path):
    for name in ("one", "two"):
        c3d_file.write_c3d(tmp_path / f"{name}.c3d", ["A", "B", "C"], np.zeros((10, 3, 3)), 100.0)
    bpy.ops.ed.undo_push(message="before import")
    bpy.ops.gait.import_c3d(directory=str(tmp_path), files=[{"name": "one.c3d"},
                                                             {"name": "two.c3d"}])
    assert sorted(c.name for c in bpy.data.collections) == ["one", "two"]
    assert len(bpy.data.objects) == 6
    assert "UNDO" in bpy.types.GAIT_OT_import_c3d.bl_options
    bpy.ops.ed.undo_push(message="import")  # what the window manager does after an UNDO operator
    bpy.ops.ed.undo()
    assert len(bpy.data.collections) == 0 and len(bpy.data.objects) == 0


def test_menu_entry_and_file_handler(scene):
    handler = bpy.types.FileHandler.bl_rna_get_subclass_py("GAIT_FH_import_c3d")
    assert handler.bl_import_operator == "gait.import_c3d"
    assert handler.bl_file_extensions == ".c3d"
    draw_functions = bpy.types.TOPBAR_MT_file_import._dyn_ui_initialize()
    assert import_c3d.menu_import in draw_functions


def gapped_capture(path):
    """Two markers at 200 Hz for 2 s; B is not seen from 0.5 s to 0.895 s (capture frames 100
    to 179, 0-based). Returns the positions written (frames, 2, 3) in metres."""
    t = np.arange(400) / 200.0
    positions = np.stack([np.stack([t, np.sin(3 * t), 0.2 + 0.1 * np.cos(5 * t)], axis=1),
                          np.stack([1 - t, np.cos(2 * t), 0.4 + t ** 2], axis=1)], axis=1)
    positions[100:180, 1] = np.nan
    c3d_file.write_c3d(path, ["A", "B"], positions, 200.0)
    return positions


def sample_frames(fcurve):
    co = np.empty(2 * len(fcurve.sampled_points))
    fcurve.sampled_points.foreach_get("co", co)
    return co.reshape(-1, 2)


def test_keys_at_scene_frames_only_are_the_capture_interpolated_there(scene, tmp_path):
    path = tmp_path / "walk.c3d"
    positions = gapped_capture(path)
    scene.render.fps = 24
    bpy.ops.gait.import_c3d(filepath=str(path), keys="SCENE")
    capture_frames = 1 + np.arange(400) * 24 / 200  # scene frame of each capture frame
    for index, name in enumerate("AB"):
        fcurves = curves(bpy.data.objects[name])
        for axis in range(3):
            keys = key_frames(fcurves[("location", axis)])
            seen = np.isfinite(positions[:, index, axis])
            expected = np.interp(keys[:, 0], capture_frames[seen], positions[seen, index, axis])
            np.testing.assert_allclose(keys[:, 1], expected, atol=1e-6)  # metres
        if name == "A":  # every whole frame from 1 to 48 (capture frame 399 is at 48.88)
            assert list(keys[:, 0]) == list(range(1, 49))
        else:  # none next to the gap: scene frames 13.0 to 22.5 lie between its ends
            assert list(keys[:, 0]) == list(range(1, 13)) + list(range(23, 49))
            hide = fcurves[("hide_viewport", 0)]
            assert hide.evaluate(12.9) == 0.0 and hide.evaluate(13) == 1.0
            assert hide.evaluate(22.5) == 1.0 and hide.evaluate(22.6) == 0.0


def test_sampled_points_instead_of_keys(scene, tmp_path):
    path = tmp_path / "walk.c3d"
    positions = gapped_capture(path)
    scene.render.fps = 24
    bpy.ops.gait.import_c3d(filepath=str(path), keys="SAMPLES")
    capture_frames = 1 + np.arange(400) * 24 / 200
    for index, name in enumerate("AB"):
        fcurves = curves(bpy.data.objects[name])
        for axis in range(3):
            fcurve = fcurves[("location", axis)]
            assert len(fcurve.keyframe_points) == 0
            samples = sample_frames(fcurve)
            assert list(samples[:, 0]) == list(range(1, 49))
            seen = np.isfinite(positions[:, index, axis])
            # where seen, the capture interpolated at each whole frame; across the gap, a line
            # between the values at the gap's ends (frames 12 and 23)
            at_frames = np.interp(samples[:, 0], capture_frames[seen],
                                  positions[seen, index, axis])
            ends = np.array([12.0, 23.0])
            across = np.interp(samples[:, 0], ends, np.interp(ends, samples[:, 0], at_frames))
            in_gap = (samples[:, 0] > 12) & (samples[:, 0] < 23) if name == "B" else False
            np.testing.assert_allclose(samples[:, 1], np.where(in_gap, across, at_frames),
                                       atol=1e-6)
            assert fcurve.evaluate(30.0) == pytest.approx(samples[29, 1])
    assert ("hide_viewport", 0) in curves(bpy.data.objects["B"])


def test_sampled_points_at_the_capture_rate_are_the_capture(scene, tmp_path):
    path = tmp_path / "walk.c3d"
    gapped_capture(path)
    capture = c3d_file.read_c3d(path)
    bpy.ops.gait.import_c3d(filepath=str(path), keys="SAMPLES", frame_rate="SET")
    samples = sample_frames(curves(bpy.data.objects["A"])[("location", 1)])
    assert list(samples[:, 0]) == list(range(1, 401))
    assert np.array_equal(samples[:, 1], capture.positions[:, 0, 1])  # float32, unchanged


@needs_corpus
def test_sampled_points_are_the_default(scene):
    path = CORPUS / "c3d-org" / "Eb015pi.c3d"
    capture = c3d_file.read_c3d(path)
    bpy.ops.gait.import_c3d(filepath=str(path), frame_rate="SET")
    index = int(np.argmax(capture.valid.sum(axis=0)))  # the marker seen most
    seen = capture.valid[:, index]
    fcurve = curves(bpy.data.objects[capture.labels[index]])[("location", 0)]
    assert len(fcurve.keyframe_points) == 0
    samples = sample_frames(fcurve)
    first, last = np.flatnonzero(seen)[[0, -1]]
    assert list(samples[:, 0]) == list(range(first + 1, last + 2))  # first to last sight
    np.testing.assert_array_equal(samples[seen[first:last + 1], 1],
                                  capture.positions[seen, index, 0])
