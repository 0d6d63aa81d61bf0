"""The motion analogy A : A' :: B : B' in space and in timing.

Takes the motions of A, A' and B (:class:`~gait_analogy.motion.Motion`, the same DOFs) and
their stride phases, and gives B': time alignment curves (slope-limited, monotone), pose space
about a subject's mean pose, the per-DOF fit of A' on A and its transfer onto B, the root's
change as a turn in the body's axes, A''s rhythm as its limbs share it, the timing, where a
cut of A' starts and ends at A's poses, and a "standard" motion averaged from several captures.
"""
