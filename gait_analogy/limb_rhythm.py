"""A''s rhythm as its limbs share it: one limb that changes its own timing is a change of that
limb's motion, not of the dog's rhythm.

A lame dog's lame limb swings early; aligned on the whole pose, A' onto A follows that limb
part of the way and the rhythm carried to B is off by a part of its lead. Aligned limb by limb
(each limb's rotation DOFs alone), every limb gives A''s frame at each of A's frames; the
median per frame of the four and of the whole pose's is the rhythm the sound limbs keep. The
limbs and the joints they hang from (the trunk, the root) are compared with A' at that rhythm;
the parts that hang from the trunk alone (head, neck, tail) are not locked to the stride and
keep the whole-pose alignment.
"""

import numpy as np

from . import timewarp
from .motion import Motion


def shared_rhythm(affected: np.ndarray, healthy: np.ndarray, motion: Motion, limbs,
                  whole: np.ndarray, max_slope: int = 2,
                  around: timewarp.Alignment | None = None) -> np.ndarray:
    """A''s frame at each of A's frames (frames_A,) as A's limbs share it.

    ``affected`` and ``healthy`` are the pose features (frames, dofs) of A' and A in
    ``motion``'s DOF order; ``limbs`` the joint names of each limb, top to paw; ``whole``
    (frames_A,) the alignment on the whole pose, which takes part in the median as a fifth.
    The limbs are aligned together (:func:`timewarp.align_all`), on long motions within a band
    around ``around``, the whole pose's alignment, where given.
    """
    limb_columns = [[motion.index(f"{joint}.rot_{axis}") for joint in limb for axis in "xyz"
                     if f"{joint}.rot_{axis}" in motion.dof_names] for limb in limbs]
    pairs = [(affected[:, columns], healthy[:, columns]) for columns in limb_columns if columns]
    alignments = timewarp.align_all(pairs, max_slope=max_slope, around=around) if pairs else []
    times = [np.asarray(whole, dtype=np.float64)] + [
        timewarp.refine(source, target, alignment)
        for (source, target), alignment in zip(pairs, alignments, strict=True)]
    return np.maximum.accumulate(np.median(times, axis=0))


def carried_by_limbs(motion: Motion, limbs) -> np.ndarray:
    """Boolean (dofs,): the DOFs of the limbs and of every joint they hang from (trunk, root)."""
    parents = dict(motion.joint_parents)
    joints = {motion.root}
    for limb in limbs:
        joints.update(limb)
        joint = parents.get(limb[0], "")
        while joint:
            joints.add(joint)
            joint = parents.get(joint, "")
    return np.array([name.rsplit(".", 1)[0] in joints for name in motion.dof_names])
