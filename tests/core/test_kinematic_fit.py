"""The whole skeleton fitted to all markers at once, on another lab's soft-tissue captures."""

import numpy as np
from scipy.spatial.transform import Rotation

from gait_analogy import skeleton as sk
from gait_analogy.capture import kinematic_fit as kf
from gait_analogy.capture import skeleton_from_markers as mm
from tools.made_up_dogs import synthetic
from tools.made_up_dogs import synthetic_markers as sm

ANOTHER_LAB = dict(wobble_mm=10.0, noise_mm=2.0, gaps=8)  # as benchmarks/validity.py's


def _joint_errors_cm(tmp_path, breed):
    """RMS distance (cm) per joint, over the frames, of the dog rebuilt from its capture with
    1 cm of soft-tissue movement on bony landmarks (2 cm on muscle bellies) from its true
    joints."""
    dog = synthetic.breed(breed)
    truth = synthetic.walk(dog, strides=5, fps=100.0)
    path = sm.write_capture(tmp_path / f"{breed}.c3d", dog, truth, seed=2, **ANOTHER_LAB)
    skeleton, motion, _ = mm.motion_from_c3d(path)
    assert motion.frames == truth.frames
    rebuilt = sk.forward_kinematics(skeleton, motion)[0]
    true = sk.forward_kinematics(sk.canine(dog.proportions), truth)[0]
    rms = 100 * np.sqrt(np.mean(np.sum((rebuilt - true) ** 2, axis=2), axis=0))
    return dict(zip(skeleton.joints, rms, strict=True))


def test_soft_tissue_capture_rebuilds_the_joints_within_7_mm(tmp_path):
    """Each segment oriented by its own two to four markers followed each marker's slide
    over the bone: the Shepherd's joints were 1.11 cm RMS from its true ones, its hind paws
    1.53 and 1.39 cm (now 0.64, 0.46 and 0.72)."""
    errors = _joint_errors_cm(tmp_path, "german_shepherd")
    overall = float(np.sqrt(np.mean(np.square(list(errors.values())))))
    shown = ", ".join(f"{joint} {cm:.2f}" for joint, cm in errors.items())
    assert overall < 0.75, f"{overall:.2f} cm RMS: {shown}"
    assert max(errors["rear_paw_L"], errors["rear_paw_R"]) < 0.9, shown


def test_markers_fixed_on_their_bones_give_back_the_pose_from_a_start_degrees_off():
    """Three markers fixed on each bone of the walking Labrador (eight gaps): from a start 5
    degrees off at every joint (hinges about their flexion axis) and 1 cm off at the pelvis
    on every third frame, the fit puts every joint back within 0.1 mm (0.04; two Gauss-Newton
    steps instead of four leave 1.5 mm)."""
    dog = synthetic.breed("labrador")
    truth = synthetic.walk(dog, strides=2, fps=100.0)
    skeleton = sk.canine(dog.proportions)
    positions, rotations = sk.forward_kinematics(skeleton, truth)
    rng = np.random.default_rng(3)
    markers, owners = {}, {}
    for j, joint in enumerate(skeleton.joints):
        for n, place in enumerate(rng.uniform(-0.08, 0.08, (3, 3))):
            label = f"{joint}_{n}"
            markers[label] = positions[:, j] + rotations[j].apply(place)
            owners[label] = joint
    for label in rng.choice(sorted(markers), 8, replace=False):
        markers[label][rng.integers(0, truth.frames - 20):][:20] = np.nan
    off = slice(0, None, 3)
    start = []
    for j, joint in enumerate(skeleton.joints):
        parent = skeleton.parents[j]
        local = rotations[j] if parent < 0 else rotations[parent].inv() * rotations[j]
        turn = np.zeros((truth.frames, 3))
        hinge = joint.rsplit("_", 1)[0] in kf.HINGES
        turn[off] = np.radians(rng.uniform(-5, 5, (len(turn[off]), 3))) * (
            [0, 1, 0] if hinge else 1)
        local = local * Rotation.from_rotvec(turn)
        start.append(local if parent < 0 else start[parent] * local)
    root = positions[:, 0].copy()
    root[off] += 0.01
    fitted, fitted_root = kf.fit_pose(
        skeleton, {joint: r.as_matrix() for joint, r in zip(skeleton.joints, start,
                                                              strict=True)},
        root, markers, owners)
    joints = [fitted_root]
    for j, parent in enumerate(skeleton.parents[1:], start=1):
        joints.append(joints[parent] + fitted[skeleton.joints[parent]] @ skeleton.offsets[j])
    error_mm = 1000 * np.linalg.norm(np.stack(joints, axis=1) - positions, axis=2)
    assert error_mm.max() < 0.1, f"{error_mm.max():.4f} mm at frame {error_mm.max(1).argmax()}"
