"""The report of A, A', B, B' as JSON and as a figure, on the hip dysplasia case."""

import json

import numpy as np
import pytest

from gait_analogy import skeleton as sk
from gait_analogy.errors import GaitAnalogyError
from gait_analogy.gait import footfalls as ff
from gait_analogy.gait import metrics, report
from tools.made_up_dogs import synthetic as sy

LAB, GSD = sy.breed("labrador"), sy.breed("german_shepherd")
HD = sy.condition("hip_dysplasia")


@pytest.fixture(scope="module")
def case():
    """Role -> (name, dog, motion): the hip dysplasia case with the known B'."""
    return {
        "A": ("Labrador, healthy", LAB, sy.walk(LAB, strides=3)),
        "A'": ("Labrador, hip dysplasia", LAB,
               sy.apply_condition(sy.walk(LAB, strides=3), HD, LAB)),
        "B": ("German Shepherd, healthy", GSD, sy.walk(GSD, strides=3, phase=0.3)),
        "B'": ("German Shepherd, hip dysplasia", GSD,
               sy.apply_condition(sy.walk(GSD, strides=3, phase=0.3), HD, GSD)),
    }


def entries_of(case):
    entries, curves, strides = [], {}, {}
    for role, (name, dog, motion) in case.items():
        tips = ff.paw_tips(sk.canine(dog.proportions), motion)
        footfalls = ff.find_footfalls(tips, motion.fps)
        figures = metrics.gait_figures(tips, motion.fps, footfalls)
        rom = metrics.range_of_motion(motion, metrics.canine_rom_dofs())
        entries.append({"role": role, "name": name, **figures, "range_of_motion": rom})
        label = f"{role}: {name}"
        curves[label] = {dof: motion.curve(dof) for dof in report.FIGURE_DOFS}
        strides[label] = footfalls.touchdowns("LH")
    return entries, curves, strides


def test_report_puts_the_condition_and_the_analogy_side_by_side(case, tmp_path):
    entries, _, _ = entries_of(case)
    built = report.make_report(entries, notes=["A' holds 3.00 strides."])
    path = report.write_report_json(tmp_path / "report.json", built)
    loaded = json.loads(path.read_text())
    assert loaded == built
    assert loaded["format"] == "gait-analogy report"
    assert [m["role"] for m in loaded["motions"]] == ["A", "A'", "B", "B'"]
    assert loaded["motions"][3]["name"] == "German Shepherd, hip dysplasia"
    assert loaded["notes"] == ["A' holds 3.00 strides."]
    for pair in ("A -> A'", "B -> B'"):
        change = loaded["changes"][pair]
        assert change["range_of_motion_ratio"]["hip_L"] == pytest.approx(0.6, abs=0.02)
        assert change["range_of_motion_ratio"]["elbow_L"] == pytest.approx(1.0, abs=0.04)
        assert change["cadence_ratio"] == pytest.approx(1 / HD.duration_scale, rel=0.03)
        assert change["duration_ratio"] == pytest.approx(HD.duration_scale, rel=0.01)
    b = loaded["motions"][2]
    assert b["stride_length_m"] == pytest.approx(GSD.stride_length, rel=0.02)
    assert b["paws"]["RF"]["stance_duty_factor"] == pytest.approx(GSD.duty_factor, abs=0.04)
    assert b["range_of_motion"]["hip_L"]["dof"] == "thigh_L.rot_y"


def test_report_values_become_plain_json():
    built = report.make_report([{"role": "B", "name": "x", "speed_m_s": np.float32(0.5),
                                 "frames": np.int64(3), "bad": float("nan"),
                                 "curve": np.arange(3.0)}])
    text = json.dumps(built, allow_nan=False)
    assert '"bad": null' in text and '"curve": [0.0, 1.0, 2.0]' in text
    with pytest.raises(GaitAnalogyError, match="role and a name"):
        report.make_report([{"name": "x"}])


def test_unwritable_report_names_the_file(tmp_path):
    target = tmp_path / "missing" / "report.json"
    with pytest.raises(GaitAnalogyError, match="missing/report.json"):
        report.write_report_json(target, report.make_report([]))


def test_figure_draws_every_motion_with_its_strides(case, tmp_path):
    from matplotlib.image import imread

    _, curves, strides = entries_of(case)
    path = report.write_figure(tmp_path / "figure.png", curves, strides, fps=60.0,
                               title="Hip dysplasia", emphasis=[list(curves)[-1]])
    image = imread(path)
    assert image.shape[1] == pytest.approx(2 * 6.4 * 110, abs=2)  # two panels side by side
    pixels = image[..., :3].reshape(-1, 3)
    for colour in ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728"):  # the four motions' lines
        rgb = np.array([int(colour[i: i + 2], 16) for i in (1, 3, 5)]) / 255
        assert (np.abs(pixels - rgb).max(axis=1) < 0.02).sum() > 500, colour


def test_figure_needs_the_curves_it_draws(case, tmp_path):
    _, curves, strides = entries_of(case)
    label = next(iter(curves))
    curves[label].pop("thigh_L.rot_z")
    with pytest.raises(GaitAnalogyError, match="has no curve for thigh_L.rot_z"):
        report.write_figure(tmp_path / "f.png", curves, strides, fps=60.0)
