"""Round trip: synthetic joint angles -> appendix-B markers (wobble, noise, gaps) as C3D ->
rebuilt skeleton and joint angles; and the errors a capture without the protocol gets."""

import json
from pathlib import Path

import numpy as np
import pytest

from gait_analogy import GaitAnalogyError
from gait_analogy import skeleton as sk
from gait_analogy.capture import c3d_file
from gait_analogy.capture import protocol as mk
from gait_analogy.capture import skeleton_from_markers as mm
from tests.conftest import shared_path
from tools.made_up_dogs import synthetic
from tools.made_up_dogs import synthetic_markers as sm

FPS = 100.0


def _angle_errors(rebuilt, truth, first):
    """Per joint RMS error (degrees) over its three angles, and the overall RMS."""
    reference = truth.values[first:first + rebuilt.frames]
    per_joint = {}
    squares = []
    for name in rebuilt.dof_names:
        if ".rot_" in name:
            error = rebuilt.curve(name) - reference[:, truth.index(name)]
            squares.append(error**2)
            per_joint.setdefault(name.split(".")[0], []).append(np.mean(error**2))
    rms = {joint: float(np.sqrt(np.mean(v))) for joint, v in per_joint.items()}
    return rms, float(np.sqrt(np.mean(squares)))


@pytest.mark.parametrize("breed_name, condition_name, fps", [
    ("labrador", None, FPS),
    ("german_shepherd", "hip_dysplasia", FPS),
    ("golden_retriever", "muscular_dystrophy", 60.0),
])
def test_round_trip_recovers_joint_angles_and_bone_lengths(tmp_path, breed_name,
                                                           condition_name, fps):
    path = tmp_path / f"{breed_name}.c3d"
    true_skeleton, truth = sm.write_sample(path, breed_name, condition_name, fps=fps, seed=3)
    skeleton, motion, warnings = mm.motion_from_c3d(path)

    assert motion.dof_names == true_skeleton.dof_names()
    assert motion.fps == fps
    assert any("filled short gaps" in w for w in warnings), warnings
    assert not any("estimated" in w for w in warnings), "the JSON beside was not used"
    first = 0 if motion.frames == truth.frames else None
    assert first == 0, f"frames kept {motion.frames} of {truth.frames}: {warnings}"
    per_joint, overall = _angle_errors(motion, truth, first)
    worst = max(per_joint, key=per_joint.get)
    figures = (f"{breed_name}: overall {overall:.2f} deg RMS; worst joint {worst} "
               f"{per_joint[worst]:.2f} deg; per joint " +
               ", ".join(f"{j} {e:.2f}" for j, e in per_joint.items()))
    print(figures)
    assert overall < 2.0, figures
    assert per_joint[worst] < 5.0, figures

    true_lengths = true_skeleton.bone_lengths()[1:]
    lengths = skeleton.bone_lengths()[1:]
    relative = np.abs(lengths / true_lengths - 1)
    j = int(np.argmax(relative))
    bones = f"worst bone {skeleton.joints[j + 1]} off by {100 * relative[j]:.2f} %"
    print(bones)
    assert relative.max() < 0.02, bones

    root = np.stack([motion.curve(f"pelvis.loc_{a}") for a in "xyz"], axis=1)
    true_root = np.stack([truth.curve(f"pelvis.loc_{a}") for a in "xyz"], axis=1)
    root_error = np.sqrt(np.mean(np.sum((root - true_root) ** 2, axis=1)))
    assert root_error < 0.005, f"pelvis position {1000 * root_error:.1f} mm RMS"


def test_rebuilt_skeleton_reproduces_the_joint_centres():
    dog = synthetic.breed("labrador")
    truth = synthetic.walk(dog, strides=2, fps=FPS)
    labels, positions = sm.place_markers(dog.proportions, truth, sm.measurements_of(dog),
                                         seed=4)
    result = mm.rebuild(labels, positions, FPS, measurements=sm.measurements_of(dog))
    fk, _ = sk.forward_kinematics(result.skeleton, result.motion)
    measured = np.stack([result.centres[j] for j in result.skeleton.joints], axis=1)
    residual = np.linalg.norm(fk - measured, axis=2)
    assert np.sqrt(np.mean(residual**2)) < 0.004, f"{1000 * residual.mean():.1f} mm"
    steps = np.abs(np.diff(result.motion.values[:, result.motion.rotation_mask()], axis=0))
    assert steps.max() < 15.0, f"rotation jumps by {steps.max():.1f} deg between frames"


def _capture(seed=5, frames_fps=FPS):
    dog = synthetic.breed("labrador")
    truth = synthetic.walk(dog, strides=3, fps=frames_fps)
    labels, positions = sm.place_markers(dog.proportions, truth, sm.measurements_of(dog),
                                         seed=seed, gaps=0)
    return list(labels), positions, sm.measurements_of(dog)


def test_long_gap_is_reported_by_joint_and_the_rest_is_kept():
    labels, positions, measurements = _capture()
    i = labels.index("L_LEPIF")
    positions[200:260, i] = np.nan  # 0.6 s, far over the 0.1 s that is filled
    positions[50:55, labels.index("R_MHUM")] = np.nan
    result = mm.rebuild(labels, positions, FPS, measurements=measurements)
    text = " | ".join(result.warnings)
    assert "R_MHUM (1 gap, longest 5 frames = 0.05 s)" in text
    assert "joint shin_L has no position on 60 frames" in text and "L_LEPIF" in text
    assert result.first == 0 and result.motion.frames == 200, text
    assert all(np.isfinite(c).all() for c in result.centres.values())


def test_a_capture_missing_everywhere_fails_with_the_joints_named():
    labels, positions, measurements = _capture()
    positions[::15, labels.index("R_STYL")] = np.nan  # no stretch of 10 complete frames
    positions[1::15, labels.index("R_STYL")] = np.nan
    for frame in range(0, len(positions), 8):
        positions[frame:frame + 4, labels.index("R_STYL")] = np.nan
    with pytest.raises(GaitAnalogyError, match="no 10 consecutive frames.*metacarpus_R"):
        mm.rebuild(labels, positions, FPS, measurements=measurements, max_gap_s=0.01)


def test_measurements_from_json_beside_from_parameters_or_estimated(tmp_path):
    labels, positions, measurements = _capture()
    path = tmp_path / "rex.c3d"
    c3d_file.write_c3d(path, labels, positions, FPS)
    with pytest.raises(GaitAnalogyError) as missing:
        mk.read_measurements_json(path.with_suffix(".json"))
    assert "rex.json" in str(missing.value)
    _, _, warnings = mm.motion_from_c3d(path)
    estimated = [w for w in warnings if "estimated" in w]
    assert estimated and "stifle_width" in estimated[0] and "elbow_width" in estimated[0]

    mk.write_measurements_json(path.with_suffix(".json"), measurements)
    labels_read, _, _, from_file, _ = mm.read_markers(path)
    assert from_file == {} and labels_read == labels
    assert not any("estimated" in w for w in mm.motion_from_c3d(path)[2])

    wider = {**measurements, "stifle_width": 90.0}
    c3d_file.write_c3d(path, labels, positions, FPS, measurements=wider)
    assert mm.read_markers(path)[3]["stifle_width"] == 90.0
    labels_read, positions_read, rate, from_file, _ = mm.read_markers(path)
    result = mm.rebuild(labels_read, positions_read, rate, measurements=from_file,
                        capture_path=path)
    assert result.measurements["stifle_width"] == 90.0  # the capture's own value wins
    assert result.measurements["tarsus_width"] == measurements["tarsus_width"]

    path.with_suffix(".json").write_text(json.dumps({"stifle_widht": 60}))
    with pytest.raises(GaitAnalogyError, match="unknown measurement keys stifle_widht"):
        mm.motion_from_c3d(path)


def test_estimated_measurements_are_near_the_true_ones():
    labels, positions, measurements = _capture()
    markers = mk.markers_by_name(labels, positions)
    estimates = mk.estimate_measurements(markers, mk.MEASUREMENTS)
    for key, value in estimates.items():
        assert abs(value / measurements[key] - 1) < 0.25, (key, value, measurements[key])


def test_protocol_has_63_markers_in_left_right_pairs():
    names = mk.marker_names()
    assert len(names) == len(set(names)) == 63
    sided = [n for n in names if n[:2] in ("L_", "R_")]
    assert sorted(n[2:] for n in sided if n.startswith("L_")) == \
        sorted(n[2:] for n in sided if n.startswith("R_"))
    assert set(mk.segment_of()) == set(names)
    assert mk.normal_label("Rex:l_dfp aw") == "L_DFPAW"


def test_capture_with_some_protocol_markers_missing_names_them():
    labels, positions, measurements = _capture()
    labels[labels.index("L_LEPIF")] = "KNEE"
    labels[labels.index("WITH")] = "T1"
    with pytest.raises(GaitAnalogyError, match="lacks 2 .*WITH, L_LEPIF"):
        mm.rebuild(labels, positions, FPS, measurements=measurements)


def test_human_gait_capture_is_refused_clearly():
    path = shared_path("c3d-corpus", "c3d-org", "Eb015pi.c3d")
    with pytest.raises(GaitAnalogyError) as error:
        mm.motion_from_c3d(path)
    message = str(error.value)
    assert "Eb015pi.c3d" in message and "none of the canine protocol's markers" in message
    assert "L_GRTRO" in message  # says what was expected


def test_unreadable_file_names_the_file(tmp_path):
    path = tmp_path / "broken.c3d"
    path.write_bytes(b"not a c3d file at all" * 10)
    with pytest.raises(GaitAnalogyError, match="broken.c3d"):
        mm.motion_from_c3d(path)
    with pytest.raises(GaitAnalogyError, match="no such file"):
        mm.motion_from_c3d(tmp_path / "absent.c3d")


SAMPLES = sorted((Path(__file__).resolve().parents[2] / "samples").glob("*.c3d"))


def _sample_truth(stem):
    """The true motion of a bundled sample, from its name: breed, condition, number."""
    for breed_name in synthetic.BREEDS:
        if stem.startswith(breed_name + "_"):
            rest = stem[len(breed_name) + 1:].rstrip("_0123456789")
            condition = None if rest == "healthy" else synthetic.condition(rest)
            dog = synthetic.breed(breed_name)
            motion = synthetic.walk(dog, strides=3, fps=100.0)
            return motion if condition is None else synthetic.apply_condition(motion,
                                                                             condition, dog)
    raise AssertionError(f"sample {stem} is not named after a breed")


def test_bundled_samples_are_the_five_dogs_and_rebuild_to_their_true_motion():
    stems = {path.stem for path in SAMPLES}
    assert {"labrador_healthy", "labrador_hip_dysplasia", "german_shepherd_healthy",
            "golden_retriever_healthy_1", "golden_retriever_muscular_dystrophy_1"} <= stems
    for path in SAMPLES:
        assert path.with_suffix(".json").is_file(), f"{path.name} has no measurement JSON"
        skeleton, motion, warnings = mm.motion_from_c3d(path)
        truth = _sample_truth(path.stem)
        assert motion.frames == truth.frames and motion.fps == 100.0, path.name
        assert all("filled short gaps" in w for w in warnings), warnings
        _, overall = _angle_errors(motion, truth, 0)
        assert overall < 2.0, f"{path.name}: {overall:.2f} deg RMS"
        breed_name = next(b for b in synthetic.BREEDS if path.stem.startswith(b))
        true_lengths = sk.canine(synthetic.breed(breed_name).proportions).bone_lengths()[1:]
        off = 100 * np.abs(skeleton.bone_lengths()[1:] / true_lengths - 1).max()
        assert off < 2.0, f"{path.name}: a bone {off:.2f} % off"


def test_a_y_up_capture_gives_the_same_motion(tmp_path):
    import ezc3d

    z_up = tmp_path / "z_up.c3d"
    sm.write_sample(z_up, "labrador", strides=1.5, seed=6)
    _, reference, _ = mm.motion_from_c3d(z_up)
    capture = ezc3d.c3d(str(z_up))
    points = capture["data"]["points"]
    points[1], points[2] = points[2].copy(), -points[1].copy()  # (x, y, z) -> (x, z, -y)
    capture["data"]["points"] = points
    capture.add_parameter("POINT", "Y_SCREEN", ["+Y"])
    y_up = tmp_path / "y_up.c3d"
    capture.write(str(y_up))
    (tmp_path / "y_up.json").write_text(z_up.with_suffix(".json").read_text())
    _, motion, _ = mm.motion_from_c3d(y_up)
    assert np.abs(motion.values - reference.values).max() < 1e-3


def test_a_marker_never_seen_is_left_out_with_a_warning():
    labels, positions, measurements = _capture()
    positions[:, labels.index("L_CLAV")] = np.nan
    positions[:, labels.index("CRAN")] = np.nan
    result = mm.rebuild(labels, positions, FPS, measurements=measurements)
    assert "markers never seen, left out: CRAN, L_CLAV" in result.warnings
    assert result.motion.frames == len(positions)


def test_markers_in_millimetres_are_refused_with_the_reason():
    labels, positions, measurements = _capture()
    with pytest.raises(GaitAnalogyError, match="give the markers in metres"):
        mm.rebuild(labels, positions * 1000.0, FPS, measurements=measurements)


def test_walking_another_way_changes_only_the_pelvis():
    labels, positions, measurements = _capture()
    turn = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  # along +Y
    ahead = mm.rebuild(labels, positions, FPS, measurements=measurements).motion
    turned = mm.rebuild(labels, positions @ turn.T, FPS, measurements=measurements).motion
    others = [i for i, n in enumerate(ahead.dof_names) if not n.startswith("pelvis.")]
    assert np.abs(turned.values[:, others] - ahead.values[:, others]).max() < 1e-6
    assert np.allclose(turned.curve("pelvis.loc_y"), ahead.curve("pelvis.loc_x"))


def test_two_dogs_in_one_capture_are_refused_by_label():
    labels, positions, measurements = _capture()
    labels = [f"Rex:{label}" for label in labels] + ["Max:L_GRTRO"]
    positions = np.concatenate([positions, positions[:, :1]], axis=1)
    with pytest.raises(GaitAnalogyError, match="'Rex:L_GRTRO' and 'Max:L_GRTRO'"):
        mm.rebuild(labels, positions, FPS, measurements=measurements)


def test_case_study_1_from_the_bundled_marker_captures():
    """Labrador : Labrador with hip dysplasia :: German Shepherd, all three rebuilt from C3D,
    against the true German Shepherd with hip dysplasia."""
    from gait_analogy.analogy import transfer as analogy
    from gait_analogy.analogy.timewarp import resample
    from gait_analogy.motion import scale_locations

    folder = Path(__file__).resolve().parents[2] / "samples"
    (lab, healthy, _), (_, affected, _), (gsd, target, _) = (
        mm.motion_from_c3d(folder / f"{stem}.c3d")
        for stem in ("labrador_healthy", "labrador_hip_dysplasia", "german_shepherd_healthy"))
    size = gsd.size() / lab.size()
    result = analogy.synthesize(scale_locations(healthy, size), scale_locations(affected, size),
                                target).motion
    dog = synthetic.breed("german_shepherd")
    truth = synthetic.apply_condition(synthetic.walk(dog, strides=3, fps=100.0),
                                      synthetic.condition("hip_dysplasia"), dog)
    values = resample(result.values, np.linspace(0, result.frames - 1, truth.frames))
    mask = truth.rotation_mask()
    error = np.sqrt(np.mean((values[:, mask] - truth.values[:, mask]) ** 2))
    assert error < 2.5, f"B' from markers: {error:.2f} degrees RMS against the true B'"
    assert abs(result.duration / truth.duration - 1) < 0.02


def test_damaged_captures_give_a_motion_or_a_clear_error():
    """Truncated, with markers removed, gaps everywhere, a marker stuck at the origin, or
    centimetres of noise: a finite motion or a GaitAnalogyError, never anything else."""
    labels, positions, measurements = _capture(seed=8)
    rng = np.random.default_rng(0)
    outcomes = set()
    for trial in range(30):
        damaged = positions.copy()
        kind = trial % 5
        if kind == 0:
            damaged = damaged[: rng.integers(1, 40)]
        elif kind == 1:
            damaged[:, rng.choice(63, rng.integers(1, 10), replace=False)] = np.nan
        elif kind == 2:
            damaged[rng.random(damaged.shape[:2]) < rng.uniform(0, 0.4)] = np.nan
        elif kind == 3:
            damaged[rng.integers(0, len(damaged)):, rng.integers(0, 63)] = 0.0
        else:
            damaged += rng.normal(scale=rng.uniform(0, 0.05), size=damaged.shape)
        try:
            result = mm.rebuild(labels, damaged, FPS, measurements=measurements)
        except GaitAnalogyError as error:
            assert str(error), "an error without a message"
            outcomes.add((kind, "error"))
            continue
        assert np.isfinite(result.motion.values).all() and result.motion.frames >= 10
        outcomes.add((kind, "motion"))
    assert {(0, "error"), (1, "error"), (2, "motion"), (4, "motion")} <= outcomes, outcomes


def test_a_marker_stored_at_the_origin_is_a_gap_not_a_position():
    labels, positions, measurements = _capture()
    positions[100:103, labels.index("L_LEPIF")] = 0.0
    result = mm.rebuild(labels, positions, FPS, measurements=measurements)
    assert "positions exactly at the origin taken as not seen: L_LEPIF (3 frames)" in \
        result.warnings
    assert any("L_LEPIF (1 gap, longest 3 frames" in w for w in result.warnings)
    assert np.linalg.norm(result.centres["shin_L"], axis=1).min() > 0.1
