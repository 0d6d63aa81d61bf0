"""Synthetic dogs (made once per session: pure functions) and the real dog captures of
../shared/dog-captures, shared by the core tests."""

import functools
from pathlib import Path

import numpy as np
import pytest

from gait_analogy.motion import Motion
from tools.made_up_dogs import synthetic


@pytest.fixture(scope="session")
def labrador():
    return synthetic.walk(synthetic.breed("labrador"), strides=3)


@pytest.fixture(scope="session")
def shepherd():
    return synthetic.walk(synthetic.breed("german_shepherd"), strides=3)


@pytest.fixture(scope="session")
def golden():
    return synthetic.walk(synthetic.breed("golden_retriever"), strides=3)


DOG_CAPTURES = Path(__file__).resolve().parents[2].parent / "shared" / "dog-captures"
_AXES = {"X": "x", "Y": "y", "Z": "z"}


def read_bvh_motion(path):
    """A BVH file's channels as a Motion: rotations in degrees as written, root positions in
    metres from centimetres, Y up turned to Z up. A reader for tests of the core only (the
    product reads BVH with Blender's importer)."""
    text = Path(path).read_text()
    header, _, motion = text.partition("MOTION")
    names, joint = [], None
    for words in (line.split() for line in header.splitlines()):
        if words and words[0] in ("ROOT", "JOINT"):
            joint = words[1]
        elif words and words[0] == "CHANNELS":
            names += [f"{joint}.{'loc' if c.endswith('position') else 'rot'}_{_AXES[c[0]]}"
                      for c in words[2:]]
    lines = motion.strip().splitlines()
    frame_time = float(lines[1].split(":")[1])
    values = np.loadtxt(lines[2:], ndmin=2)
    root = names[0].split(".")[0]
    x, y, z = (names.index(f"{root}.loc_{a}") for a in "xyz")
    values[:, [x, y, z]] = values[:, [x, z, y]] * [0.01, -0.01, 0.01]
    return Motion(values, tuple(names), fps=1.0 / frame_time, root=root)


@pytest.fixture(scope="session")
def dog_capture():
    """The real dog captures of ../shared/dog-captures by file stem, read once each."""
    assert DOG_CAPTURES.is_dir(), f"the real dog captures are not at {DOG_CAPTURES}"
    return functools.cache(lambda stem: read_bvh_motion(DOG_CAPTURES / f"{stem}.bvh"))
