"""A' cut from an uncut session at the strides of A's cut, whatever frames the user chooses:
the shared real dog's slow walk session (4,336 frames, turns and stops) and the same session
with a one-limb lameness (``tools/conditions.py``: slower, the lame paw's footfall early),
whose time map says which frames of A' show A's cut."""

import re

import bpy
import numpy as np
import pytest
from gait_analogy_extension.gait_analogy.analogy.fit import Weights
from gait_analogy_extension.scene import synthesis

from tests.blender.real_dogs import FEET, capture, import_centimetre_bvh
from tools import bvh_arrays as ba
from tools import conditions as co

PAWS = ",".join(f"{label}={bone}" for label, bone in FEET.items())
TARGET = "D1_047z_KAN01_005"  # another walking session of the dog, 2,751 frames


@pytest.fixture(scope="module")
def session(tmp_path_factory):
    """(healthy path, affected path, the affected session's time map)."""
    folder = tmp_path_factory.mktemp("session")
    healthy = ba.read(capture("D1_053_KAN01_001"))
    affected, times = co.apply_timed(healthy, co.CONDITIONS["hind_lameness_LH"],
                                     co.BVH_DOG_PAWS)
    return ba.write(healthy, folder / "A.bvh"), ba.write(affected, folder / "A2.bvh"), times


def cut(notes, name):
    """The (first, last) frames (fractional) of the last cut of ``name`` the notes give."""
    found = [re.match(rf"{re.escape(name)}: frames ([\d.]+)-([\d.]+)", n) for n in notes]
    first, last = [m for m in found if m][-1].groups()
    return float(first), float(last)


@pytest.mark.parametrize("chosen", [
    {"target": (141, 273)},  # B's frames chosen: A' was cut 360 frames from A's
    {},
    {"healthy": (756, 900)},
    {"healthy": (756, 900), "target": (141, 273)},
], ids=["B chosen", "all found", "A chosen", "A and B chosen"])
def test_the_affected_session_is_cut_at_the_strides_of_the_healthy_cut(scene, session, chosen):
    healthy, affected, times = session
    for path in (healthy, affected, capture(TARGET)):
        import_centimetre_bvh(path)
    notes = []
    (b_prime,) = synthesis.synthesize(
        bpy.context, {"healthy": ["A"], "affected": ["A2"], "target": [TARGET]},
        ranges={role: chosen.get(role, (0, 0)) for role in synthesis.ROLES},
        standards={"healthy": False, "affected": False}, weights=Weights(), paws=PAWS,
        report=notes.append)
    ends = np.array(chosen.get("healthy") or cut(notes, "A"))
    shown = np.interp(ends - 1, times, np.arange(len(times))) + 1  # A' frames showing them
    found = np.array(cut(notes, "A2"))
    assert np.all(np.abs(found - shown) <= 1.5), (
        f"A' frames {found}, where A's frames {ends} are A' frames {shown}", notes)
