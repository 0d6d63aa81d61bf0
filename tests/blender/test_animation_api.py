"""scene.animation on the Blender it runs in: 4.2's Action.fcurves or 4.4+ slots/channelbags."""

import bpy
import numpy as np
import pytest
from gait_analogy_extension.scene import animation


@pytest.fixture
def dog(scene):
    obj = bpy.data.objects.new("Dog", None)
    scene.collection.objects.link(obj)
    return obj


def test_written_curve_plays_back_and_keeps_gaps(dog):
    action = animation.new_action(dog, "Walk")
    frames = np.arange(1.0, 21.0)
    values = 0.1 * np.sin(frames / 3.0)  # metres
    values[[4, 5]] = np.nan  # a marker gap of two frames
    fcurve = animation.write_curve(action, dog, "location", 2, frames, values, group="Dog")

    assert dog.animation_data.action == action
    assert len(fcurve.keyframe_points) == 18
    assert fcurve.group.name == "Dog"
    keyed = np.delete(frames, [4, 5])
    np.testing.assert_allclose(
        animation.sample_curve(fcurve, keyed), np.delete(values, [4, 5]), atol=1e-6
    )
    bpy.context.scene.frame_set(10)
    assert dog.location.z == pytest.approx(values[9], abs=1e-6)
    # Linear interpolation across the gap, not a drop to zero.
    between = animation.sample_curve(fcurve, np.array([5.5]))[0]
    assert between == pytest.approx((values[3] + values[6]) / 2, abs=1e-6)


def test_rewriting_a_curve_replaces_its_keys(dog):
    action = animation.new_action(dog, "Walk")
    frames = np.arange(1.0, 11.0)
    animation.write_curve(action, dog, "location", 0, frames, np.ones(10), group="Dog")
    fcurve = animation.write_curve(
        action, dog, "location", 0, frames[:5], np.full(5, 2.0), group="Hips"
    )

    curves = list(animation.fcurves(action, dog))
    assert len(curves) == 1
    assert len(fcurve.keyframe_points) == 5
    assert fcurve.group.name == "Hips"
    np.testing.assert_allclose(animation.sample_curve(curves[0], frames[:5]), 2.0)


@pytest.mark.parametrize("interpolation", ["LINEAR", "CONSTANT"])
def test_handles_of_keys_in_order_sit_on_the_keys(dog, interpolation):
    # the Graph Editor frames a curve by its keys and handles: a handle left at (0, 0) would
    # stretch the view of a marker 3 m away at frame 2,000 down to frame 0 and 0 m
    action = animation.new_action(dog, "Walk")
    frames = np.arange(2000.0, 2010.0)
    values = 3.0 + 0.01 * np.arange(10)  # metres
    fcurve = animation.write_curve(action, dog, "location", 0, frames, values,
                                   interpolation=interpolation)
    co, left, right = (np.empty(20) for _ in range(3))
    for name, array in (("co", co), ("handle_left", left), ("handle_right", right)):
        fcurve.keyframe_points.foreach_get(name, array)
    np.testing.assert_allclose(co.reshape(-1, 2), np.column_stack([frames, values]), atol=1e-6)
    np.testing.assert_array_equal(left, co)
    np.testing.assert_array_equal(right, co)
    assert {k.interpolation for k in fcurve.keyframe_points} == {interpolation}


def test_sampled_points_play_back_at_whole_frames(dog):
    action = animation.new_action(dog, "Walk")
    frames = np.arange(40.0, 240.0)
    values = np.column_stack([0.5 * np.sin(frames / 9.0), np.cos(frames / 7.0),
                              0.3 + 0.01 * frames]).astype(np.float32)  # metres
    curves = animation.write_samples(action, dog, "location", 40, values, group="Dog")

    assert [(c.data_path, c.array_index) for c in animation.fcurves(action, dog)] == [
        ("location", 0), ("location", 1), ("location", 2)]
    assert {c.group.name for c in curves} == {"Dog"}
    for fcurve in curves:
        assert len(fcurve.keyframe_points) == 0 and len(fcurve.sampled_points) == 200
        assert tuple(fcurve.range()) == (40.0, 239.0)
    bpy.context.scene.frame_set(123)
    np.testing.assert_allclose(tuple(dog.location), values[123 - 40], atol=1e-6)
    # written again, shorter: the curves are replaced, not added to
    again = animation.write_samples(action, dog, "location", 10, values[:5], group="Dog")
    assert len(list(animation.fcurves(action, dog))) == 3
    assert [len(c.sampled_points) for c in again] == [5, 5, 5]
