"""Captures in: C3D marker files read (and B' written) and rebuilt into a skeleton's motion.

Takes a C3D file (any unit, axis, rate, gaps; the canine marker set of the thesis's appendix
B) and gives a ``MarkerCapture`` (markers in metres, labels, rate, events, measurements), and
from it a :class:`~gait_analogy.motion.Motion` of the 23-joint canine skeleton (joint centres,
then the whole skeleton fitted to all markers); carries a capture's markers onto another
animated skeleton. The header and parameters are read in pure Python; ezc3d, where needed,
runs in a child process so that a file that kills it cannot kill Blender.
"""
