"""The gait analysis and the footskate cleanup on the shared real dog captures.

For each BVH in ``../shared/dog-captures`` (centimetres, imported with Blender's importer at
0.01): the paws found, the gait named with its duty factors and lags, the frames used and why,
then the footskate cleanup's paw sliding before and after by a measure that needs no contact
detector (each paw tip's mean horizontal speed over the runs of frames within the lowest 10 %
of its height range), the largest frame-to-frame change of a knee or elbow angle before and
after (the largest over the four limbs, then each limb's), and the cleanup's wall-clock and
processor seconds.

    .venv/bin/python benchmarks/real_dogs.py [FILE.bvh ...]
"""

import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
import batch  # noqa: E402
from tests.blender.real_dogs import CAPTURES, import_centimetre_bvh, low_sliding  # noqa: E402


def main(paths):
    batch.load_extension()
    import bpy
    from gait_analogy_extension.scene import footskate, gaits

    for path in paths:
        batch.empty_scene()
        obj = import_centimetre_bvh(path)
        gait = gaits.analyse(obj)
        bones = [gait.names[gait.paws[p]].removesuffix(".tail") for p in ("LH", "LF", "RH", "RF")]
        print(f"{path.name}: {gait.footfalls.frames} frames; paws LH LF RH RF = {' '.join(bones)}")
        print(f"  {gait.pattern.describe()}; {gait.pattern.strides} strides measured")
        print(f"  {gait.why}")
        before = low_sliding(obj, bones)
        start, processor = time.perf_counter(), time.process_time()
        result = footskate.clean_footskate(bpy.context, obj)
        seconds = time.perf_counter() - start
        processor = time.process_time() - processor
        after = low_sliding(obj, bones)
        print(f"  cleanup: {result.summary()}")
        steps = ", ".join(f"{paw} {result.steps_before[paw]:.1f} -> "
                          f"{result.steps_after[paw]:.1f}" for paw in bones)
        print(f"  sliding in the lowest 10 %: {100 * before:.1f} -> {100 * after:.1f} cm/s "
              f"({1 - after / before:.0%} less); largest knee/elbow step {result.pop_before:.1f}"
              f" -> {result.pop_after:.1f} deg/frame ({steps}); {seconds:.1f} s "
              f"({processor:.1f} s processor)")


if __name__ == "__main__":
    chosen = [Path(p) for p in sys.argv[1:]] or sorted(CAPTURES.glob("*.bvh"))
    main(chosen)
