"""batch.py synthesize on the bundled sample dogs, checked against the known B'."""


import bpy
import numpy as np
import pytest
from gait_analogy_extension.gait_analogy import skeleton
from gait_analogy_extension.gait_analogy.analogy.timewarp import resample
from gait_analogy_extension.gait_analogy.gait import footplant
from gait_analogy_extension.scene import armature, files, gaits

import batch
from tests.e2e.conftest import SAMPLES
from tools.made_up_dogs import synthetic


def true_positions(breed_name, condition_name):
    """Joint positions (frames, joints, 3) of the noise-free affected dog, and joint names."""
    breed = synthetic.breed(breed_name)
    skel = skeleton.canine(breed.proportions)
    motion = synthetic.walk(breed, strides=3)
    motion = synthetic.apply_condition(motion, synthetic.condition(condition_name), breed)
    positions, _ = skeleton.forward_kinematics(skel, motion)
    return positions, skel.joints


def position_error_cm(bvh_path, truth, joints, truth_fps=60.0, *, about_root=False):
    """RMS joint-position error in cm, and the duration ratio, of a B' BVH against the truth
    (with ``about_root``, of the joints' positions relative to the root: the pose alone)."""
    batch.empty_scene()
    obj = files.import_bvh(bpy.context, bvh_path)
    motion = armature.read_motion(obj)
    names, heads, _ = armature.joint_positions(obj, 1, motion.frames)
    heads = heads[:, [names.index(j) for j in joints]]
    flat = heads.reshape(motion.frames, -1)
    same_length = resample(flat, np.linspace(0, motion.frames - 1, truth.shape[0]))
    error = same_length.reshape(truth.shape) - truth
    if about_root:
        error = error - error[:, :1]
    duration_ratio = motion.duration / (truth.shape[0] / truth_fps)
    return 100 * float(np.sqrt(np.mean(np.sum(error**2, axis=2)))), duration_ratio


@pytest.mark.parametrize(
    ("healthy", "affected", "target", "breed_name", "condition", "max_cm"),
    [
        ("labrador_healthy", "labrador_hip_dysplasia", "german_shepherd_healthy",
         "german_shepherd", "hip_dysplasia", 2.0),
        # The made-up muscular dystrophy takes the same 0.25 m/s (times the dog's size) off
        # every dog's speed; B' takes the Golden's share of its distance off the Shepherd's, as
        # the analogy carries a change of travel (a dog that keeps its path while it slows down
        # keeps it on B'). The Shepherd ends about 8 cm short of the made-up answer; the pose is
        # held to 2 cm below.
        ("golden_retriever_healthy_1", "golden_retriever_muscular_dystrophy_1",
         "german_shepherd_healthy", "german_shepherd", "muscular_dystrophy", 6.0),
    ],
)
def test_synthesized_dog_matches_the_known_affected_dog(run_batch, tmp_path, healthy, affected,
                                                        target, breed_name, condition, max_cm):
    inputs = [SAMPLES / f"{name}.bvh" for name in (healthy, affected, target)]
    before = [p.read_bytes() for p in inputs]
    out = tmp_path / "b_prime.bvh"
    # The true affected dog's paws slide where its condition changed its joint curves; the
    # footskate cleanup, which holds B''s paws through their stances, is checked on its own.
    done = run_batch("synthesize", "--healthy", inputs[0], "--affected", inputs[1],
                     "--target", inputs[2], "--export-bvh", out, "--out", tmp_path / "r.blend",
                     "--no-cleanup")
    assert done.returncode == 0, done.stderr
    assert out.is_file() and (tmp_path / "r.blend").is_file()
    assert "Frame Time: 0.016667" in out.read_text(), "B' keeps B's 60 fps"
    assert [p.read_bytes() for p in inputs] == before, "input files must not change"
    truth, joints = true_positions(breed_name, condition)
    error, ratio = position_error_cm(out, truth, joints)
    assert error < max_cm, f"{condition}: B' is {error:.2f} cm RMS from the true affected dog"
    pose, _ = position_error_cm(out, truth, joints, about_root=True)
    assert pose < 2.0, f"{condition}: B''s pose is {pose:.2f} cm RMS from the true one"
    assert abs(ratio - 1) < 0.02, f"{condition}: B' duration off by {100 * (ratio - 1):+.1f} %"


def test_several_inputs_give_numbered_results(run_batch, tmp_path):
    healthy = [SAMPLES / f"golden_retriever_healthy_{i}.bvh" for i in (1, 2)]
    affected = [SAMPLES / f"golden_retriever_muscular_dystrophy_{i}.bvh" for i in (1, 2, 3)]
    args = ["synthesize", "--target", SAMPLES / "labrador_healthy.bvh",
            "--export-bvh", tmp_path / "lab_md.bvh"]
    for path in healthy:
        args += ["--healthy", path]
    for path in affected:
        args += ["--affected", path]
    done = run_batch(*args)
    assert done.returncode == 0, done.stderr
    made = sorted(p.name for p in tmp_path.glob("*.bvh"))
    assert made == [f"lab_md_{i}.bvh" for i in range(1, 7)]


def test_bad_input_exits_non_zero_with_one_clear_line(run_batch, tmp_path):
    not_motion = tmp_path / "readme.bvh"
    not_motion.write_text("just some words\n")
    lab = SAMPLES / "labrador_healthy.bvh"
    cases = {
        "no such file": ("synthesize", "--healthy", tmp_path / "missing.bvh",
                         "--affected", lab, "--target", lab),
        "readme.bvh": ("synthesize", "--healthy", not_motion, "--affected", lab,
                       "--target", lab),
        "not a motion file": ("synthesize", "--healthy", tmp_path / "x.txt",
                              "--affected", lab, "--target", lab),
    }
    (tmp_path / "x.txt").write_text("x")
    for expected, args in cases.items():
        done = run_batch(*args)
        assert done.returncode != 0
        lines = [line for line in done.stderr.splitlines() if line.startswith("gait-analogy")]
        assert len(lines) == 1 and expected in lines[0], done.stderr


def test_demo_leaves_its_results_in_the_folder_it_names(run_batch, tmp_path):
    done = run_batch("demo", "--out", tmp_path / "demo", timeout=1200)
    assert done.returncode == 0, done.stderr
    assert f"demo results are in {tmp_path / 'demo'}" in done.stdout
    names = {p.name for p in (tmp_path / "demo").iterdir()}
    assert {f"german_shepherd_hip_dysplasia.{ext}"
            for ext in ("blend", "bvh", "json", "png", "pdf", "mp4")} <= names
    held, stance, low = held_and_stance(tmp_path / "demo" / "german_shepherd_hip_dysplasia.bvh")
    print(f"\ndemo B': stance {np.round(stance, 2)} of the frames (LH LF RH RF), the paw tip "
          f"still through {np.round(held, 3)} of it, {np.round(low, 2)} cm/s in the lowest "
          "10 % of its height")
    # without the cleanup the paws of this B' slide 27 to 64 cm/s in the lowest 10 % and are
    # still on none of their stance steps
    assert (stance > 0.5).all()  # a walking dog's stance: about 60 % of the stride
    assert (held == 1.0).all()  # every paw still through every stance
    assert (low < 0.5).all()


def held_and_stance(bvh_path):
    """Per paw (LH, LF, RH, RF): the fraction of the steps inside its stances (the contact
    detector's, but each stance's first and last step, in which a paw that lands or leaves
    fast moves by up to the detector's tolerance) in which its tip moves slower than 2 cm/s;
    the fraction of frames in stance; and its sliding in the lowest 10 % of its height
    (cm/s, :func:`footplant.low_sliding`, which needs no contact detector)."""
    batch.empty_scene()
    gait = gaits.analyse(files.import_bvh(bpy.context, bvh_path))
    fps = gait.footfalls.fps
    speed = np.linalg.norm(np.diff(gait.tips[:, :, :2], axis=0), axis=2) * fps
    contact = gait.footfalls.contact
    inside = np.zeros(speed.shape, dtype=bool)  # step i: frames i-1 to i+2 in stance
    inside[1:-1] = contact[:-3] & contact[1:-2] & contact[2:-1] & contact[3:]
    held = [(speed[inside[:, p], p] < 0.02).mean() for p in range(4)]
    low = [footplant.low_sliding(gait.tips[:, p], fps) * 100 for p in range(4)]
    return np.array(held), contact.mean(axis=0), np.array(low)


def test_preview_video_and_pdf_report_of_the_compare_layout(run_batch, tmp_path):
    lab, lab_hd, gsd = (SAMPLES / f"{n}.bvh" for n in (
        "labrador_healthy", "labrador_hip_dysplasia", "german_shepherd_healthy"))
    done = run_batch("synthesize", "--healthy", lab, "--affected", lab_hd, "--target", gsd,
                     "--out", tmp_path / "r.blend", "--report", tmp_path / "b_prime.json",
                     "--preview", tmp_path / "b_prime.mp4", "--preview-size", "160x90",
                     timeout=900)
    assert done.returncode == 0, done.stderr
    progress = [line for line in done.stdout.splitlines() if line.startswith("preview:")]
    assert len(progress) >= 5 and "s a frame" in progress[-1]
    batch.empty_scene()
    bpy.ops.wm.open_mainfile(filepath=str(tmp_path / "r.blend"))
    scene = bpy.context.scene
    layouts = [c for c in bpy.data.collections if c.name.startswith("Gait Compare")]
    assert len(layouts) == 1
    assert {o.name.split(":")[0] for o in layouts[0].objects if o.type == "ARMATURE"} == {
        "A", "A'", "B", "B'"}
    b_prime = next(o for o in bpy.data.objects if "gait_analogy_result" in o)
    first, last = b_prime.animation_data.action.frame_range
    assert scene.frame_end - scene.frame_start == int(last - first)  # B' plays whole
    clip = bpy.data.movieclips.load(str(tmp_path / "b_prime.mp4"))
    assert clip.frame_duration == scene.frame_end - scene.frame_start + 1
    assert tuple(clip.size) == (320, 90)  # the side and top views side by side
    pdf = (tmp_path / "b_prime.pdf").read_bytes()
    assert pdf.startswith(b"%PDF") and pdf.count(b"/Type /Page\n") + pdf.count(
        b"/Type /Page ") == 5
    batch.empty_scene()
