"""batch.py synthesize with C3D captures, C3D and report outputs, and refused inputs."""

import json
import shutil
from dataclasses import replace

import bpy
import numpy as np
from gait_analogy_extension.gait_analogy import skeleton
from gait_analogy_extension.gait_analogy.capture import c3d_file
from gait_analogy_extension.scene import armature, files

import batch
from tests.e2e.conftest import SAMPLES
from tests.e2e.test_batch_synthesize import position_error_cm, true_positions
from tools.made_up_dogs import synthetic

CASE = ("--healthy", SAMPLES / "labrador_healthy.c3d",
        "--affected", SAMPLES / "labrador_hip_dysplasia.c3d",
        "--target", SAMPLES / "german_shepherd_healthy.c3d")


def test_c3d_captures_in_bvh_c3d_and_report_out(run_batch, tmp_path):
    done = run_batch("synthesize", *CASE, "--export-bvh", tmp_path / "gsd_hd.bvh",
                     "--export-c3d", tmp_path / "gsd_hd.c3d", "--report", tmp_path / "gsd_hd.json",
                     "--no-cleanup")  # the true dog's paws slide (see test_batch_synthesize)
    assert done.returncode == 0, done.stderr
    printed = done.stdout.splitlines()  # the rebuild's warnings, one line each
    assert any(line.startswith("labrador_healthy.c3d: filled short gaps by cubic spline: ")
               for line in printed), done.stdout
    truth, joints = true_positions("german_shepherd", "hip_dysplasia")
    error, ratio = position_error_cm(tmp_path / "gsd_hd.bvh", truth, joints)
    assert error < 3.0, f"B' from C3D captures is {error:.2f} cm RMS from the true dog"
    assert abs(ratio - 1) < 0.03, f"duration off by {100 * (ratio - 1):+.1f} %"
    target = c3d_file.read_c3d(SAMPLES / "german_shepherd_healthy.c3d")
    written = c3d_file.read_c3d(tmp_path / "gsd_hd.c3d")
    assert set(written.labels) == set(target.labels), "B' carries the target's marker set"
    assert written.rate == target.rate
    assert abs(written.positions.shape[0] / target.positions.shape[0] - 1.1) < 0.04
    assert np.isfinite(written.positions).all()
    report = json.loads((tmp_path / "gsd_hd.json").read_text())
    assert [m["role"] for m in report["motions"]] == ["A", "A'", "B", "B'"]
    hip = report["changes"]["B -> B'"]["range_of_motion_ratio"]["hip_L"]
    assert abs(hip - 0.6) < 0.1, f"hip dysplasia reduces hip motion to 60 %; B' has {hip:.2f}"
    assert (tmp_path / "gsd_hd.png").stat().st_size > 10_000


def test_no_cleanup_leaves_the_synthesized_footskate_of_captures_named_with_commas(run_batch,
                                                                                   tmp_path):
    bvh = []
    for stem, name in (("labrador_healthy", "Lab, healthy"), ("labrador_hip_dysplasia",
                       "Lab, hip dysplasia"), ("german_shepherd_healthy", "Dog, left")):
        bvh.append(tmp_path / f"{name}.bvh")
        shutil.copy(SAMPLES / f"{stem}.bvh", bvh[-1])
    args = ("synthesize", "--healthy", bvh[0], "--affected", bvh[1], "--target", bvh[2])
    cleaned = run_batch(*args, "--export-bvh", tmp_path / "cleaned.bvh")
    raw = run_batch(*args, "--no-cleanup", "--export-bvh", tmp_path / "raw.bvh")
    assert cleaned.returncode == 0 and raw.returncode == 0, cleaned.stderr + raw.stderr
    summaries = [[line for line in done.stdout.splitlines() if line.startswith("B' ")]
                 for done in (cleaned, raw)]  # not the paths, which may name anything
    assert [len(lines) for lines in summaries] == [1, 1], summaries  # one B' of one A, A', B
    assert summaries[0][0].startswith("B' 1: 'Dog, left as Lab, hip dysplasia' ("), summaries
    assert "footskate cleaned" in summaries[0][0] and "footskate" not in summaries[1][0]
    assert (tmp_path / "cleaned.bvh").read_text() != (tmp_path / "raw.bvh").read_text()


def write_gait(path, footfall):
    batch.empty_scene()
    dog = replace(synthetic.breed("labrador"), speed=3.0, stride_frequency=2.2, duty_factor=0.35)
    motion = synthetic.walk(dog, strides=3, footfall=footfall)
    obj = armature.create_armature(bpy.context, bpy.context.scene.collection, path.stem,
                                   skeleton.canine(dog.proportions), motion)
    files.export_bvh(bpy.context, obj, path, motion.fps, motion.frames)
    return path


def test_an_incompatible_gait_is_refused_naming_both_patterns(run_batch, tmp_path):
    gallop = write_gait(tmp_path / "gallop.bvh", "transverse_gallop")
    done = run_batch("synthesize", "--healthy", SAMPLES / "labrador_healthy.bvh",
                     "--affected", SAMPLES / "labrador_hip_dysplasia.bvh", "--target", gallop)
    assert done.returncode != 0
    line = done.stderr.strip().splitlines()[-1]
    assert "lateral-sequence walk" in line and "gallop" in line, line


def test_mismatched_skeletons_are_refused(run_batch, tmp_path):
    renamed = tmp_path / "renamed.bvh"
    text = (SAMPLES / "german_shepherd_healthy.bvh").read_text()
    renamed.write_text(text.replace("JOINT head", "JOINT skull"))
    done = run_batch("synthesize", "--healthy", SAMPLES / "labrador_healthy.bvh",
                     "--affected", SAMPLES / "labrador_hip_dysplasia.bvh", "--target", renamed)
    assert done.returncode != 0
    assert "do not share their bones" in done.stderr and "skull" in done.stderr, done.stderr
