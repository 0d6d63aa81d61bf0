"""The made-up captures' soft-tissue movement (``soft_tissue.skin_movement``): its size and
frequency content as its docstring gives them, on the made-up Labrador walking five strides of
1.00 s at 100 Hz with 1 cm of movement on bony landmarks and 2 cm on muscle bellies."""

import numpy as np
import pytest

from gait_analogy import skeleton as sk
from gait_analogy.capture import protocol as mk
from tools.made_up_dogs import soft_tissue as st
from tools.made_up_dogs import synthetic as sy
from tools.made_up_dogs import synthetic_markers as sm

FPS, STRIDES = 100.0, 5
LABELS = mk.marker_names()
LOOSE = np.array([label.split("_")[-1] in sm._SOFT for label in LABELS])


def movement(seed, dog_name="labrador", breed_of_motion="labrador"):
    dog, walker = sy.breed(dog_name), sy.breed(breed_of_motion)
    motion = sy.walk(walker, strides=STRIDES, fps=FPS)
    skeleton = sk.canine(walker.proportions)
    layout = mk.skin_layout(walker.proportions, sm.measurements_of(walker))
    return st.skin_movement(skeleton, motion, layout, LABELS, 0.010, loose=sm._SOFT,
                            standing=sm.standing_posture(walker, FPS),
                            subject=sm.subject_of(dog), seed=seed), motion


def stride_share(part):
    """Share of the power of (frames, markers, 3) about its mean at the stride's harmonics
    (every fifth bin of five 1.00 s strides), and the share below 5 Hz."""
    flat = part.reshape(part.shape[0], -1)
    power = np.abs(np.fft.rfft(flat - flat.mean(axis=0), axis=0)) ** 2
    total = power[1:].sum()
    return power[STRIDES::STRIDES].sum() / total, power[1:5 * STRIDES + 1].sum() / total


def test_markers_move_about_one_centimetre_on_bone_and_two_on_muscle():
    parts, _ = movement(0)
    peak_mm = 1000 * np.linalg.norm(parts.total(), axis=2).max(axis=0)
    assert 7.0 < np.median(peak_mm[~LOOSE]) < 12.0, np.median(peak_mm[~LOOSE])
    assert 14.0 < np.median(peak_mm[LOOSE]) < 24.0, np.median(peak_mm[LOOSE])
    assert peak_mm[~LOOSE].max() < 20.0 and peak_mm[LOOSE].max() < 35.0


def test_the_driven_part_repeats_in_every_stride_and_the_free_part_does_not():
    parts, _ = movement(0)
    driven_harmonics, driven_low = stride_share(parts.driven)
    free_harmonics, free_low = stride_share(parts.free)
    assert driven_harmonics > 0.95, driven_harmonics
    # broadband 0.3 to 4 Hz: the harmonics hold about their share of the band's bins (4 of 19)
    assert free_harmonics < 0.3, free_harmonics
    assert driven_low > 0.95 and free_low > 0.95  # the bones' own band, under 5 Hz


def test_two_captures_of_one_dog_differ_by_a_few_millimetres_that_repeat_in_no_stride():
    first, _ = movement(0)
    again, _ = movement(1)
    np.testing.assert_array_equal(first.driven, again.driven)  # the dog's own pattern
    difference = again.total() - first.total()
    replaced_mm = 1000 * np.sqrt(np.mean(np.sum(difference.mean(axis=0) ** 2, axis=-1)))
    assert 2.0 < replaced_mm < 6.0, replaced_mm  # re-placement: a few millimetres
    harmonics, _ = stride_share(difference)
    assert harmonics < 0.3, harmonics
    other_dog, _ = movement(0, dog_name="german_shepherd")
    correlation = np.corrcoef(first.driven.ravel(), other_dog.driven.ravel())[0, 1]
    assert abs(correlation) < 0.3, correlation  # another dog, another pattern


def test_each_footfall_rings_the_markers_of_its_limb_for_a_few_tens_of_milliseconds():
    parts, motion = movement(0)
    thigh = LABELS.index("L_LEPIF")
    ring = np.linalg.norm(parts.jolts[:, thigh], axis=1)
    down = st._touchdowns(sk.canine(sy.breed("labrador").proportions), motion)
    touchdowns = down[sk.canine().index("rear_paw_L")]
    assert np.all(np.diff(touchdowns) == FPS), touchdowns  # one a stride of 1.00 s
    after = np.zeros(motion.frames, dtype=bool)
    for frame in touchdowns:
        after[frame:frame + int(0.15 * FPS)] = True
    assert np.sum(ring[after] ** 2) > 0.99 * np.sum(ring**2)
    assert 1000 * ring.max() == pytest.approx(st.JOLT * 10.0 * 1.4, rel=0.5)
    assert np.all(parts.jolts[:, LABELS.index("EOP")] == 0)  # the head rings with no paw
