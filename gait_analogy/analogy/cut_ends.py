"""Where a cut of one dog's motion starts and ends, to a part of a frame: at the poses of the
same dog's motion cut before (A' at A's first and last poses).

Poses are compared by the joints' curves (rotations in degrees, unwrapped; the root's own
channels left out, so that the room, the heading and the travel do not count), each relative
to its own mean and spread over the stride around: where each joint is in its own cycle,
whatever a condition does to its range. A few frames either side are compared too, so that
one noisy frame does not decide.
"""

import numpy as np

from ..motion import Motion, unwrap_rotations
from .timewarp import resample

_NEAR = 0.2  # strides: how far an end may move
_SIDE = 3  # frames either side of an end compared with those of the other motion's end
_FLOOR_DEG = 1.0  # degrees added to each curve's spread (a joint that hardly moves)
_ALIKE = 1.25  # an end moves only to poses this many times closer than its own


def matching_frame(motion: Motion, frame: int, like: Motion, like_frame: int,
                   period: int) -> float:
    """The (fractional) frame within a fifth of a stride of ``frame`` at which ``motion``'s
    pose is most like ``like``'s at ``like_frame``: two motions of one dog, ``period`` its
    stride (frames). The frames around (3 either side) are compared with those around
    ``like_frame``; the best whole frame is refined to a part of a frame by a parabola
    through its neighbours' distances."""
    have, want = _relative(motion, frame, period), _relative(like, like_frame, period)
    radius = max(1, int(round(_NEAR * period)))
    frame = int(np.clip(frame, 0, motion.frames - 1))
    candidates = np.arange(max(frame - radius, 0), min(frame + radius, motion.frames - 1) + 1)
    sides = np.arange(-_SIDE, _SIDE + 1)
    sides = sides[(like_frame + sides >= 0) & (like_frame + sides < like.frames)]
    unlike = np.array([_unlike(have, f + sides, want[like_frame + sides]) for f in candidates])
    k = int(np.argmin(unlike))
    if unlike[frame - candidates[0]] <= _ALIKE * unlike[k]:
        return float(frame)  # within what the poses of a noisy capture can tell
    if 0 < k < len(candidates) - 1:
        before, at, after = unlike[k - 1:k + 2]
        curvature = before - 2 * at + after
        if curvature > 0:
            return float(candidates[k] + 0.5 * (before - after) / curvature)
    return float(candidates[k])


def _unlike(have, frames, wanted):
    """Mean squared distance of the curves ``have`` at ``frames`` (those inside it) from
    ``wanted`` (len(frames), curves)."""
    inside = (frames >= 0) & (frames < len(have))
    return float(np.mean(np.sum((have[frames[inside]] - wanted[inside]) ** 2, axis=-1)))


def _relative(motion, frame, period):
    """(frames, curves) of ``motion``'s joints (not its root), each relative to its mean and
    spread over the stride around ``frame``."""
    values = unwrap_rotations(motion).values
    keep = [k for k, name in enumerate(motion.dof_names)
            if not name.startswith(f"{motion.root}.")]
    curves = values[:, keep]
    a = int(np.clip(frame - period // 2, 0, max(motion.frames - 1 - period, 0)))
    stride = curves[a:a + period + 1]
    return (curves - stride.mean(axis=0)) / (stride.std(axis=0) + _FLOOR_DEG)


def cut_between(motion: Motion, start: float, end: float) -> Motion:
    """``motion`` from fractional frame ``start`` to ``end`` (both included), resampled to
    ``round(end - start) + 1`` frames evenly between them (its curves' cubic spline, rotations
    unwrapped): a cut that starts and ends between frames."""
    count = max(int(round(end - start)) + 1, 2)
    low = max(int(np.floor(start)) - 2, 0)
    high = min(int(np.ceil(end)) + 3, motion.frames)
    part = unwrap_rotations(motion.crop(low, high)).values
    return motion.with_values(resample(part, np.linspace(start, end, count) - low))
