"""batch.py synthesize on marker captures of another lab: soft-tissue movement, noise, gaps.

The made-up Labrador (A), the same dog with a known condition of ``tools/conditions.py`` (A')
and the made-up German Shepherd (B) walk five strides each, written as C3D captures of the
appendix-B markers with 1 cm of soft-tissue movement on bony landmarks, 2 cm on muscle
bellies, 2 mm noise and eight gaps. B' must last as long as the truly affected Shepherd.
"""

import re

import numpy as np
import pytest
from gait_analogy_extension.gait_analogy import skeleton
from gait_analogy_extension.gait_analogy.analogy.timewarp import resample

from benchmarks import validity as va
from tools import bvh_arrays as ba
from tools import conditions as co
from tools.made_up_dogs import synthetic
from tools.made_up_dogs import synthetic_markers as sm

FPS = 100.0


def walk(breed_name):
    """(Breed, Motion, Z-up Bvh) of the made-up dog walking five strides."""
    dog = synthetic.breed(breed_name)
    motion = synthetic.walk(dog, strides=5, fps=FPS)
    return dog, motion, ba.from_motion(skeleton.canine(dog.proportions), motion)


def synthesized_from_captures(run_batch, folder, lab, gsd, affected):
    """``batch.py synthesize`` on soft-tissue C3D captures of A (the Labrador's walk), A'
    (the Labrador moving as ``affected``) and B (the Shepherd): (finished process, B' path)."""
    files = [sm.write_capture(folder / f"{role}.c3d", dog, motion, seed=seed,
                              wobble_mm=10.0, noise_mm=2.0, gaps=8)
             for seed, (role, dog, motion) in enumerate(
                 (("A", lab[0], lab[1]), ("A2", lab[0], affected), ("B", gsd[0], gsd[1])))]
    out = folder / "b_prime.bvh"
    done = run_batch("synthesize", "--healthy", files[0], "--affected", files[1],
                     "--target", files[2], "--export-bvh", out, "--no-cleanup")
    return done, out


@pytest.mark.parametrize("condition", ["hip_dysplasia_like", "hind_lameness_LH"])
def test_b_prime_from_soft_tissue_captures_lasts_as_long_as_the_affected_dog(
        run_batch, tmp_path, condition):
    cond = co.CONDITIONS[condition]
    lab, gsd = walk("labrador"), walk("german_shepherd")
    truth = co.apply(gsd[2], cond, co.CANINE_PAWS, up=2)
    affected = ba.to_motion(co.apply(lab[2], cond, co.CANINE_PAWS, up=2), lab[1])
    done, _ = synthesized_from_captures(run_batch, tmp_path, lab, gsd, affected)
    assert done.returncode == 0, done.stderr
    notes = done.stdout + done.stderr
    # every capture walks throughout: each is used whole, A' cut like A
    assert "B's frames 1-543" in notes
    assert len(re.findall(r"the dog moves in its gait through all", notes)) == 3, notes
    assert "whole strides are repeated" not in notes
    frames = int(re.search(r"(\d+) frames at 100 fps", done.stdout).group(1))
    ratio = frames / truth.frames
    assert abs(ratio - 1) < 0.03, f"B' lasts {frames} frames, the affected dog {truth.frames}"


def joints_z_up(bvh, joints):
    """Positions (frames, joints, 3) in metres, Z up, of the named joints of a Y-up Bvh."""
    positions = ba.world(bvh)[0][:, [bvh.index(j) for j in joints]]
    return np.stack([positions[..., 0], -positions[..., 2], positions[..., 1]], -1)


def test_the_same_dog_captured_again_leaves_b_as_it_is(run_batch, tmp_path):
    """A' the healthy Labrador captured again: the same dog's soft-tissue movement driven by
    the same walk, other markers' re-placement (a few millimetres), other ringing, other free
    movement and noise. What differs from A is no condition, B' should be B: it stays within
    1.1 cm RMS of the true Shepherd, every joint frame by frame over B's duration (0.84 cm;
    the Shepherd rebuilt from its capture is 0.64 cm from it; with each segment oriented by
    its own markers 1.31 and 1.1 cm; with each segment's twist resting on one marker, A'
    scaled by its own rebuilt size and aligned to A with its posture as it is, B' was 2.19 cm
    from it)."""
    lab, gsd = walk("labrador"), walk("german_shepherd")
    done, out = synthesized_from_captures(run_batch, tmp_path, lab, gsd, lab[1])
    assert done.returncode == 0, done.stderr
    result, truth = ba.read(out), gsd[2]
    assert abs(result.frames / truth.frames - 1) < 0.01, \
        f"B' lasts {result.frames} frames, B {truth.frames}"
    frames = np.linspace(0, result.frames - 1, truth.frames)
    made = resample(joints_z_up(result, truth.joints).reshape(result.frames, -1), frames)
    true = ba.world(truth)[0]
    rms_cm = 100 * np.sqrt(np.mean(np.sum((made.reshape(true.shape) - true) ** 2, -1)))
    assert rms_cm < 1.1, f"B' is {rms_cm:.2f} cm RMS from B"


def test_the_lame_hind_limb_of_b_prime_follows_the_lame_shepherd(run_batch, tmp_path):
    """The one-limb lameness carried from the Labrador's captures onto the Shepherd's: B''s
    lame left hind limb (stifle, hock and the joint above the toes) within 1.7 cm RMS of the
    truly lame Shepherd's, frame by frame at the same times (at the best shift within a
    frame, as ``benchmarks/validity.py`` scores). With each segment oriented by its own
    markers it was 2.20 cm (the rebuilt Shepherd's own joints there 1.2 cm off); with the
    skeleton fitted to all markers at once 1.52 cm (0.45 cm)."""
    cond = co.CONDITIONS["hind_lameness_LH"]
    lab, gsd = walk("labrador"), walk("german_shepherd")
    truth = co.apply(gsd[2], cond, co.CANINE_PAWS, up=2)
    affected = ba.to_motion(co.apply(lab[2], cond, co.CANINE_PAWS, up=2), lab[1])
    done, out = synthesized_from_captures(run_batch, tmp_path, lab, gsd, affected)
    assert done.returncode == 0, done.stderr
    limb = ("shin_L", "hock_L", "rear_paw_L")
    result = ba.read(out)
    true = ba.world(truth)[0][:, [truth.index(j) for j in limb]]
    rms_cm = va.timed_error_cm(joints_z_up(result, limb), result.fps, true, truth.fps)
    assert rms_cm < 1.7, f"B''s lame hind limb is {rms_cm:.2f} cm RMS from the truth's"
