"""The stride phase of the stretch an analogy uses, on an uncut session of the shared real dog
(D1_047z, 2,751 frames: a slow walk that speeds up, slows down and turns every few strides,
whose paws' stride counts slip by whole strides where a touchdown is missed or the dog
stands). B' carries A''s rhythm at B's phase of the stride, so a phase off on B's stretch is
B''s timing off."""

import numpy as np
from gait_analogy_extension.gait_analogy.gait import footfall_patterns
from gait_analogy_extension.gait_analogy.gait.paws import parse_paws
from gait_analogy_extension.scene import synthesis

from tests.blender.real_dogs import FEET, capture, import_centimetre_bvh
from tools import bvh_arrays as ba
from tools import conditions as co

TARGET = "D1_047z_KAN01_005"


def test_the_phase_of_bs_stretch_counts_from_its_own_left_hind_touchdowns(scene):
    """Each paw's lead on the left hind paw taken over the whole session put the phase of
    B's steady stretch (frames 140-272) 0.48 of a stride off the left hind touchdowns it
    counts from, and its course 0.052 of a stride RMS off the stride phase of the paw's
    forward-most reach (``tools/conditions.py``'s, measured independently); B''s timing was
    up to 2.9 frames off the condition's time map there. Taken over the stretch, each paw
    weighed by how steadily it keeps its stride: on the touchdowns within 0.05, its course
    0.011 RMS off the reach's (B''s timing up to 1.0 frames off)."""
    path = capture(TARGET)
    target = synthesis._Input(import_centimetre_bvh(path), (0, 0),
                              parse_paws(",".join(f"{k}={v}" for k, v in FEET.items())))
    start, stop = target.used
    assert stop - start < 200, target.used_note()  # a steady stretch, not the session
    phase = target.used_phase()
    touchdowns = target.gait.footfalls.touchdowns("LH")
    inside = touchdowns[(touchdowns >= start) & (touchdowns < stop)] - start
    assert inside.size >= 2
    off = footfall_patterns.circular(phase[inside])
    assert off.max() < 0.05, off
    reach = co.Capture(ba.read(path), co.BVH_DOG_PAWS).phase["LH"][start:stop]
    lead = np.angle(np.mean(np.exp(2j * np.pi * (phase - reach)))) / (2 * np.pi)
    course = np.angle(np.exp(2j * np.pi * (phase - reach - lead))) / (2 * np.pi)
    assert np.sqrt(np.mean(course ** 2)) < 0.02, np.sqrt(np.mean(course ** 2))
