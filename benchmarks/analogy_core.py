"""Benchmark of the analogy core: alignment, fit, timing and inverse for 78 DOFs.

    python benchmarks/analogy_core.py [FRAMES ...]
    python benchmarks/analogy_core.py --stages [FRAMES]

For each size (frames per motion; default 300, 1,000, 3,000 and 10,000) it makes a Labrador,
a Labrador with hip dysplasia and a German Shepherd walking that long, padded from the
skeleton's 72 DOFs to the thesis's 78 with six more moving curves, and prints the seconds
(the least of three runs) and the peak memory (numpy allocations, via tracemalloc, in a run of
its own: tracing slows the code it measures) of the whole synthesis, of one alignment alone,
and of the a(t), b(t) fit alone, then each size's synthesis processor time over the one before
it, so the growth with frames is visible (processor time: on a machine shared with other work,
wall time swings by a third from run to run). The synthesis is timed twice: by the pose
alignment alone, and as the product runs it (``scene/synthesis.py``), with A's and B's stride
phases and the four limbs found from the walks' own joint positions (:func:`strides.analyse`,
as ``scene/gaits.py`` does on an armature). Goals: 10,000 frames under 1 s, and at most 4
times the time at 3,000 frames.

BLAS runs on one thread (``OPENBLAS_NUM_THREADS`` and the like, unless set), so that processor
seconds do not count threads spinning beside it and figures compare across machines.

``--stages`` profiles one product synthesis (default 10,000 frames) and prints where its time
goes: the processor seconds inside each stage (cumulative, under the profiler, which slows
Python loops most) and their share of the whole.
"""

import cProfile
import os
import pstats
import sys
import time
import tracemalloc
from functools import partial
from pathlib import Path

for _variable in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_variable, "1")  # one BLAS thread, before numpy loads its BLAS

import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from gait_analogy import skeleton as sk  # noqa: E402
from gait_analogy.analogy import fit, timewarp  # noqa: E402
from gait_analogy.analogy import transfer as analogy  # noqa: E402
from gait_analogy.gait import paws as pw  # noqa: E402
from gait_analogy.gait import stride_phase, strides  # noqa: E402
from gait_analogy.motion import Motion, pose_features  # noqa: E402
from tools.made_up_dogs import synthetic  # noqa: E402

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


def stride_phase_and_limbs(motion, name):
    """The stride phase (frames,) and the four limbs' joint names (top to paw) of a walk of
    the breed ``name``, found from its joint positions as the product finds them."""
    skeleton = sk.canine(synthetic.breed(name).proportions)
    heads, rotations = sk.forward_kinematics(skeleton, motion)
    tails = heads.copy()
    for joint, tip in sk.end_positions(skeleton, heads, rotations).items():
        tails[:, skeleton.index(joint)] = tip
    gait = strides.analyse(skeleton.joints, skeleton.parents, heads, tails, motion.fps)
    paws = {label: skeleton.index(gait.names[point].removesuffix(".tail"))
            for label, point in gait.paws.items()}
    chains = pw.limb_chains(skeleton.parents, paws)
    limbs = tuple(tuple(skeleton.joints[j] for j in chains[label]) for label in pw.PAW_LABELS)
    return stride_phase.stretch_phase(gait.footfalls, *gait.used), limbs


def measure(function, repeat=3):
    """(result, least wall seconds and least processor seconds of ``repeat`` calls, peak MiB
    of one more traced call). Processor seconds count every thread (BLAS may use several)."""
    seconds, processor = [], []
    for _ in range(repeat):
        start, start_cpu = time.perf_counter(), time.process_time()
        result = function()
        seconds.append(time.perf_counter() - start)
        processor.append(time.process_time() - start_cpu)
    tracemalloc.start()
    function()
    peak = tracemalloc.get_traced_memory()[1] / 2**20
    tracemalloc.stop()
    return result, (min(seconds), min(processor)), peak


def main(sizes):
    print("seconds: wall (processor), the least of three runs; MiB: peak numpy allocations")
    print("synthesis: by the pose alignment alone; product: with stride phases and limbs; "
          "growth: processor seconds over the size before")
    print(f"{'frames':>7} {'DOFs':>5} | {'synthesis s':>15} {'MiB':>6} {'growth':>6} | "
          f"{'product s':>15} {'MiB':>6} {'growth':>6} | "
          f"{'align s':>15} {'MiB':>6} | {'fit s':>15} {'MiB':>5} | {'B frames':>8}")
    previous = previous_product = None
    for frames in sizes:
        healthy = dog("labrador", frames)
        affected = dog("labrador", frames, "hip_dysplasia")
        target = dog("german_shepherd", frames)
        result, total, total_mb = measure(partial(analogy.synthesize, healthy, affected, target))
        healthy_phase, _ = stride_phase_and_limbs(healthy, "labrador")
        target_phase, limbs = stride_phase_and_limbs(target, "german_shepherd")
        _, product, product_mb = measure(partial(
            analogy.synthesize, healthy, affected, target,
            stride_phases=(healthy_phase, target_phase), limbs=limbs))
        _, align_s, align_mb = measure(
            partial(timewarp.align, pose_features(healthy), pose_features(target))
        )
        _, fit_s, fit_mb = measure(
            partial(fit.fit, result.warped_healthy, result.warped_affected, fps=FPS)
        )
        growth = f"{total[1] / previous:>5.2f}x" if previous else f"{'':>6}"
        product_growth = (f"{product[1] / previous_product:>5.2f}x" if previous_product
                          else f"{'':>6}")
        previous, previous_product = total[1], product[1]
        print(f"{target.frames:>7} {target.values.shape[1]:>5} | {timed(total)} {total_mb:>6.1f} "
              f"{growth} | {timed(product)} {product_mb:>6.1f} {product_growth} | "
              f"{timed(align_s)} {align_mb:>6.1f} | {timed(fit_s)} {fit_mb:>5.1f} | "
              f"{result.motion.frames:>8}")


STAGES = (  # (label, module file, functions) of the product's synthesis
    ("alignments (timewarp.align_all)", "timewarp.py", ("align_all",)),
    ("  their DP (timewarp._search)", "timewarp.py", ("_search",)),
    ("  their distances", "timewarp.py", ("_band_distances",)),
    ("  their paths read back", "timewarp.py", ("_backtrack",)),
    ("sub-frame refinement (timewarp.refine)", "timewarp.py", ("refine",)),
    ("splines (timewarp.sampler, made and sampled)", "timewarp.py", ("sampler", "sample")),
    ("pose space there (pose_space._to_pose_space)", "pose_space.py", ("_to_pose_space",)),
    ("pose space references (pose_space._reference)", "pose_space.py", ("_reference",)),
    ("pose space back (pose_space.from_pose_space)", "pose_space.py", ("from_pose_space",)),
    ("a(t), b(t) fits (fit.fit)", "analogy/fit.py", ("fit",)),
    ("pose change over strides (change_over_strides)", "analogy/over_strides.py",
     ("change_over_strides",)),
    ("analysis space (motion.analysed_together)", "motion.py", ("analysed_together",)),
)


def stages(frames):
    """Print the processor seconds of each stage of one product synthesis of ``frames``."""
    healthy = dog("labrador", frames)
    affected = dog("labrador", frames, "hip_dysplasia")
    target = dog("german_shepherd", frames)
    healthy_phase, _ = stride_phase_and_limbs(healthy, "labrador")
    target_phase, limbs = stride_phase_and_limbs(target, "german_shepherd")
    run = partial(analogy.synthesize, healthy, affected, target,
                  stride_phases=(healthy_phase, target_phase), limbs=limbs)
    run()
    profile = cProfile.Profile(timer=time.process_time)
    profile.runcall(run)
    table = pstats.Stats(profile).stats
    total = max(cumulative for _, _, _, cumulative, _ in table.values())
    print(f"product synthesis of {target.frames} frames: {total:.3f} s processor (profiled)")
    for label, file, names in STAGES:
        seconds = sum(cumulative for (path, _, function), (_, _, _, cumulative, _)
                      in table.items() if path.endswith(file) and function in names)
        print(f"{label:<46} {seconds:>7.3f} s {100 * seconds / total:>5.1f} %")


def timed(seconds):
    wall, processor = seconds
    return f"{wall:>6.3f} ({processor:>6.3f})"


if __name__ == "__main__":
    if sys.argv[1:2] == ["--stages"]:
        stages(int(sys.argv[2]) if sys.argv[2:] else 10000)
    else:
        main([int(a) for a in sys.argv[1:]] or [300, 1000, 3000, 10000])
