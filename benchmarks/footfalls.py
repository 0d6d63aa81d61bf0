"""Footfall detection against the synthetic dogs' known touchdowns, duty factor and pattern.

Prints, per gait, frame rate and noise level: the worst and the mean touchdown error (ms)
over all paws and strides, the mean duty factor found against the true one, and whether the
footfall pattern was named right. Noise: 0.3 degrees on every joint angle (as the bundled
samples) plus the given Gaussian noise (mm, per axis) on the paw tips, and 5 % of the left
fore paw's frames lost.

    .venv/bin/python benchmarks/footfalls.py
"""

import sys
from dataclasses import replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from gait_analogy import skeleton as sk  # noqa: E402
from gait_analogy.gait import footfall_patterns as fp  # noqa: E402
from gait_analogy.gait import footfalls as ff  # noqa: E402
from tools.made_up_dogs import synthetic as sy  # noqa: E402

LIMBS = ("rear_L", "front_L", "rear_R", "front_R")
NAMES = {
    "lateral_walk": "lateral-sequence walk", "diagonal_walk": "diagonal-sequence walk",
    "trot": "trot", "pace": "pace", "transverse_gallop": "transverse gallop",
    "rotary_gallop": "rotary gallop",
}


def run(footfall, dog, fps, noise_mm, seed):
    rng = np.random.default_rng(seed)
    phase = rng.uniform()
    motion = sy.add_noise(sy.walk(dog, strides=3.3, fps=fps, phase=phase, footfall=footfall),
                          degrees=0.3, metres=0.0, seed=seed)
    tips = ff.paw_tips(sk.canine(dog.proportions), motion)
    tips += rng.normal(scale=noise_mm / 1000, size=tips.shape)
    tips[rng.uniform(size=len(tips)) < 0.05, 1] = np.nan
    footfalls = ff.find_footfalls(tips, fps)
    errors = []
    for label, limb in zip(ff.PAW_LABELS, LIMBS, strict=True):
        offset = sy.FOOTFALLS[footfall][limb]
        true = (np.arange(-1, 12) + offset - phase) / dog.stride_frequency
        for frame in footfalls.touchdowns(label):
            errors.append(np.min(np.abs(true - frame / fps)) * 1000)
    pattern = fp.footfall_pattern(footfalls)
    return np.array(errors), pattern.duty_factor, pattern.name == NAMES[footfall]


def main():
    lab = sy.breed("labrador")
    galloper = replace(lab, speed=3.0, stride_frequency=2.2, duty_factor=0.35)
    trotter = replace(lab, speed=1.8, stride_frequency=1.8, duty_factor=0.38)
    print(f"{'gait':18} {'fps':>4} {'noise':>6} {'max ms':>7} {'mean ms':>8} "
          f"{'duty':>6} {'true':>5} {'named':>6}")
    for footfall in NAMES:
        dog = galloper if "gallop" in footfall else trotter if footfall in ("trot", "pace") else lab
        for fps in (50.0, 100.0, 200.0):
            for noise_mm in (0.0, 3.0):
                runs = [run(footfall, dog, fps, noise_mm, seed) for seed in range(4)]
                errors = np.concatenate([r[0] for r in runs])
                duty = np.mean([r[1] for r in runs])
                named = sum(r[2] for r in runs)
                print(f"{footfall:18} {fps:4.0f} {noise_mm:4.0f}mm {errors.max():7.1f} "
                      f"{errors.mean():8.1f} {duty:6.3f} {dog.duty_factor:5.2f} "
                      f"{named:4d}/4")


if __name__ == "__main__":
    main()
