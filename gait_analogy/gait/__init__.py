"""Gait analysis of one motion on any quadruped rig, and the report of an analogy's motions.

Takes a skeleton's points over frames (bone heads and paw tips, metres, Z up) and its frame
rate, and gives the paws, head, pelvis and trunk (found by structure and motion), footfalls
(the one contact detector), the gait's name, strides, steady stretches and stride phase,
frame ranges matched between motions, joint angles, gait figures (speed, stride length,
cadence, duty factors, range of motion), symmetry, the footskate cleanup's plants, and the
report of A, A', B and B' as JSON, PNG and PDF.
"""
