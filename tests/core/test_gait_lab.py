"""The gait-lab figures on a walk whose duty factors and asymmetries are known.

The walk is made here, with a kinematic model of its own (not the sample dogs'): a point
skeleton carried along +X at constant speed, each paw planted for a chosen fraction of the
stride and swung forward at constant speed, the pelvis and the head moving up and down twice a
stride with a chosen difference between the two dips and between the two peaks.
"""

import numpy as np
import pytest

from gait_analogy.gait import gait_lab, report, report_pdf, symmetry
from gait_analogy.gait import joint_angles as ja
from gait_analogy.gait import strides as st
from gait_analogy.gait.landmarks import Trunk

FPS, PERIOD, STRIDES, SPEED = 100.0, 1.0, 4, 1.0  # frames/s, s, strides, m/s
DUTY = {"LH": 0.65, "LF": 0.60, "RH": 0.55, "RF": 0.60}
LAG = {"LH": 0.0, "LF": 0.25, "RH": 0.45, "RF": 0.75}  # stride fractions after LH
PELVIS_DIPS_M, PELVIS_PEAKS_M = 0.012, 0.006  # second dip deeper, first peak higher
HEAD_DIPS_M, HEAD_PEAKS_M = -0.008, 0.0
START_PHASE = 0.3  # the capture starts 0.3 of a stride after a left hind touchdown

# points: pelvis, thorax, neck, head, head tip; then per side hip, stifle, hock, hind tip and
# scapula, shoulder, elbow, carpus, fore tip
NAMES = ["pelvis", "thorax", "neck", "head", "head.tip"]
PARENTS = [-1, 0, 1, 2, 3]
for side in "LR":
    base = len(NAMES)
    NAMES += [f"hip_{side}", f"stifle_{side}", f"hock_{side}", f"hind_tip_{side}"]
    PARENTS += [0, base, base + 1, base + 2]
    base = len(NAMES)
    NAMES += [f"scapula_{side}", f"shoulder_{side}", f"elbow_{side}", f"carpus_{side}",
              f"fore_tip_{side}"]
    PARENTS += [1, base, base + 1, base + 2, base + 3]
PAWS = {"LH": NAMES.index("hind_tip_L"), "LF": NAMES.index("fore_tip_L"),
        "RH": NAMES.index("hind_tip_R"), "RF": NAMES.index("fore_tip_R")}


def bob(phase, centre, dips, peaks, amplitude=0.02):
    """Twice a stride, lowest at ``centre`` and half a stride later, highest in between; the
    second dip ``dips`` deeper, the first peak ``peaks`` higher (m)."""
    w = 2 * np.pi * (phase - centre)
    return -amplitude * np.cos(2 * w) - 0.5 * dips * np.cos(w) + 0.5 * peaks * np.sin(w)


def paw_track(time, paw, reach):
    """(frames, 3) positions of a paw tip: planted at each footfall, swung forward linearly."""
    out = np.zeros((time.size, 3))
    phase = time / PERIOD - LAG[paw]
    k = np.floor(phase)
    u = phase - k
    duty = DUTY[paw]
    foothold = lambda n: SPEED * PERIOD * (n + LAG[paw] + 0.5 * duty) + reach  # noqa: E731
    swing = np.clip((u - duty) / (1 - duty), 0.0, 1.0)
    out[:, 0] = foothold(k) + swing * (foothold(k + 1) - foothold(k))
    out[:, 2] = np.where(u > duty, 0.06 * np.sin(np.pi * swing), 0.0)
    return out


@pytest.fixture(scope="module")
def walk():
    time = (np.arange(int(STRIDES * PERIOD * FPS)) / FPS) + START_PHASE * PERIOD
    phase = time / PERIOD
    frames = time.size
    pos = np.zeros((frames, len(NAMES), 3))
    body_x = SPEED * time
    pelvis_z = 0.5 + bob(phase, 0.125, PELVIS_DIPS_M, PELVIS_PEAKS_M)
    pos[:, 0] = np.stack([body_x, np.zeros(frames), pelvis_z], axis=1)
    pos[:, 1] = pos[:, 0] + [0.5, 0.0, 0.05]
    pos[:, 2] = pos[:, 1] + [0.15, 0.0, 0.1]
    pos[:, 3] = pos[:, 2] + [0.1, 0.0, 0.12]
    pos[:, 3, 2] = 0.77 + bob(phase, 0.375, HEAD_DIPS_M, HEAD_PEAKS_M)
    pos[:, 4] = pos[:, 3] + [0.2, 0.0, -0.05]
    for side, lateral in (("L", 0.08), ("R", -0.08)):
        hip = NAMES.index(f"hip_{side}")
        pos[:, hip] = pos[:, 0] + [0.0, lateral, 0.0]
        tip = paw_track(time, f"{side}H", 0.0) + [0.0, lateral, 0.0]
        pos[:, hip + 1] = pos[:, hip] + (tip - pos[:, hip]) / 3 + [0.06, 0.0, 0.0]
        pos[:, hip + 2] = pos[:, hip] + 2 * (tip - pos[:, hip]) / 3 - [0.05, 0.0, 0.0]
        pos[:, hip + 3] = tip
        scapula = NAMES.index(f"scapula_{side}")
        pos[:, scapula] = pos[:, 1] + [0.05, lateral, 0.05]
        pos[:, scapula + 1] = pos[:, scapula] + [0.05, 0.0, -0.12]
        tip = paw_track(time, f"{side}F", 0.55) + [0.0, lateral, 0.0]
        top = pos[:, scapula + 1]
        pos[:, scapula + 2] = top + (tip - top) / 3 - [0.04, 0.0, 0.0]
        pos[:, scapula + 3] = top + 3 * (tip - top) / 4
        pos[:, scapula + 4] = tip
    return pos


@pytest.fixture(scope="module")
def entry(walk):
    return gait_lab.analyse_motion("B'", "model walk", walk, PARENTS, PAWS, FPS,
                                   frames_used=(1, walk.shape[0]))


def test_duty_factors_speed_and_cadence_are_the_model_s(entry):
    for paw, duty in DUTY.items():
        assert entry["paws"][paw]["stance_duty_factor"] == pytest.approx(duty, abs=0.02), paw
    assert entry["speed_m_s"] == pytest.approx(SPEED, rel=0.01)
    assert entry["cadence_strides_per_min"] == pytest.approx(60.0 / PERIOD, rel=0.01)
    assert entry["stride_length_m"] == pytest.approx(SPEED * PERIOD, rel=0.01)
    assert entry["pattern"].startswith("lateral-sequence walk")


def test_symmetry_indices_of_stance_step_time_and_step_length(entry):
    pairs = entry["symmetry"]["pairs"]
    hind_stance = 100 * (0.65 - 0.55) / 0.60  # 16.7 %
    assert pairs["hind"]["stance_time_s"]["left"] == pytest.approx(0.65 * PERIOD, abs=0.02)
    assert pairs["hind"]["stance_time_s"]["symmetry_index_percent"] == pytest.approx(
        hind_stance, abs=3.0)
    assert pairs["fore"]["stance_time_s"]["symmetry_index_percent"] == pytest.approx(0, abs=2.0)
    # RH lands 0.45 of a stride after LH: the left step takes 0.55 s, the right 0.45 s
    assert pairs["hind"]["step_time_s"]["left"] == pytest.approx(0.55, abs=0.015)
    assert pairs["hind"]["step_time_s"]["symmetry_index_percent"] == pytest.approx(20.0, abs=3)
    # a step's length: the travel in its time plus the difference of the two footholds, each
    # half a stance ahead of where the body is at touchdown
    left = SPEED * (0.55 + 0.5 * (DUTY["LH"] - DUTY["RH"])) * PERIOD
    right = SPEED * (0.45 - 0.5 * (DUTY["LH"] - DUTY["RH"])) * PERIOD
    assert pairs["hind"]["step_length_m"]["left"] == pytest.approx(left, abs=0.01)
    assert pairs["hind"]["step_length_m"]["symmetry_index_percent"] == pytest.approx(
        100 * (left - right) / (0.5 * (left + right)), abs=3)
    assert pairs["fore"]["step_time_s"]["symmetry_index_percent"] == pytest.approx(0, abs=3)


def test_vertical_movement_asymmetry_of_pelvis_and_head(entry):
    vertical = entry["symmetry"]["vertical"]
    assert vertical["pelvis"]["strides"] >= 3
    # the second dip is deeper: the first half's minimum is higher, by the model's 12 mm
    assert vertical["pelvis"]["min_diff_mm"] == pytest.approx(-1000 * PELVIS_DIPS_M, abs=0.6)
    assert vertical["pelvis"]["max_diff_mm"] == pytest.approx(1000 * PELVIS_PEAKS_M, abs=0.6)
    assert vertical["head"]["min_diff_mm"] == pytest.approx(-1000 * HEAD_DIPS_M, abs=0.6)
    assert vertical["head"]["max_diff_mm"] == pytest.approx(0.0, abs=0.6)


def test_a_symmetric_bob_has_no_asymmetry():
    frames = np.arange(400)
    footfalls = st.Footfalls(np.zeros((400, 4), dtype=bool), FPS)
    contact = footfalls.contact
    for p, lag in enumerate((0.0, 0.25, 0.5, 0.75)):
        contact[:, p] = np.mod(frames / 100 - lag, 1.0) < 0.6
    height = 0.5 + bob(frames / 100, 0.125, 0.0, 0.0)
    result = symmetry.vertical_asymmetry(height, footfalls, "LH", "RH")
    assert result["strides"] == 2  # touchdowns at frames 100, 200 and 300
    assert abs(result["min_diff_mm"]) < 0.05 and abs(result["max_diff_mm"]) < 0.05


def test_joint_angles_are_measured_over_the_gait_cycle_for_both_sides(entry):
    angles = entry["joint_angles"]
    assert sorted(angles) == sorted(f"{j}_{s}" for j in ("hip", "stifle", "hock", "shoulder",
                                                         "elbow", "carpus") for s in "LR")
    for name, value in angles.items():
        assert value["strides"] >= 3, name
        assert len(value["mean_deg"]) == 101 and len(value["sd_deg"]) == 101
        assert 0 < value["min_deg"] <= value["max_deg"] < 360


def test_joint_angle_range_and_its_symmetry_index():
    """A stifle bending between 110 and 150 degrees on the left and 115 and 145 on the right,
    seen from the side whichever way the dog faces."""
    frames = np.arange(400)
    footfalls = st.Footfalls(np.zeros((400, 4), dtype=bool), FPS)
    footfalls.contact[:, :] = (np.mod(frames / 100, 1.0) < 0.6)[:, None]
    cycle = 2 * np.pi * frames / 100
    wanted = {"L": 130 + 20 * np.cos(cycle), "R": 130 + 15 * np.cos(cycle)}
    heading = np.radians(35.0)
    forward = np.array([np.cos(heading), np.sin(heading), 0.0])
    trunk = Trunk(hips=(1, 4), shoulders=(1, 4), pelvis=0, thorax=7, head=7, nose=7)
    pos = np.zeros((400, 8, 3))
    pos[:, 7] = 0.5 * forward + [0, 0, 0.5]
    joints = {}
    for side, base in (("L", 1), ("R", 4)):
        pos[:, base] = [0.0, 0.0, 0.5]  # hip
        pos[:, base + 1] = pos[:, base] - [0.0, 0.0, 0.2]  # stifle below the hip
        angle = np.radians(wanted[side])  # the shin turned back from the thigh's line
        shin = np.cos(np.pi - angle)[:, None] * [0, 0, -1] + np.sin(np.pi - angle)[:, None] * (
            -forward)
        pos[:, base + 2] = pos[:, base + 1] + 0.2 * shin
        joints[f"stifle_{side}"] = (base, base + 1, base + 2)
    angles = ja.sagittal_angles(pos, joints, trunk)
    assert angles["stifle_L"] == pytest.approx(wanted["L"], abs=1e-6)
    summary = ja.gait_cycle_summary(angles, footfalls)
    assert summary["stifle_L"]["strides"] == 2  # touchdowns at frames 100, 200, 300
    assert summary["stifle_L"]["range_deg"] == pytest.approx(40.0, abs=0.1)
    rom = symmetry.range_of_motion_symmetry(summary)["stifle"]
    assert rom["symmetry_index_percent"] == pytest.approx(100 * 10 / 35, abs=0.5)


def test_footfall_diagram_and_film_strip(entry):
    diagram = entry["footfall_diagram"]
    assert diagram["strides"] == pytest.approx(2.0)
    assert diagram["stride_s"] == pytest.approx(PERIOD, abs=0.01)
    lh = diagram["stances_percent"]["LH"]
    assert lh[0][0] == pytest.approx(0.0) and lh[0][1] == pytest.approx(65.0, abs=2.0)
    strip = entry["stick_figure"]
    assert np.asarray(strip["points_m"]).shape == (8, len(NAMES), 2)
    assert strip["phases_percent"][1] == pytest.approx(12.5)


def test_the_pdf_has_its_five_pages(entry, tmp_path):
    entries = [dict(entry, role=role, name=f"model walk {role}") for role in
               ("A", "A'", "B", "B'")]
    built = report.make_report(entries)
    assert built["changes"]["B -> B'"]["joint_range_difference_deg"]["hip_L"] == 0.0
    path = report_pdf.write_report_pdf(tmp_path / "report.pdf", built)
    data = path.read_bytes()
    assert data.startswith(b"%PDF")
    assert data.count(b"/Type /Page\n") + data.count(b"/Type /Page ") == 5
