"""The bpy-free core of Gait Analogy, by stage: captures in, gait analysis, the analogy.

- :mod:`.capture`: C3D files read and written, markers rebuilt into a skeleton's motion;
- :mod:`.gait`: paws, footfalls, gaits, strides, gait figures and the report of one motion;
- :mod:`.analogy`: time alignment, pose space, the fit and its transfer onto B, timing;
- at the top, what every stage shares: :mod:`.motion` (a skeleton's DOF curves),
  :mod:`.skeleton` (hierarchy and forward kinematics), :mod:`.quaternions`,
  :mod:`.frame_curves` (smoothing, splines), :mod:`.units` (a BVH file's unit),
  :mod:`.body` (a preview body's geometry) and :mod:`.errors`.

Nothing in this package imports bpy; it runs in plain Python with numpy and scipy.
"""

from .errors import GaitAnalogyError

__all__ = ["GaitAnalogyError"]
