"""Soft-tissue movement of skin markers over their bones, as marker studies of dogs find it.

The made-up captures' model of other labs' marker captures. What the literature finds:

- Soft-tissue artefact (STA) is driven by the movement itself, has the frequency content of
  the bones' own movement, is repeatable within a subject and differs between subjects, and is
  largest on the thigh (Leardini et al. 2005, Gait & Posture 21:212-225, a review).
- In dogs, skin markers of the pelvic limb move over the bone in a pattern repeatable through
  every gait cycle of a dog (Kim et al. 2011, Vet Comp Orthop Traumatol 24:326-332); markers
  over bony landmarks of Labradors walking move 0.4 to 1.2 cm from them (Schwencke et al.
  2012, Vet Surg 41:829-837); thigh markers more than shank markers, RMS up to 15.5 mm
  (Lin et al. 2020, PeerJ 8:e9379); their displacement follows the stifle flexion angle
  linearly and quadratically (BMC Vet Res 2018, doi:10.1186/s12917-018-1714-7, passive
  stifle motion under fluoroscopy).
- The skin and muscles ring after each footfall's impact, a vibration damped within a few
  tens of milliseconds at about 10 to 50 Hz in people (Wakeling & Nigg 2001, J Appl Physiol
  90:412-420), whose lower end passes a 12 Hz marker filter.

So the movement of marker i, in its joint's rest frame (:func:`skin_movement`), is the sum of

- **driven**: linear and quadratic in the flexion angles (``rot_y``) of the marker's joint and
  of its children, each taken from the subject's standing posture over :data:`EXCURSION_DEG`
  and saturating (tanh: skin slides so far and no further), with gains fixed for the subject
  (``subject``); on a walk its peak is about 0.7 of the amplitude. Two captures of one dog
  share it; an affected walk changes it as its angles change.
- **jolts**: after each touchdown of the marker's limb a damped oscillation (8 to 14 Hz, decay
  :data:`JOLT_DECAY_S`), direction and frequency the subject's, size :data:`JOLT` of the
  amplitude times a factor of 0.6 to 1.4 drawn for each footfall of each capture.
- **free**: band-limited random movement (:data:`FREE_BAND_HZ`, not locked to any stride),
  RMS :data:`FREE` of the amplitude, drawn for each capture (``seed``).
- **replacement**: a constant offset, RMS :data:`REPLACEMENT` of the bony landmarks' amplitude
  on every marker (3 mm at 1 cm): where the marker was stuck on this session, drawn for each
  capture.

Along the skin's normal each part keeps a fifth of its size (skin slides over the bone and hardly
towards it, so a marker never passes through its bone).
"""

from dataclasses import dataclass

import numpy as np
from scipy.signal import butter, sosfiltfilt

from gait_analogy import skeleton as sk
from gait_analogy.motion import Motion

EXCURSION_DEG = 35.0  # about a walking dog's hip or stifle flexion from its standing angle
DRIVEN, DRIVEN_QUADRATIC = 1.0, 0.3  # of the amplitude: the driven part's linear gain, and its
# quadratic gain over the linear one
JOLT, JOLT_HZ, JOLT_DECAY_S = 0.2, (8.0, 14.0), 0.04
FREE, FREE_BAND_HZ = 0.15, (0.3, 4.0)
REPLACEMENT = 0.3
THROUGH_SKIN = 0.2  # share of the movement along the skin's normal (the skin hardly compresses)
_CONTACT = 0.15  # a paw tip within this share of its height range above its lowest is down


@dataclass(frozen=True)
class SkinMovement:
    """The parts of the markers' movement over their bones, each (frames, markers, 3) in
    metres in each marker's joint rest frame (see the module docstring)."""

    driven: np.ndarray
    jolts: np.ndarray
    free: np.ndarray
    replacement: np.ndarray

    def total(self) -> np.ndarray:
        return self.driven + self.jolts + self.free + self.replacement


def skin_movement(skeleton: sk.Skeleton, motion: Motion, layout: dict, labels,
                  amplitude: float, *, loose=frozenset(), standing: np.ndarray | None = None,
                  subject: int = 0, seed: int = 0) -> SkinMovement:
    """The soft-tissue movement of the markers ``labels`` placed as ``layout`` ({label:
    (joint, offset (3,) m in its rest frame)}) on ``skeleton`` moving as ``motion``.

    ``amplitude`` (m): the size of the movement of markers on bony landmarks; those whose
    label ends in one of ``loose`` (muscle bellies, loose skin) move twice as much (their
    re-placement is the same few millimetres). ``standing`` (dofs,) degrees:
    the posture the markers were stuck on in (the driven part is zero there); by default
    ``motion``'s mean. ``subject`` draws what belongs to the dog (gains, directions, ringing
    frequencies), ``seed`` what belongs to the capture.
    """
    values = motion.values
    standing = values.mean(axis=0) if standing is None else np.asarray(standing, float)
    dog, capture = np.random.default_rng(subject), np.random.default_rng(seed)
    t = np.arange(motion.frames) / motion.fps
    axes = _bone_axes(skeleton)
    children = _children(skeleton)
    touchdowns = _touchdowns(skeleton, motion)
    limb = _limb_of(skeleton)
    parts = np.zeros((4, motion.frames, len(labels), 3))
    free = _band_limited(capture, motion.frames, motion.fps, len(labels))
    for i, label in enumerate(labels):
        joint, offset = layout[label]
        j = skeleton.index(joint)
        size = amplitude * (2.0 if label.split("_")[-1] in loose else 1.0)
        drivers = [k for k in ([j] if skeleton.parents[j] >= 0 else []) + children[j]]
        columns = [motion.index(f"{skeleton.joints[k]}.rot_y") for k in drivers]
        u = np.tanh((values[:, columns] - standing[columns]) / EXCURSION_DEG)
        linear, quadratic = (_unit_gains(dog, len(columns)) for _ in range(2))
        parts[0, :, i] = DRIVEN * size * (u @ linear + DRIVEN_QUADRATIC * (u**2) @ quadratic)
        direction = _unit(dog.normal(size=3))
        hz = dog.uniform(*JOLT_HZ)
        for frame in touchdowns.get(limb.get(j), ()):
            after = t[frame:] - t[frame]
            ring = np.exp(-after / JOLT_DECAY_S) * np.sin(2 * np.pi * hz * after)
            parts[1, frame:, i] += capture.uniform(0.6, 1.4) * ring[:, None] * direction
        parts[1, :, i] *= JOLT * size / _ring_peak(hz)
        parts[2, :, i] = FREE * size * free[:, i]
        parts[3, :, i] = REPLACEMENT * amplitude * capture.normal(size=3) / np.sqrt(3)
        normal = _skin_normal(offset, axes.get(j))
        parts[:, :, i] -= (1.0 - THROUGH_SKIN) * (parts[:, :, i] @ normal)[..., None] * normal
    return SkinMovement(*parts)


def _unit_gains(rng, drivers):
    """Gains (drivers, 3) of random directions whose summed squares make 1."""
    gains = rng.normal(size=(drivers, 3))
    return gains / max(np.linalg.norm(gains), 1e-12)


def _unit(vector):
    return vector / max(np.linalg.norm(vector), 1e-12)


def _ring_peak(hz):
    """The largest value of the damped ringing exp(-t / decay) sin(2 pi hz t)."""
    after = np.linspace(0.0, 1.0 / hz, 200)
    return float(np.max(np.exp(-after / JOLT_DECAY_S) * np.sin(2 * np.pi * hz * after)))


def _band_limited(rng, frames, fps, markers):
    """Random movement (frames, markers, 3) inside :data:`FREE_BAND_HZ`, RMS 1 per marker
    (its length), from white noise filtered forward and back (with a second of noise either
    side, so that any capture length works)."""
    pad = int(np.ceil(fps))
    noise = rng.normal(size=(frames + 2 * pad, markers, 3))
    high = min(FREE_BAND_HZ[1], 0.45 * fps)
    sos = butter(2, [FREE_BAND_HZ[0], high], btype="bandpass", fs=fps, output="sos")
    band = sosfiltfilt(sos, noise, axis=0)[pad:pad + frames]
    rms = np.sqrt(np.mean(np.sum(band**2, axis=2), axis=0))
    return band / np.maximum(rms, 1e-12)[None, :, None]


def _children(skeleton):
    children = {j: [] for j in range(len(skeleton.joints))}
    for j, parent in enumerate(skeleton.parents):
        if parent >= 0:
            children[parent].append(j)
    return children


def _limb_of(skeleton):
    """{joint index: its paw's index} for the joints of the four limbs (one paw below)."""
    below = {}
    for paw in sk.PAWS:
        j = skeleton.index(paw)
        while j >= 0:
            below.setdefault(j, []).append(skeleton.index(paw))
            j = skeleton.parents[j]
    return {j: paws[0] for j, paws in below.items() if len(paws) == 1}


def _touchdowns(skeleton, motion):
    """{paw index: frames (k,) where its tip comes down} from the true motion."""
    positions, rotations = sk.forward_kinematics(skeleton, motion)
    tips = sk.end_positions(skeleton, positions, rotations)
    found = {}
    for paw in sk.PAWS:
        height = tips[paw][:, 2]
        down = height <= height.min() + _CONTACT * np.ptp(height)
        found[skeleton.index(paw)] = np.flatnonzero(down[1:] & ~down[:-1]) + 1
    return found


def _bone_axes(skeleton: sk.Skeleton) -> dict:
    """{joint index: unit (3,) along its bone, rest frame} for the joints with one child or
    an end site (the limb segments); the trunk's and the head's joints have none."""
    children = _children(skeleton)
    axes = {}
    for j, joint in enumerate(skeleton.joints):
        kids = children[j]
        bone = skeleton.end_sites.get(joint) if not kids else \
            skeleton.offsets[kids[0]] if len(kids) == 1 else None
        if bone is not None and np.linalg.norm(bone) > 0:
            axes[j] = np.asarray(bone, dtype=np.float64) / np.linalg.norm(bone)
    return axes


def _skin_normal(offset: np.ndarray, axis) -> np.ndarray:
    """The skin's outward normal (3,) at a marker ``offset`` (rest frame) from its joint: from
    the bone's ``axis`` (unit (3,), or None: from the joint) out to the marker."""
    radial = offset if axis is None else offset - (offset @ axis) * axis
    length = np.linalg.norm(radial)
    return radial / length if length > 1e-9 else np.zeros(3)
