"""numpy's BLAS kept to one thread while the product's own array work runs inside Blender.

The synthesis's matrix products (the alignments' distances, the fits) are too small for
OpenBLAS's threads to pay off: on two cores they made the synthesis's core 0.2 s slower in
wall time and doubled its processor time, its threads spinning beside the products and
beside Blender's own threads after them. Blender gives a script no setting for this, and
``OPENBLAS_NUM_THREADS`` is read only when numpy is first imported, at Blender's start. The
OpenBLAS that numpy's wheel ships (in ``numpy.libs`` or ``numpy/.dylibs``) is told through
its own ``openblas_set_num_threads``; a numpy built on another BLAS is left as it is.
"""

import contextlib
import ctypes
from pathlib import Path

import numpy as np

# the setter and getter of each OpenBLAS build numpy's wheels ship: the reference names, the
# 64-bit-integer build of numpy 1.26, that of scipy-openblas in numpy 2
_SYMBOLS = ("openblas{}", "openblas{}64_", "scipy_openblas{}64_", "scipy_openblas{}")


@contextlib.contextmanager
def one_thread():
    """Within the block numpy's OpenBLAS uses one thread; its count is set back after."""
    controls = _controls()
    counts = [get() for _, get in controls]
    for set_threads, _ in controls:
        set_threads(1)
    try:
        yield
    finally:
        for (set_threads, _), count in zip(controls, counts, strict=True):
            set_threads(count)


def _controls():
    """(set, get) of the number of threads of each OpenBLAS numpy's wheel ships; none where
    numpy ships none (another BLAS, or one of the system's that is not touched)."""
    package = Path(np.__file__).parent
    found = []
    for path in sorted([*package.parent.glob("numpy.libs/*openblas*"),
                        *package.glob(".dylibs/*openblas*")]):
        try:
            library = ctypes.CDLL(str(path))
        except OSError:
            continue
        for pattern in _SYMBOLS:
            setter = getattr(library, pattern.format("_set_num_threads"), None)
            getter = getattr(library, pattern.format("_get_num_threads"), None)
            if setter is not None and getter is not None:
                setter.argtypes, getter.restype = [ctypes.c_int], ctypes.c_int
                found.append((setter, getter))
                break
    return found
