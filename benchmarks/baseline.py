"""The plain thesis method on BVH files, as the baseline for every accuracy figure.

Playle (2014) sec. 3 as printed, with only the corrections the thesis itself needs to work
(the fit in the direction A -> A', unit-free weights; ``gait_analogy.analogy.fit.fit``):

- curves are the file's channels as it has them: the root's position channels (file units,
  scaled by the ratio of the skeletons' sizes, sec. 3.2) and every joint's Euler channels in
  the file's order, unwrapped;
- one slope-limited alignment per pair on all rotation channels (degrees), every channel
  warped with it (``timewarp.align`` and ``timewarp.warp``);
- the per-DOF fit a(t), b(t) and its transform, the timing as a DOF and its inversion;
- no heading, stride or unit handling, no cut to corresponding phases.

    python benchmarks/baseline.py A.bvh A_prime.bvh B.bvh OUT.bvh
"""

import argparse
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from gait_analogy.analogy import (
    fit,  # noqa: E402
    timewarp,
)
from gait_analogy.analogy import timing as analogy_timing  # noqa: E402
from tools import bvh_arrays as ba  # noqa: E402

THESIS_WEIGHTS = fit.Weights()


def _size(bvh: ba.Bvh) -> float:
    return float(np.linalg.norm(bvh.offsets[1:], axis=1).sum())


def _rotation_columns(bvh: ba.Bvh) -> np.ndarray:
    names = [name for chans in bvh.channels for name in chans]
    return np.array([name in ba.ROTATION_CHANNELS for name in names])


def _curves(bvh: ba.Bvh, scale: float) -> np.ndarray:
    rotation = _rotation_columns(bvh)
    values = bvh.data.copy()
    values[:, rotation] = np.unwrap(values[:, rotation], period=360.0, axis=0)
    values[:, ~rotation] *= scale
    return values


def plain_analogy(healthy: ba.Bvh, affected: ba.Bvh, target: ba.Bvh, /, *,
                  weights: fit.Weights = THESIS_WEIGHTS, max_slope: int = 2) -> ba.Bvh:
    """B' from A, A', B (same hierarchy and channels) by the plain method; B's hierarchy."""
    scale = _size(target) / _size(healthy)
    a, a2, b = _curves(healthy, scale), _curves(affected, scale), _curves(target, 1.0)
    rotation = _rotation_columns(target)
    to_a = timewarp.align(a[:, rotation], b[:, rotation], max_slope=max_slope)
    to_a2 = timewarp.align(a2[:, rotation], b[:, rotation], max_slope=max_slope)
    fps = target.fps
    fitted = fit.fit(timewarp.warp(a, to_a), timewarp.warp(a2, to_a2), weights=weights,
                         fps=fps)
    aligned = fitted.apply(b)
    timing = analogy_timing.retime(to_a.source_time / healthy.fps, to_a2.source_time / affected.fps,
                            fps=fps, weights=weights, max_slope=max_slope)
    return replace(target, data=timewarp.resample(aligned, timewarp.invert(timing)))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    for name in ("healthy", "affected", "target", "out"):
        parser.add_argument(name, type=Path)
    args = parser.parse_args(argv)
    result = plain_analogy(ba.read(args.healthy), ba.read(args.affected), ba.read(args.target))
    print(ba.write(result, args.out))


if __name__ == "__main__":
    main()
