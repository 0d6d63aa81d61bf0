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

from ..motion import Motion
from . import timewarp


def align_limbs(affected: np.ndarray, healthy: np.ndarray, motion: Motion, limbs,
                max_slope: int = 2) -> tuple:
    """A' onto A on the whole pose and limb by limb, searched together (the limbs in bands
    around the whole pose's alignment, :func:`timewarp.align_all`).

    ``affected`` and ``healthy`` are the pose features (frames, dofs) of A' and A in
    ``motion``'s DOF order; ``limbs`` the joint names of each limb, top to paw. Returns the
    whole pose's :class:`timewarp.Alignment` and, for each limb with rotations, A''s frame at
    each of A's frames (frames_A,) by that limb.
    """
    limb_columns = [[motion.index(f"{joint}.rot_{axis}") for joint in limb for axis in "xyz"
                     if f"{joint}.rot_{axis}" in motion.dof_names] for limb in limbs]
    pairs = [(affected, healthy)] + [(affected[:, columns], healthy[:, columns])
                                     for columns in limb_columns if columns]
    whole, *by_limb = timewarp.align_all(pairs, max_slope=max_slope, guide=0)
    return whole, [timewarp.refine(source, target, alignment)
                   for (source, target), alignment in zip(pairs[1:], by_limb, strict=True)]


def shared_rhythm(whole: np.ndarray, by_limb: list) -> np.ndarray:
    """A''s frame at each of A's frames (frames_A,) as A's limbs share it: the median per frame
    of the limbs' alignments and the whole pose's (``whole``, (frames_A,)), as a fifth, kept
    non-decreasing (:func:`align_limbs` gives them)."""
    return np.maximum.accumulate(np.median([np.asarray(whole, dtype=np.float64), *by_limb],
                                           axis=0))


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
