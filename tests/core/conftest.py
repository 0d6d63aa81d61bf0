"""Synthetic dogs shared by the core tests (made once per session: they are pure functions)."""

import pytest

from gait_analogy import synthetic


@pytest.fixture(scope="session")
def labrador():
    return synthetic.walk(synthetic.breed("labrador"), strides=3)


@pytest.fixture(scope="session")
def shepherd():
    return synthetic.walk(synthetic.breed("german_shepherd"), strides=3)


@pytest.fixture(scope="session")
def golden():
    return synthetic.walk(synthetic.breed("golden_retriever"), strides=3)
