"""End-to-end tests: batch.py in a subprocess, exactly as users call it."""

import subprocess
import sys

import pytest

import batch

batch.load_extension()  # to read results back in this process

SAMPLES = batch.ROOT / "samples"


def batch_runner(*args, timeout=300):
    """Run ``batch.py`` with ``args`` in a subprocess; the CompletedProcess."""
    return subprocess.run([sys.executable, str(batch.ROOT / "batch.py"), *map(str, args)],
                          capture_output=True, text=True, timeout=timeout)


@pytest.fixture
def run_batch():
    return batch_runner
