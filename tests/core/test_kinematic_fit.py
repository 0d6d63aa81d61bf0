"""The whole skeleton fitted to all markers at once, on another lab's soft-tissue captures."""

import numpy as np

from gait_analogy import markers_to_motion as mm
from gait_analogy import skeleton as sk
from gait_analogy import synthetic
from gait_analogy import synthetic_markers as sm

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
