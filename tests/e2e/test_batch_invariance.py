"""batch.py synthesize --no-cleanup: B' does not depend on how the captures were written.

The same three captures walked in other directions and places of the room, written in mm,
cm, m or inches, over another rest pose or Euler order, must give the same B' (its joint
positions, brought back to B's room and axes); B = A gives A', A' = A gives B.
"""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tests.conftest import shared_path
from tests.e2e.conftest import SAMPLES, batch_runner
from tools import bvh_arrays as ba

CASE = ("labrador_healthy", "labrador_hip_dysplasia", "german_shepherd_healthy")
Z_TO_Y_UP = np.array([[1.0, 0, 0], [0, 0, 1], [0, -1, 0]])


def synthesize(run_batch, folder, inputs, *extra):
    """Write the three input Bvh, run batch.py, return (B' as Bvh, stdout)."""
    folder.mkdir(parents=True, exist_ok=True)
    paths = [ba.write(bvh, folder / f"{role}.bvh") for bvh, role in
             zip(inputs, ("A", "A2", "B"), strict=True)]
    out = folder / "b_prime.bvh"
    done = run_batch("synthesize", "--no-cleanup", "--healthy", paths[0], "--affected",
                     paths[1], "--target", paths[2], "--export-bvh", out, *extra)
    assert done.returncode == 0, done.stderr
    return ba.read(out), done.stdout


def positions_m(bvh):
    """Joint positions (frames, joints, 3) of a B' file (metres, Y-up), by joint name order."""
    order = np.argsort(bvh.joints)
    return ba.world(bvh)[0][:, order]


@pytest.fixture(scope="module")
def inputs():
    return tuple(ba.read(SAMPLES / f"{name}.bvh") for name in CASE)


@pytest.fixture(scope="module")
def base(inputs, tmp_path_factory):
    result, _ = synthesize(batch_runner, tmp_path_factory.mktemp("base"), inputs)
    return positions_m(result)


def max_mm(a, b):
    assert a.shape == b.shape, f"B' has {a.shape[0]} frames instead of {b.shape[0]}"
    return 1000 * float(np.abs(a - b).max())


@pytest.mark.parametrize("headings", [(37.0, 110.0, -60.0), (-60.0, 37.0, 110.0)])
def test_headings_and_places_of_the_room_give_the_same_b_prime(run_batch, tmp_path, inputs,
                                                                base, headings):
    shifts = ([2.0, 0.0, -3.5], [-1.2, 0.0, 0.7], [4.1, 0.0, 2.2])  # metres, Y up
    moved = [ba.translated(ba.turned(bvh, angle), shift)
             for bvh, angle, shift in zip(inputs, headings, shifts, strict=True)]
    result, _ = synthesize(run_batch, tmp_path, moved)
    back = ba.turned(ba.translated(result, -np.array(shifts[2])), -headings[2])
    assert max_mm(positions_m(back), base) < 0.1


@pytest.mark.parametrize(("unit", "per_metre", "told"), [
    ("mm", 1000.0, False), ("cm", 100.0, False), ("m", 1.0, True), ("in", 1 / 0.0254, True),
])
def test_captures_in_any_unit_give_the_same_b_prime_in_metres(run_batch, tmp_path, inputs,
                                                               base, unit, per_metre, told):
    scaled = [ba.scaled(bvh, per_metre) for bvh in inputs]
    extra = ("--bvh-unit", unit) if told else ()
    result, stdout = synthesize(run_batch, tmp_path, scaled, *extra)
    assert max_mm(positions_m(result), base) < 0.1
    if unit in ("mm", "cm"):
        names = {"mm": "millimetres", "cm": "centimetres"}
        assert f"read in {names[unit]}" in stdout, stdout


def test_another_rest_pose_and_euler_order_give_the_same_b_prime(run_batch, tmp_path, inputs,
                                                                  base):
    """Each joint's rest frame turned by up to 90 degrees (bones no longer along the limbs),
    channels written X Y Z instead of the files' own order."""
    turns = Rotation.random(len(inputs[0].joints), random_state=11)
    changes = [Rotation.from_rotvec(t.as_rotvec() * 0.5) for t in turns]
    rewritten = [ba.reordered(ba.rest_changed(bvh, changes), "XYZ") for bvh in inputs]
    result, _ = synthesize(run_batch, tmp_path, rewritten)
    assert max_mm(positions_m(result), base) < 1.0


def noise_free(breed, condition):
    """A made-up dog without capture noise, as a Y-up BVH in metres."""
    from gait_analogy import skeleton
    from tools.made_up_dogs import synthetic

    dog = synthetic.breed(breed)
    motion = synthetic.walk(dog, strides=3)
    if condition:
        motion = synthetic.apply_condition(motion, synthetic.condition(condition), dog)
    return ba.in_axes(ba.from_motion(skeleton.canine(dog.proportions), motion), Z_TO_Y_UP)


@pytest.mark.parametrize(("breed", "condition"), [("labrador", "hip_dysplasia"),
                                                  ("golden_retriever", "muscular_dystrophy")])
def test_b_equal_to_a_gives_a_prime(run_batch, tmp_path, breed, condition):
    healthy, affected = noise_free(breed, None), noise_free(breed, condition)
    result, _ = synthesize(run_batch, tmp_path, (healthy, affected, healthy))
    made, truth = positions_m(result), positions_m(affected)
    assert made.shape == truth.shape
    rms = 100 * float(np.sqrt(np.mean(np.sum((made - truth) ** 2, axis=2))))
    assert rms < 0.1, f"B = A gives A' within {rms:.3f} cm"


def test_a_prime_equal_to_a_gives_b(run_batch, tmp_path, inputs):
    healthy, _, target = inputs
    result, _ = synthesize(run_batch, tmp_path, (healthy, healthy, target))
    made = positions_m(result)
    truth = positions_m(target)
    assert made.shape == truth.shape
    assert 100 * float(np.abs(made - truth).max()) < 0.1


def test_the_real_dog_turned_moved_and_in_metres_gives_the_same_b_prime(run_batch, tmp_path):
    """Another lab's rig in centimetres: three trotting strides as A, a hip-dysplasia-like A'
    made from them, three later strides of a 10 % smaller dog as B; paws and frames given."""
    from tools import conditions

    session = ba.read(shared_path("dog-captures", "D1_009_KAN01_002.bvh"))
    healthy = ba.cropped(session, 232, 324)
    affected = conditions.apply(healthy, conditions.CONDITIONS["hip_dysplasia_like"],
                                conditions.BVH_DOG_PAWS)
    target = ba.scaled(ba.cropped(session, 385, 472), 0.9)
    inputs = (healthy, affected, target)
    extra = ["--paws", "LH=LeftFoot,LF=LeftHand,RH=RightFoot,RF=RightHand"]
    for role, bvh in zip(("healthy", "affected", "target"), inputs, strict=True):
        extra += [f"--{role}-frames", "1", str(bvh.frames)]
    base, stdout = synthesize(run_batch, tmp_path / "cm", inputs, *extra)
    assert "read in centimetres" in stdout
    shifts = ([200.0, 0.0, -350.0], [-120.0, 0.0, 70.0], [410.0, 0.0, 220.0])  # cm
    moved = [ba.scaled(ba.translated(ba.turned(bvh, angle), shift), 0.01)
             for bvh, angle, shift in zip(inputs, (37.0, 110.0, -60.0), shifts, strict=True)]
    result, _ = synthesize(run_batch, tmp_path / "m", moved, *extra)
    back = ba.turned(ba.translated(result, -np.array(shifts[2]) / 100), 60.0)
    assert max_mm(positions_m(back), positions_m(base)) < 0.1
