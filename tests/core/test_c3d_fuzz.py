"""Mutated and truncated copies of real C3D files: the host survives every one of them.

Each copy gives a MarkerCapture or a GaitAnalogyError naming the file; anything else (another
exception, a dead test process) fails. The reads run two at a time (those of ezc3d start a
child process).
"""

from collections import Counter
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from gait_analogy import GaitAnalogyError
from gait_analogy.capture.c3d_file import MarkerCapture, read_c3d
from tests.conftest import SHARED

CORPUS = SHARED / "c3d-corpus"
SOURCES = ["c3d-org/Eb015pr.c3d", "c3d-org/Eb015pi.c3d", "c3d-org/Eb015vr.c3d",
           "c3d-org/Eb015si.c3d", "c3d-org/gait-raw.c3d", "c3d-org/Dance.c3d",
           "ezc3d-testfiles/Optotrak.c3d", "ezc3d-testfiles/FP_Type3.c3d"]
COPIES = 320


def mutate(data, rng):
    """One of: bytes flipped in the first 4 KiB, a truncation, a 512-byte block overwritten,
    or a header word set to an extreme value."""
    data = bytearray(data)
    kind = rng.integers(4)
    if kind == 0:
        for offset in rng.integers(0, min(4096, len(data)), rng.integers(1, 9)):
            data[offset] ^= 1 << int(rng.integers(8))
    elif kind == 1:
        del data[int(rng.integers(0, len(data))):]
    elif kind == 2:
        block = int(rng.integers(0, len(data) // 512))
        data[512 * block: 512 * block + 512] = rng.bytes(512)
    else:
        word = int(rng.choice([1, 2, 3, 4, 5, 9]))  # counts, frame numbers, data block
        data[2 * word: 2 * word + 2] = rng.choice([0, 1, 0x7FFF, 0xFFFF]).item().to_bytes(2,
                                                                                      "little")
    return bytes(data)


def read(path):
    try:
        return read_c3d(path)
    except GaitAnalogyError as error:
        return error


@pytest.mark.shared_data("c3d-corpus")
def test_every_mutated_file_gives_a_capture_or_a_clear_error(tmp_path):
    rng = np.random.default_rng(20261212)
    originals = [(CORPUS / name).read_bytes() for name in SOURCES]
    paths = []
    for i in range(COPIES):
        path = tmp_path / f"mutant{i:03d}.c3d"
        path.write_bytes(mutate(originals[i % len(originals)], rng))
        paths.append(path)
    with ThreadPoolExecutor(max_workers=2) as pool:
        results = list(pool.map(read, paths))
    outcome = Counter()
    for path, result in zip(paths, results, strict=True):
        if isinstance(result, GaitAnalogyError):
            assert str(path) in str(result), result
            outcome["error"] += 1
            outcome["reader killed by a signal"] += "killed by" in str(result)
            continue
        assert isinstance(result, MarkerCapture), result
        frames, markers, _ = result.positions.shape
        assert len(result.labels) == len(set(result.labels)) == markers
        assert result.rate > 0
        finite = np.isfinite(result.positions)
        assert (finite.all(axis=2) | ~finite.any(axis=2)).all()  # a gap loses all 3 axes
        outcome[result.reader] += 1
    print(f"{COPIES} mutated files: {dict(outcome)}")
    assert outcome["ezc3d"] + outcome["python"] + outcome["error"] == COPIES
    # the mutations reach both readers and the error path
    assert outcome["ezc3d"] > 0 and outcome["python"] > 0 and outcome["error"] > 0
