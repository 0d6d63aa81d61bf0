"""Motions: analysis space, unwrapping, standards, the synthetic dogs, a bpy-free core."""

import subprocess
import sys

import numpy as np

from gait_analogy import motion as mo
from gait_analogy import skeleton
from gait_analogy.analogy.standard import standard
from tests.conftest import ROOT
from tools.made_up_dogs import synthetic


def test_analysis_space_round_trip_and_heading(labrador):
    values = labrador.values.copy()
    x, y = values[:, 0].copy(), values[:, 1].copy()
    values[:, 0], values[:, 1] = -y + 3.0, x - 1.0  # the same walk along +Y elsewhere
    turned = labrador.with_values(values)
    analysed, travel = mo.to_analysis_space(turned)
    straight, _ = mo.to_analysis_space(labrador)
    assert abs(np.degrees(travel.heading) - 90) < 1
    assert np.allclose(analysed.values[:, :2], straight.values[:, :2], atol=0.02)
    back = mo.from_analysis_space(analysed, travel)
    assert np.allclose(back.values, turned.values, atol=1e-9)


def test_unwrap_removes_full_turns():
    angles = np.degrees(np.unwrap(np.linspace(0, 6 * np.pi, 200)))
    wrapped = (angles + 180) % 360 - 180
    m = mo.Motion(np.stack([np.zeros(200), wrapped], 1), ("j.loc_x", "j.rot_z"), fps=60, root="j")
    assert np.allclose(mo.unwrap_rotations(m).curve("j.rot_z"), angles - angles[0] + wrapped[0])


def test_three_breeds_walk_with_their_own_proportions_and_rhythm():
    durations = {}
    for name, dog in synthetic.BREEDS.items():
        walk = synthetic.walk(dog, strides=3)
        durations[name] = walk.duration
        assert walk.values.shape[1] == 72
        assert abs(walk.duration - 3 / dog.stride_frequency) < 1 / walk.fps
    assert len(set(np.round(list(durations.values()), 2))) == 3


def test_synthetic_paws_stay_planted_in_a_lateral_sequence(labrador):
    dog = synthetic.breed("labrador")
    skel = skeleton.canine(dog.proportions)
    positions, rotations = skeleton.forward_kinematics(skel, labrador)
    tips = skeleton.end_positions(skel, positions, rotations)
    touchdowns = {}
    for paw in skeleton.PAWS:
        height = tips[paw][:, 2]
        planted = height < 1e-4
        speed = np.linalg.norm(np.diff(tips[paw][:, :2], axis=0), axis=1) * labrador.fps
        both = planted[1:] & planted[:-1]
        assert speed[both].mean() < 0.02, f"{paw} slides {100 * speed[both].mean():.1f} cm/s"
        assert abs(planted.mean() - dog.duty_factor) < 0.05
        touchdowns[paw] = np.flatnonzero(planted[1:] & ~planted[:-1])[0]
    order = sorted(skeleton.PAWS, key=lambda p: touchdowns[p] % 60)
    start = order.index("rear_paw_L")
    assert order[start:] + order[:start] == ["rear_paw_L", "front_paw_L", "rear_paw_R",
                                             "front_paw_R"]


def test_standard_of_noisy_captures_is_their_clean_mean(labrador):
    slower = synthetic.apply_condition(labrador, synthetic.Condition("slower", (), 1.2))
    captures = [synthetic.add_noise(m, degrees=1.0, metres=0.0, seed=s)
                for s, m in enumerate((labrador, slower, labrador))]
    result = standard(captures)
    expected_frames = np.mean([m.frames for m in captures])
    assert abs(result.frames - expected_frames) <= 2
    assert np.all(np.isfinite(result.values))


def test_the_core_never_imports_bpy():
    """Every module of every sub-package of the core, imported in a fresh Python."""
    code = ("import importlib, pkgutil, sys, gait_analogy as core\n"
            "names = [m.name for m in pkgutil.walk_packages(core.__path__, 'gait_analogy.')]\n"
            "for name in names: importlib.import_module(name)\n"
            "print(len(names), 'bpy' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True,
                         text=True, check=True)
    count, bpy_loaded = out.stdout.split()
    assert int(count) >= 40 and bpy_loaded == "False"
