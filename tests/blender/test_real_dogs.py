"""The gait analysis and the footskate cleanup on the shared real dog captures (uncut sessions of
a real dog, centimetres, a rig with its own names, head and tail hanging low).

They fail, never skip, when ``../shared/dog-captures`` is missing. Figures are printed (-s).
"""

import bpy
import numpy as np
import pytest
from gait_analogy_extension.gait_analogy.gait import footfall_patterns, footfalls
from gait_analogy_extension.gait_analogy.gait.paws import PAW_LABELS
from gait_analogy_extension.scene import footskate, gaits

from tests.blender.real_dogs import FEET, GAITS, capture, import_centimetre_bvh, low_sliding


def bones_of(gait):
    return {label: gait.names[gait.paws[label]].removesuffix(".tail") for label in PAW_LABELS}


@pytest.mark.parametrize("stem", sorted(GAITS))
def test_the_paws_are_the_four_feet_and_the_gait_is_named(scene, stem):
    gait = gaits.analyse(import_centimetre_bvh(capture(stem)))
    print(f"\n{stem}: {gait.pattern.describe()}; {gait.why}")
    assert bones_of(gait) == FEET
    assert {gait.names[j] for j in gait.landmarks.values()} == {"Hips", "Spine1", "Head.tail"}
    assert gait.pattern.gait == GAITS[stem]
    if GAITS[stem] == "walk":
        assert gait.pattern.name == "lateral-sequence walk"
        assert min(gait.pattern.duty_factors.values()) > 0.45


def test_a_walk_with_one_limb_moved_early_is_still_a_walk(scene):
    """The right hind of a real walk lands a fifth of a stride early: a lame walk, not a
    gallop, and analogous to the sound one."""
    gait = gaits.analyse(import_centimetre_bvh(capture("D1_008_KAN01_001")))
    early = round(0.2 * gait.pattern.stride_period * gait.footfalls.fps)
    tips = gait.tips.copy()
    tips[:-early, 2] = tips[early:, 2]  # the right hind's path, `early` frames sooner
    start, stop = gait.used
    lame = footfall_patterns.footfall_pattern(
        footfalls.find_footfalls(tips[: stop - early], gait.footfalls.fps),
        [(start, stop - early)])
    print(f"\nsound: {gait.pattern.describe()}\nlame: {lame.describe()}")
    assert lame.gait == "walk"
    assert footfall_patterns.circular(lame.lags["RH"] - gait.pattern.lags["RH"] + 0.2) < 0.05
    footfall_patterns.check_compatible(gait.pattern, lame, "A", "A'")


@pytest.mark.parametrize("stem", sorted(GAITS))
def test_the_cleanup_takes_out_most_of_the_sliding_and_keeps_knees_and_elbows_smooth(
        scene, stem):
    """Sliding by a measure the contact detector plays no part in: each paw tip's mean
    horizontal speed over the runs of frames within the lowest 10 % of its height range, over
    the whole session (the two long ones with their stops, turns and paws swept along the
    floor). Each knee and each elbow (the elbow below the rig's shoulder bone) steps by no more
    than it did before the cleanup, with 2 degrees a frame to spare: no pop of a leg."""
    obj = import_centimetre_bvh(capture(stem))
    bones = list(bones_of(gaits.analyse(obj)).values())
    before = low_sliding(obj, bones)
    result = footskate.clean_footskate(bpy.context, obj)
    after = low_sliding(obj, bones)
    steps = ", ".join(f"{paw} {result.steps_before[paw]:.1f} -> {result.steps_after[paw]:.1f}"
                      for paw in bones)
    print(f"\n{stem}: {result.summary()}; lowest 10 %: {100 * before:.1f} -> "
          f"{100 * after:.1f} cm/s; largest knee/elbow steps (deg/frame) {steps}")
    assert set(result.chains) == set(FEET.values())
    assert after <= 0.2 * before
    assert result.lowered < 0.03
    assert np.isfinite(list(result.sliding_after.values())).all()
    assert set(result.steps_after) == set(bones)
    for paw in bones:
        assert result.steps_after[paw] <= result.steps_before[paw] + 2.0, paw
