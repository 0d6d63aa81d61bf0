"""Benchmark of the analogy core: alignment, fit, timing and inverse for 78 DOFs.

    python benchmarks/analogy_core.py [FRAMES ...]

For each size (frames per motion; default 300, 1,000, 3,000 and 10,000) it makes a Labrador,
a Labrador with hip dysplasia and a German Shepherd walking that long, padded from the
skeleton's 72 DOFs to the thesis's 78 with six more moving curves, and prints the seconds
(the least of three runs) and the peak memory (numpy allocations, via tracemalloc, in a run of
its own: tracing slows the code it measures) of the whole synthesis, of one alignment alone,
and of the a(t), b(t) fit alone, then each size's synthesis time over the one before it, so
the growth with frames is visible. Goals: 10,000 frames under 1 s, and at most 4 times the
time at 3,000 frames.
"""

import sys
import time
import tracemalloc
from functools import partial
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from gait_analogy import analogy, synthetic, timewarp  # noqa: E402
from gait_analogy.motion import Motion, pose_features  # noqa: E402

FPS = 60.0
EXTRA = tuple(f"scapula_{side}.loc_{axis}" for side in "LR" for axis in "xyz")


def dog(name, frames, condition=None):
    """A walk of about ``frames`` frames with 78 DOFs."""
    breed = synthetic.breed(name)
    motion = synthetic.walk(breed, strides=frames / FPS * breed.stride_frequency, fps=FPS)
    if condition:
        motion = synthetic.apply_condition(motion, synthetic.condition(condition), breed)
    t = np.arange(motion.frames)[:, None] / FPS
    extra = 0.01 * np.sin(2 * np.pi * breed.stride_frequency * t + np.arange(6))
    return Motion(np.hstack([motion.values, extra]), motion.dof_names + EXTRA, fps=FPS)


def measure(function, repeat=3):
    """(result, least seconds of ``repeat`` calls, peak MiB of one more traced call)."""
    seconds = []
    for _ in range(repeat):
        start = time.perf_counter()
        result = function()
        seconds.append(time.perf_counter() - start)
    tracemalloc.start()
    function()
    peak = tracemalloc.get_traced_memory()[1] / 2**20
    tracemalloc.stop()
    return result, min(seconds), peak


def main(sizes):
    print(f"{'frames':>7} {'DOFs':>5} | {'synthesis s':>11} {'MiB':>7} {'growth':>6} | "
          f"{'align s':>8} {'MiB':>7} | {'fit s':>7} {'MiB':>6} | {'B frames':>8}")
    previous = None
    for frames in sizes:
        healthy = dog("labrador", frames)
        affected = dog("labrador", frames, "hip_dysplasia")
        target = dog("german_shepherd", frames)
        result, total, total_mb = measure(partial(analogy.synthesize, healthy, affected, target))
        _, align_s, align_mb = measure(
            partial(timewarp.align, pose_features(healthy), pose_features(target))
        )
        _, fit_s, fit_mb = measure(
            partial(analogy.fit, result.warped_healthy, result.warped_affected, fps=FPS)
        )
        growth = f"{total / previous:>5.2f}x" if previous else f"{'':>6}"
        previous = total
        print(f"{target.frames:>7} {target.values.shape[1]:>5} | {total:>11.3f} {total_mb:>7.1f} "
              f"{growth} | {align_s:>8.3f} {align_mb:>7.1f} | {fit_s:>7.3f} {fit_mb:>6.1f} | "
              f"{result.motion.frames:>8}")


if __name__ == "__main__":
    main([int(a) for a in sys.argv[1:]] or [300, 1000, 3000, 10000])
