"""Accuracy and speed of the skeleton rebuilt from markers, against the synthetic truth.

    python benchmarks/markers_roundtrip.py [STRIDES]

For each made-up dog (healthy and affected) and each level of skin-marker error (noise and
soft-tissue wobble, mm), it places the 63 appendix-B markers, rebuilds the skeleton and
motion, and prints the joint-angle error (RMS over all rotation DOFs and frames, and the worst
joint's), the worst bone-length error, the pelvis position error and the seconds taken.
"""

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from gait_analogy import skeleton as sk  # noqa: E402
from gait_analogy.capture import skeleton_from_markers  # noqa: E402
from tools.made_up_dogs import synthetic  # noqa: E402
from tools.made_up_dogs import synthetic_markers as sm  # noqa: E402

RATE = 100.0
DOGS = (("labrador", None), ("labrador", "hip_dysplasia"), ("german_shepherd", None),
        ("golden_retriever", None), ("golden_retriever", "muscular_dystrophy"))
LEVELS = ((0.0, 0.0), (1.0, 0.0), (1.0, 0.5), (1.0, 1.0), (2.0, 1.0))  # (noise, wobble) mm


def figures(breed_name, condition_name, noise, wobble, strides):
    dog = synthetic.breed(breed_name)
    truth = synthetic.walk(dog, strides=strides, fps=RATE)
    if condition_name:
        truth = synthetic.apply_condition(truth, synthetic.condition(condition_name), dog)
    measurements = sm.measurements_of(dog)
    labels, positions = sm.place_markers(dog.proportions, truth, measurements, seed=1,
                                         noise_mm=noise, wobble_mm=wobble)
    start = time.perf_counter()
    result = skeleton_from_markers.rebuild(labels, positions, RATE, measurements=measurements)
    seconds = time.perf_counter() - start
    reference = truth.values[result.first:result.first + result.motion.frames]
    error = result.motion.values - reference
    rotation = result.motion.rotation_mask()
    joints = {}
    for column in np.flatnonzero(rotation):
        joint = result.motion.dof_names[column].split(".")[0]
        joints.setdefault(joint, []).append(np.mean(error[:, column] ** 2))
    worst = max(joints, key=lambda j: np.mean(joints[j]))
    lengths = result.skeleton.bone_lengths()[1:] / sk.canine(dog.proportions).bone_lengths()[1:]
    root = np.sqrt(np.mean(np.sum(error[:, :3] ** 2, axis=1)))
    return (np.sqrt(np.mean(error[:, rotation] ** 2)), worst, np.sqrt(np.mean(joints[worst])),
            100 * np.abs(lengths - 1).max(), 1000 * root, seconds, result.motion.frames)


def main(strides):
    print(f"{'dog':38s} {'noise':>5s} {'wobble':>6s} {'RMS deg':>8s} {'worst joint':>22s} "
          f"{'bone %':>7s} {'root mm':>8s} {'s':>6s} frames")
    for breed_name, condition_name in DOGS:
        name = breed_name + (f" ({condition_name})" if condition_name else "")
        for noise, wobble in LEVELS:
            rms, worst, worst_rms, bone, root, seconds, frames = figures(
                breed_name, condition_name, noise, wobble, strides)
            print(f"{name:38s} {noise:5.1f} {wobble:6.1f} {rms:8.2f} "
                  f"{worst:>14s} {worst_rms:6.2f}  {bone:7.2f} {root:8.2f} {seconds:6.2f} "
                  f"{frames}")


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 3.0)
