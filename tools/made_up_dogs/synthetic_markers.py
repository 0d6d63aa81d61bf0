"""Sample captures of the made-up dogs: the appendix-B markers on their skin, as C3D + JSON.

Each marker moves with its segment (``protocol.skin_layout``), plus soft-tissue movement over
the bone (``soft_tissue``: driven by the joints' angles, a ringing after each footfall, a part
that repeats in no stride and where the marker was stuck this session; larger on muscle
bellies than on bony landmarks), plus Gaussian measurement noise, with a few short gaps where
a marker is not seen. The motion comes from ``synthetic.walk`` and
``synthetic.apply_condition``, so the true joint angles are known.
"""

import zlib
from pathlib import Path

import numpy as np

from gait_analogy import skeleton as sk
from gait_analogy.capture import protocol as mk
from gait_analogy.capture.c3d_file import write_c3d
from gait_analogy.errors import GaitAnalogyError
from gait_analogy.motion import Motion

from . import soft_tissue, synthetic

# Muscle-belly and loose-skin markers move twice as much as those over bone.
_SOFT = {"MFEM", "MTIB", "MSCAP", "TRIC", "MHUM", "MRAD", "CLAV", "MANU", "ISCH"}


def measurements_of(dog: synthetic.Breed) -> dict:
    """The made-up dog's measurements in mm: a Labrador's scaled by the femur length (the
    marker diameter is the protocol's)."""
    scale = dog.proportions.femur / sk.Proportions().femur
    return {key: value if key == "marker_diameter" else round(value * scale, 1)
            for key, value in mk.LABRADOR_MEASUREMENTS.items()}


def place_markers(proportions: sk.Proportions, motion: Motion, measurements: dict, *,
                  wobble_mm: float = 0.5, noise_mm: float = 1.0, gaps: int = 4,
                  seed: int = 0, subject: int = 0, standing=None) -> tuple:
    """Marker labels (63,) and positions (frames, 63, 3) in metres for ``motion``.

    ``motion`` is a motion of ``skeleton.canine(proportions)``; ``measurements`` in mm.
    Soft-tissue movement (:func:`soft_tissue.skin_movement`) of amplitude ``wobble_mm`` on
    bony landmarks and twice that on muscle bellies: on a walk each marker's largest
    movement over its bone is about that amplitude. ``subject`` draws the dog's own pattern of
    it, ``seed`` the capture's (and the noise and gaps); ``standing`` (dofs,) degrees is the
    posture the markers were stuck on in (``motion``'s mean by default). Noise: ``noise_mm``
    standard deviation per coordinate. ``gaps``: that many markers each lose 0.03 to 0.08 s of
    consecutive frames inside the trial (NaN).
    """
    if motion.frames < 40 and gaps:
        raise GaitAnalogyError("a sample capture with gaps needs at least 40 frames")
    skeleton = sk.canine(proportions)
    layout = mk.skin_layout(proportions, measurements)
    labels = mk.marker_names()
    positions, rotations = sk.forward_kinematics(skeleton, motion)
    movement = soft_tissue.skin_movement(skeleton, motion, layout, labels, wobble_mm / 1000.0,
                                         loose=_SOFT, standing=standing, subject=subject,
                                         seed=seed).total()
    out = np.empty((motion.frames, len(labels), 3))
    for i, label in enumerate(labels):
        joint, offset = layout[label]
        j = skeleton.index(joint)
        out[:, i] = positions[:, j] + rotations[j].apply(offset + movement[:, i])
    rng = np.random.default_rng(seed)
    out += rng.normal(scale=noise_mm / 1000.0, size=out.shape)
    for i in rng.choice(len(labels), size=gaps, replace=False):
        length = max(2, int(round(rng.uniform(0.03, 0.08) * motion.fps)))
        start = int(rng.integers(5, motion.frames - length - 5))
        out[start:start + length, i] = np.nan
    return labels, out


def write_sample(path, breed_name: str, condition_name=None, *, strides: float = 3.0,
                 fps: float = 100.0, seed: int = 0, **placement) -> tuple:
    """Write a sample capture ``path`` (.c3d) and its measurement JSON beside it.

    The dog ``breed_name`` walks ``strides`` strides at ``fps`` (with ``condition_name``
    applied if given); ``placement`` goes to :func:`place_markers`. Returns the skeleton and
    the true motion, for comparison with what is rebuilt from the file.
    """
    dog = synthetic.breed(breed_name)
    motion = synthetic.walk(dog, strides=strides, fps=fps)
    if condition_name is not None:
        motion = synthetic.apply_condition(motion, synthetic.condition(condition_name), dog)
    write_capture(path, dog, motion, seed=seed, **placement)
    return sk.canine(dog.proportions), motion


def write_capture(path, dog: synthetic.Breed, motion: Motion, *, seed: int = 0,
                  **placement) -> Path:
    """Write the markers of ``dog`` moving as ``motion`` (a motion of its canine skeleton) as
    the C3D capture ``path`` and its measurement JSON beside it; ``placement`` goes to
    :func:`place_markers` (by default the dog's own soft-tissue pattern, the markers stuck
    on in its standing posture). Returns the path."""
    measurements = measurements_of(dog)
    placement = {"subject": subject_of(dog), "standing": standing_posture(dog, motion.fps),
                 **placement}
    labels, positions = place_markers(dog.proportions, motion, measurements, seed=seed,
                                      **placement)
    path = Path(path)
    write_c3d(path, labels, positions, motion.fps)
    mk.write_measurements_json(mk.json_path(path), measurements)
    return path


def subject_of(dog: synthetic.Breed) -> int:
    """The made-up dog's own draw of soft-tissue movement: the same in each of its captures."""
    return zlib.crc32(dog.name.encode())


def standing_posture(dog: synthetic.Breed, fps: float) -> np.ndarray:
    """The posture (dofs,) degrees the made-up dog's markers are stuck on in: its healthy
    walk's mean."""
    return synthetic.walk(dog, strides=1, fps=fps).values.mean(axis=0)
