"""numpy's OpenBLAS keeps to one thread while the synthesis runs, and gets its count back."""

import numpy as np
import pytest
from gait_analogy_extension.scene import blas_threads


def _counts(controls):
    return [get() for _, get in controls]


def test_one_thread_within_and_the_count_before_after_even_on_an_error():
    controls = blas_threads._controls()
    assert controls, "numpy's wheel ships OpenBLAS on this machine"
    for set_threads, _ in controls:
        set_threads(2)
    with blas_threads.one_thread():
        assert _counts(controls) == [1] * len(controls)
        product = np.ones((300, 300)) @ np.ones((300, 300))
    assert product[0, 0] == 300.0
    assert _counts(controls) == [2] * len(controls)
    with pytest.raises(ValueError), blas_threads.one_thread():
        np.ones(3) @ np.ones(4)  # shapes that do not match
    assert _counts(controls) == [2] * len(controls)
