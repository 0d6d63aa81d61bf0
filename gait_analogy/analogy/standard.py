"""A "standard" motion of one condition from several captures (thesis sec. 5.3, future work).

The captures are aligned in time to the one of median length, their curves (in pose space
about its mean pose) warped onto it and averaged, and the average played back on the mean
clock: frame j of the reference is placed at the mean, over the captures, of the times its
corresponding frames occur. The standard therefore has the captures' mean pose and rhythm.
"""

import numpy as np

from ..errors import GaitAnalogyError
from ..motion import Motion, analysed_together, from_analysis_space
from . import pose_space, timewarp


def standard(motions: list, /, *, max_slope: int = 2) -> Motion:
    """The standard of ``motions`` (Motions with the same DOFs), at the reference's frame rate."""
    if not motions:
        raise GaitAnalogyError("a standard needs at least one motion")
    analysed = analysed_together(*motions)
    order = np.argsort([m.duration for m, _ in analysed])
    reference, travel = analysed[order[len(order) // 2]]
    mean_pose = pose_space.reference(reference)
    analysed = [(pose_space.to_pose_space(m, mean_pose), t) for m, t in analysed]
    reference = pose_space.to_pose_space(reference, mean_pose)
    reference_features = pose_space.features(reference)
    warped, clocks = [], []
    for motion, _ in analysed:
        alignment = timewarp.align(pose_space.features(motion), reference_features,
                                   max_slope=max_slope)
        warped.append(timewarp.warp(motion.values, alignment))
        clocks.append(alignment.source_time / motion.fps)
    mean_values = np.mean(warped, axis=0)
    mean_clock = np.mean(clocks, axis=0)
    mean_clock = timewarp.limit_slope(mean_clock * reference.fps, max_slope)
    frames = timewarp.invert(mean_clock - mean_clock[0])
    result = reference.with_values(timewarp.resample(mean_values, frames))
    return from_analysis_space(pose_space.from_pose_space(result, mean_pose), travel)
