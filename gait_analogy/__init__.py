"""The bpy-free core of Gait Analogy: motions, time alignment, the analogy, gait figures.

Nothing in this package imports bpy; it runs in plain Python with numpy and scipy.
"""

from .errors import GaitAnalogyError

__all__ = ["GaitAnalogyError"]
