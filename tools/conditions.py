"""Known answers for any capture: a condition applied to a BVH motion, unlike the method's model.

The analogy fits per-DOF curves ``a(t) x + b(t)`` and a smooth change of timing; conditions of
that form would be recovered by much simpler methods. These are made differently, on joint
positions and world rotations by forward kinematics, locked to each capture's own gait phase:

- the time runs non-uniformly inside every stride (some phases hurried, others lingered on),
  besides the stride taking longer;
- a joint's segment turns about the body's left or forward axis by angles that follow the
  measured sagittal angles of the limb (a hip's range of motion cut by a third) or windows of
  the limb's own phase (a stiffer swing, a higher paw path);
- one limb's movements run ahead of the others (its footfall early);
- the pelvis rolls and rises with one limb's stance (hiked towards it);
- through each stance every paw stays on the floor, as the healthy paw is (the limb bends or
  straightens to reach it).

Everything is relative to the capture's leg length and stride, so the same condition means the
same on a Chihuahua in millimetres and a Great Dane in inches. Not shipped with the extension.

    python tools/conditions.py IN.bvh OUT.bvh CONDITION [--paws LH=..,LF=..,RH=..,RF=..]
"""

import argparse
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.ndimage import gaussian_filter1d
from scipy.signal import find_peaks
from scipy.spatial.transform import Rotation, Slerp

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from tools import bvh_arrays as ba  # noqa: E402

PAW_LABELS = ("LH", "LF", "RH", "RF")
CANINE_PAWS = {"LH": "rear_paw_L", "LF": "front_paw_L", "RH": "rear_paw_R",
               "RF": "front_paw_R"}
BVH_DOG_PAWS = {"LH": "LeftFoot", "LF": "LeftHand", "RH": "RightFoot", "RF": "RightHand"}


@dataclass(frozen=True)
class Condition:
    """What a condition does; angles in degrees, lengths in leg lengths, phase in strides."""

    name: str
    slower: float = 1.0  # stride duration factor
    hurry: float = 0.0  # non-uniform time inside a stride: 0 uniform, below 1 monotone
    hip_range: float = 1.0  # hind hips' sagittal range of motion factor
    hind_narrow_deg: float = 0.0  # hind legs turned towards the midline
    pelvis_rise: float = 0.0  # root raised, in leg lengths
    pitch_deg: float = 0.0  # trunk pitched nose-down
    sway_deg: float = 0.0  # roll once per stride
    lame: str = ""  # a paw label: that limb's swing shorter and stiffer
    swing_stiff: float = 1.0  # the lame limb's middle joints' flexion range in swing
    swing_short: float = 1.0  # the lame limb's top joint's range in swing
    early: float = 0.0  # the lame limb's movements ahead by this share of a stride
    hike_deg: float = 0.0  # roll raising the lame side during its stance
    front_path_deg: float = 0.0  # front limbs' middle joints flexed more at mid-swing
    front_wide_deg: float = 0.0  # front limbs turned outwards at mid-swing


CONDITIONS = {
    "hip_dysplasia_like": Condition(
        "hip_dysplasia_like", slower=1.10, hurry=0.30, hip_range=0.65, hind_narrow_deg=3.0,
        pelvis_rise=0.03, pitch_deg=3.0, sway_deg=3.0),
    "hind_lameness_LH": Condition(
        "hind_lameness_LH", slower=1.05, hurry=0.35, lame="LH", swing_stiff=0.5,
        swing_short=0.7, early=0.06, hike_deg=5.0),
    "front_paw_paths": Condition(
        "front_paw_paths", slower=1.0, hurry=0.2, front_path_deg=15.0, front_wide_deg=5.0),
}


class Capture:
    """A BVH capture with what the conditions need: positions, body axes, limbs, phases."""

    def __init__(self, bvh: ba.Bvh, paws: dict, up: int = 1):
        self.bvh = bvh
        self.paws = {label: bvh.index(name) for label, name in paws.items()}
        self.rotations = ba.local_rotations(bvh)
        self.root = ba.root_positions(bvh)
        self.positions, self.worlds = ba.world(bvh, self.rotations, self.root)
        self.tips = {label: self.positions[:, j] + self.worlds[j].apply(bvh.end_sites[j])
                     if j in bvh.end_sites else self.positions[:, j]
                     for label, j in self.paws.items()}
        self.up = np.eye(3)[up]
        self.forward = _forward(self.root, self.up, bvh.fps)
        self.left = np.cross(self.up, self.forward)
        heights = np.stack([t @ self.up for t in self.tips.values()], axis=1)
        self.leg = float(np.median(self.root @ self.up - heights.min(axis=1)))
        self.chains = {label: _chain(bvh.parents, j) for label, j in self.paws.items()}
        self.phase = {label: self._phase(label) for label in PAW_LABELS}

    def _phase(self, label):
        """Strides counted from the paw's forward-most points relative to the root."""
        reach = np.einsum("ij,ij->i", self.tips[label] - self.root, self.forward)
        reach = gaussian_filter1d(reach, 0.03 * self.bvh.fps)
        peaks, _ = find_peaks(reach, distance=max(2, int(0.25 * self.bvh.fps)),
                              prominence=0.1 * self.leg)
        frames = np.arange(self.bvh.frames, dtype=np.float64)
        if len(peaks) < 2:
            return frames / self.bvh.fps  # no strides found: one a second
        count = np.arange(len(peaks), dtype=np.float64)
        phase = np.interp(frames, peaks, count)
        first, last = peaks[1] - peaks[0], peaks[-1] - peaks[-2]
        phase[: peaks[0]] = (frames[: peaks[0]] - peaks[0]) / first
        phase[peaks[-1]:] = len(peaks) - 1 + (frames[peaks[-1]:] - peaks[-1]) / last
        return phase

    def sagittal(self, joint, below):
        """Angle (radians, (frames,)) of the segment from ``joint`` to ``below`` about left,
        from straight down, within half a turn of its circular mean.

        Not unwrapped frame to frame: over a session of thousands of frames, turning and
        stopping, an unwrapped angle collects whole turns and a range cut about its mean
        would then swing the leg by a third of a turn.
        """
        d = self.positions[:, below] - self.positions[:, joint] if below is not None else \
            self.tips[self._label_of(joint)] - self.positions[:, joint]
        angle = np.arctan2(np.einsum("ij,ij->i", d, self.forward), -(d @ self.up))
        mean = np.angle(np.mean(np.exp(1j * angle)))
        return mean + np.angle(np.exp(1j * (angle - mean)))

    def _label_of(self, joint):
        return next(label for label, chain in self.chains.items() if joint in chain)


def _forward(root, up, fps):
    """Per frame the horizontal direction of travel (unit, (frames, 3)), smoothed over 0.5 s."""
    velocity = np.gradient(gaussian_filter1d(root, 0.25 * fps, axis=0), axis=0)
    velocity -= np.outer(velocity @ up, up)
    speed = np.linalg.norm(velocity, axis=1)
    moving = speed > 1e-6 * max(speed.max(), 1e-12)
    if not moving.any():
        velocity[:] = np.cross(up, np.roll(up, 1))
        return velocity / np.linalg.norm(velocity, axis=1, keepdims=True)
    index = np.maximum.accumulate(np.where(moving, np.arange(len(speed)), 0))
    index[: np.argmax(moving)] = np.argmax(moving)
    velocity = velocity[index]
    return velocity / np.linalg.norm(velocity, axis=1, keepdims=True)


def _chain(parents, paw):
    """The limb's joints from the top (a child of a joint with several children) to the paw."""
    children = np.bincount([p for p in parents if p >= 0], minlength=len(parents))
    chain = [paw]
    while parents[chain[-1]] >= 0 and children[parents[chain[-1]]] == 1:
        chain.append(parents[chain[-1]])
    return chain[::-1]


def _window(phase, centre, width):
    """A smooth bump (0..1) of the stride phase around ``centre`` (strides), ``width`` wide."""
    distance = (phase - centre + 0.5) % 1.0 - 0.5
    return np.where(np.abs(distance) < width / 2, np.cos(np.pi * distance / width) ** 2, 0.0)


def over_stride(values, phase, weights=None):
    """Per frame (frames,) the mean of ``values`` (frames,) over the stride around it
    (:func:`stride_around`), weighted by ``weights`` (frames,, all 1 by default).

    A limb's neutral: a condition of the dog changes each stride about that stride's own
    posture, whatever the dog did elsewhere in the session (standing, turning, trotting).
    """
    values = np.asarray(values, dtype=np.float64)
    weights = np.ones_like(values) if weights is None else np.asarray(weights, np.float64)
    low, high = stride_around(phase)
    # integrals from the first frame's start, each frame standing for the unit around it
    edges = np.arange(values.size + 1, dtype=np.float64) - 0.5
    weighted = np.r_[0.0, np.cumsum(weights * values)]
    total = np.r_[0.0, np.cumsum(weights)]
    amount = np.interp(high, edges, total) - np.interp(low, edges, total)
    return (np.interp(high, edges, weighted) - np.interp(low, edges, weighted)) / \
        np.maximum(amount, 1e-9)


def stride_around(phase):
    """For each frame, the (start, end) times (frames, (frames,) each; a frame spans half a
    frame either side) of the stride around it: the times within half a stride of its
    ``phase`` (frames,, strides, increasing). Near a capture's ends it is the first or last
    whole stride (all of a capture that holds less than a stride)."""
    phase = np.asarray(phase, dtype=np.float64)
    frames = np.arange(phase.size, dtype=np.float64)
    first = np.clip(phase - 0.5, phase[0], max(phase[-1] - 1.0, phase[0]))
    low = np.where(first <= phase[0], -0.5, np.interp(first, phase, frames))
    high = np.where(first + 1.0 >= phase[-1], phase.size - 0.5,
                    np.interp(first + 1.0, phase, frames))
    return low, high


def _percentiles_over_stride(values, phase, percentiles):
    """Per frame the ``percentiles`` (k,) of ``values`` (frames,) over the frames of the
    stride around it (:func:`stride_around`), (k, frames)."""
    low, high = stride_around(phase)
    starts = np.ceil(low).astype(int)
    stops = np.maximum(np.floor(high).astype(int) + 1, starts + 1)
    return np.stack([np.percentile(values[a:b], percentiles) for a, b in zip(starts, stops,
                                                                             strict=True)],
                    axis=1)


def _turn(capture, rotations, joint, axis, angle):
    """Turn ``joint``'s segment by ``angle`` (radians, (frames,)) about the body ``axis``."""
    world = Rotation.from_rotvec(axis * angle[:, None])
    parent = capture.bvh.parents[joint]
    if parent < 0:
        rotations[joint] = world * rotations[joint]
    else:
        frame = capture.worlds[parent]
        rotations[joint] = frame.inv() * world * frame * rotations[joint]


def _shifted(rotations, phase, lead):
    """Rotations (frames,) played ``lead`` strides ahead of the limb's phase."""
    frames = np.arange(len(phase), dtype=np.float64)
    times = np.clip(np.interp(phase + lead, phase, frames), 0, len(phase) - 1)
    return Slerp(frames, rotations)(times)


def apply(bvh: ba.Bvh, cond: Condition, paws: dict, up: int = 1) -> ba.Bvh:
    """``bvh`` with ``cond``: the truly affected motion of the same dog, same hierarchy."""
    return apply_timed(bvh, cond, paws, up)[0]


def apply_timed(bvh: ba.Bvh, cond: Condition, paws: dict, up: int = 1) -> tuple:
    """(affected Bvh, its time map): ``times[k]`` (float frames of ``bvh``) is the healthy
    motion's moment that the affected motion's frame ``k`` shows (see :func:`corresponding`)."""
    cap = Capture(bvh, paws, up)
    rotations = list(cap.rotations)
    root = cap.root.copy()
    for label in ("LH", "RH"):
        top, middle = cap.chains[label][0], cap.chains[label][1]
        theta = cap.sagittal(top, middle)
        neutral = over_stride(theta, cap.phase[label])
        _turn(cap, rotations, top, cap.left, (cond.hip_range - 1) * (theta - neutral))
        side = 1.0 if label == "LH" else -1.0
        _turn(cap, rotations, top, cap.forward,
              np.full(bvh.frames, -side * np.radians(cond.hind_narrow_deg)))
    reference = cap.phase["LH"]
    root += np.outer(np.full(bvh.frames, cond.pelvis_rise * cap.leg), cap.up)
    trunk = np.radians(cond.pitch_deg) * np.ones(bvh.frames)
    _turn(cap, rotations, 0, cap.left, trunk)
    _turn(cap, rotations, 0, cap.forward,
          np.radians(cond.sway_deg) * np.sin(2 * np.pi * reference))
    if cond.lame:
        _lame(cap, rotations, cond)
    for label in ("LF", "RF"):
        window = _window(cap.phase[label], 0.8, 0.4)
        chain = cap.chains[label]
        for joint in chain[1:3]:
            _turn(cap, rotations, joint, cap.left,
                  np.radians(cond.front_path_deg) * window * (1 if joint == chain[1] else -1))
        side = 1.0 if label == "LF" else -1.0
        _turn(cap, rotations, chain[0], cap.forward,
              side * np.radians(cond.front_wide_deg) * window)
    affected = _planted(ba.with_motion(bvh, rotations, root), cap, cond)
    times = _retiming(bvh.frames, reference, cond)
    return _retimed(affected, times), times


def _planted(affected, healthy, cond):
    """``affected`` (frame for frame with the ``healthy`` Capture) with each paw on the floor
    through its stance, as the healthy paw is: a raised pelvis, a pitched trunk or a hip's
    cut range would otherwise leave a paw hovering or sunk while it carries the body.

    Each stance frame of a paw (its healthy tip within the lowest 25 % of its height range;
    the lame limb's at its own, earlier, phase), blended in and out over 0.05 s, gets the
    healthy tip's height back: the limb's middle joint bends or straightens to the new
    distance from the limb's top, and the top turns the tip onto it.
    """
    cap = Capture(affected, {label: affected.joints[j] for label, j in healthy.paws.items()},
                  int(np.argmax(healthy.up)))
    rotations = list(cap.rotations)
    frames = np.arange(affected.frames, dtype=np.float64)
    for label in PAW_LABELS:
        healthy_height = healthy.tips[label] @ healthy.up
        if label == cond.lame:
            phase = healthy.phase[label]
            moment = np.clip(np.interp(phase + cond.early, phase, frames), 0, frames[-1])
            healthy_height = np.interp(moment, frames, healthy_height)
        low, high = _percentiles_over_stride(healthy_height, healthy.phase[label], [1, 99])
        stance = (healthy_height <= low + 0.25 * (high - low)).astype(np.float64)
        weight = np.clip(gaussian_filter1d(stance, 0.05 * affected.fps), 0, 1) * stance.max()
        tip = cap.tips[label]
        lift = weight * (healthy_height - tip @ cap.up)
        top, middle = cap.chains[label][0], cap.chains[label][1]
        _reach(cap, rotations, top, middle, tip, tip + np.outer(lift, cap.up))
    return ba.with_motion(affected, rotations, cap.root)


def _reach(cap, rotations, top, middle, tip, goal):
    """Turn joints ``top`` and ``middle`` so that ``tip`` (frames, 3) comes to ``goal``:
    ``middle`` bends in the limb's plane to the goal's distance from ``top``, then ``top``
    turns the tip onto the goal."""
    hip, knee = cap.positions[:, top], cap.positions[:, middle]
    upper, lower = hip - knee, tip - knee
    l1, l2 = np.linalg.norm(upper, axis=1), np.linalg.norm(lower, axis=1)
    normal = np.cross(upper, lower)
    normal /= np.maximum(np.linalg.norm(normal, axis=1, keepdims=True), 1e-12)

    def inner(distance):
        return np.arccos(np.clip((l1 ** 2 + l2 ** 2 - distance ** 2) / (2 * l1 * l2), -1, 1))

    bend = inner(np.linalg.norm(goal - hip, axis=1)) - inner(np.linalg.norm(tip - hip, axis=1))
    _turn(cap, rotations, middle, normal, bend)
    reached = knee + Rotation.from_rotvec(normal * bend[:, None]).apply(lower) - hip
    wanted = goal - hip
    axis = np.cross(reached, wanted)
    sine = np.linalg.norm(axis, axis=1)
    angle = np.arctan2(sine, np.einsum("ij,ij->i", reached, wanted))
    _turn(cap, rotations, top, axis / np.maximum(sine, 1e-12)[:, None], angle)


def _lame(cap, rotations, cond):
    """The lame limb: ahead in phase, shorter and stiffer swing, the pelvis hiked towards it."""
    label = cond.lame
    chain = cap.chains[label]
    phase = cap.phase[label]
    for joint in chain:
        rotations[joint] = _shifted(rotations[joint], phase, cond.early)
    swing = _window(phase, 0.8, 0.45)
    stance = _window(phase, 0.3, 0.6)
    for k, joint in enumerate(chain[:3]):
        below = chain[k + 1] if k + 1 < len(chain) else None
        theta = cap.sagittal(joint, below)
        if k > 0:
            theta = theta - cap.sagittal(chain[k - 1], joint)
        factor = cond.swing_short if k == 0 else cond.swing_stiff
        in_stance = over_stride(theta, phase, stance)
        _turn(cap, rotations, joint, cap.left, (factor - 1) * (theta - in_stance) * swing)
    side = 1.0 if label.startswith("L") else -1.0
    _turn(cap, rotations, 0, cap.forward, side * np.radians(cond.hike_deg) * stance)


def _retiming(count, phase, cond):
    """Source times (float frames, (out frames,)) of the affected frames: each stride
    ``slower`` times as long, time hurried and lingered inside it (``phase``: (count,)).

    The affected clock runs on both sides of the healthy one's first frame as far as the
    healthy frames reach: the affected motion shows every healthy frame, from the first to
    the last, however the rhythm hurries the stride it starts and ends in.
    """
    frames = np.arange(count, dtype=np.float64)
    per_frame = float(np.median(np.diff(phase)))  # strides
    margin = int(np.ceil(cond.slower / per_frame)) + 2  # more than a stride of frames
    clock = np.arange(-margin, int(np.floor((count - 1) * cond.slower)) + margin + 1)
    healthy = clock / cond.slower
    source_phase = np.interp(healthy, frames, phase)
    source_phase += np.where(healthy < 0, healthy, 0) * (phase[1] - phase[0])
    source_phase += np.where(healthy > count - 1, healthy - (count - 1), 0) * \
        (phase[-1] - phase[-2])
    warped = source_phase + cond.hurry / (2 * np.pi) * np.sin(2 * np.pi * source_phase)
    inside = (warped >= phase[0]) & (warped <= phase[-1])
    return np.interp(warped[inside], phase, frames)


def corresponding(times, start, stop):
    """The affected frames (start, stop), a slice, that show the healthy frames ``start`` to
    ``stop - 1``, through the time map ``times`` of :func:`apply_timed`."""
    frames = np.arange(len(times), dtype=np.float64)
    first, last = np.interp([start, stop - 1], times, frames)
    return int(round(first)), int(round(last)) + 1


def _retimed(bvh, times):
    """``bvh`` played at ``times`` (float frames, (out frames,))."""
    frames = np.arange(bvh.frames, dtype=np.float64)
    rotations = [Slerp(frames, r)(times) for r in ba.local_rotations(bvh)]
    root = ba.root_positions(bvh)
    root = np.stack([np.interp(times, frames, root[:, k]) for k in range(3)], axis=1)
    return ba.with_motion(bvh, rotations, root)


def parse_paws(text):
    """``LH=bone,LF=bone,RH=bone,RF=bone`` as a dict."""
    pairs = dict(item.split("=", 1) for item in text.split(",") if item.strip())
    return {label: pairs[label].strip() for label in PAW_LABELS}


def paws_of(bvh: ba.Bvh) -> dict:
    """The paw joints of the canine rig or of the shared real dog's rig, by name."""
    for paws in (CANINE_PAWS, BVH_DOG_PAWS):
        if all(name in bvh.joints for name in paws.values()):
            return dict(paws)
    raise ValueError("name the paws: the rig has neither the canine nor the shared dog's names")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("source", type=Path)
    parser.add_argument("out", type=Path)
    parser.add_argument("condition", choices=sorted(CONDITIONS))
    parser.add_argument("--paws", default="")
    args = parser.parse_args(argv)
    bvh = ba.read(args.source)
    paws = parse_paws(args.paws) if args.paws else paws_of(bvh)
    ba.write(apply(bvh, CONDITIONS[args.condition], paws), args.out)
    print(args.out)


if __name__ == "__main__":
    main()
