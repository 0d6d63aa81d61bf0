"""gait_analogy.capture.c3d_file on the real files of ../shared/c3d-corpus and on files written
here."""

import struct
import subprocess
import sys
from pathlib import Path

import ezc3d
import numpy as np
import pytest

from gait_analogy import GaitAnalogyError
from gait_analogy.capture import c3d_file
from gait_analogy.capture.c3d_file import Event, read_c3d, up_axis_rotation, write_c3d
from tests.conftest import SHARED

ROOT = Path(__file__).resolve().parents[2]
CORPUS = SHARED / "c3d-corpus"
needs_corpus = pytest.mark.shared_data("c3d-corpus")


def corpus(name):
    folder = "ezc3d-testfiles" if name in {"Optotrak", "FP_Type3", "Vicon", "BTS"} else "c3d-org"
    return CORPUS / folder / f"{name}.c3d"


_READ = {}


def read(name, backend="auto"):
    """Each corpus file is read once per backend per test session."""
    key = (name, backend)
    if key not in _READ:
        _READ[key] = read_c3d(corpus(name), backend=backend)
    return _READ[key]


@needs_corpus
def test_eb015pi_imports_with_gaps_as_gaps():
    capture = read("Eb015pi")
    assert capture.positions.shape == (450, 26, 3)
    assert capture.rate == 50.0 and capture.first_frame == 1 and capture.units == "mm"
    assert capture.reader == "python"
    gaps = ~capture.valid
    assert int(gaps.any(axis=0).sum()) == 10  # 10 markers with gaps
    assert np.isnan(capture.positions[gaps]).all()
    assert not (capture.positions[capture.valid] == 0).all(axis=1).any()  # no gap became 0,0,0
    # positions are metres: a walking subject inside a lab of a few metres
    assert 0.1 < np.nanmax(np.abs(capture.positions)) < 5.0
    assert [e.label for e in capture.events][:3] == ["RIC", "RHS", "RTO"]
    assert capture.events[0].time == pytest.approx(2.72, abs=1e-6)
    assert capture.warnings == ()


@needs_corpus
@pytest.mark.parametrize("name", ["Eb015pr", "Eb015vi", "Eb015vr", "Eb015si", "Eb015sr",
                                  "TESTDPI"])
def test_variants_of_one_trial_give_the_same_positions(name):
    reference, capture = read("Eb015pi"), read(name)
    assert capture.labels == reference.labels
    assert capture.rate == reference.rate and capture.first_frame == reference.first_frame
    assert np.array_equal(capture.valid, reference.valid)
    # the float files hold the integer files' values (multiples of POINT:SCALE = 0.0833 mm)
    # exactly, so every variant gives the same numbers
    np.testing.assert_array_equal(capture.positions, reference.positions)
    assert capture.events == reference.events


@needs_corpus
@pytest.mark.parametrize("name", ["Eb015si", "Eb015sr", "Dance"])
def test_files_ezc3d_refuses_are_read_by_the_own_parser(name):
    with pytest.raises(GaitAnalogyError, match="ezc3d"):
        read_c3d(corpus(name), backend="ezc3d")
    assert read(name).reader == "python"


@needs_corpus
@pytest.mark.parametrize("name", ["Eb015pi", "Eb015pr", "Eb015vi", "Eb015vr", "Vicon", "BTS"])
def test_both_readers_give_the_same_capture(name):
    first, second = read(name, "ezc3d"), read(name, "python")
    assert (first.reader, second.reader) == ("ezc3d", "python")
    np.testing.assert_array_equal(first.positions, second.positions)
    for attribute in ("labels", "subjects", "rate", "first_frame", "units", "events",
                      "measurements", "screen", "warnings"):
        assert getattr(first, attribute) == getattr(second, attribute), attribute


@needs_corpus
def test_gait_raw_reports_the_markers_never_seen():
    capture = read("gait-raw")
    assert capture.positions.shape == (142, 27, 3)
    assert (~capture.valid).mean() == pytest.approx(0.545, abs=0.005)
    never = [capture.labels[i] for i in np.flatnonzero(~capture.valid.any(axis=0))]
    assert len(never) == 14
    (warning,) = [w for w in capture.warnings if "never seen" in w]
    assert warning.startswith("14 of the 27 markers") and all(label in warning for label in never)


@needs_corpus
def test_basketball_warns_that_no_point_is_valid():
    capture = read("basketball")
    assert capture.positions.shape == (34, 22, 3)
    assert np.isnan(capture.positions).all()
    assert capture.units == ""
    assert any("No point in the file is valid" in w for w in capture.warnings)
    assert any("POINT:UNITS is missing" in w for w in capture.warnings)
    assert capture.labels[:2] == ("2000", "2001")


@needs_corpus
def test_dance_with_float_analog_offset():
    capture = read("Dance")
    assert capture.positions.shape == (499, 40, 3)
    assert capture.rate == pytest.approx(65.05, abs=0.01)
    assert capture.valid.mean() > 0.9
    # X is up in its data (the floor at 0, a dancer's head at 1.77 m), although POINT:Y_SCREEN
    # says +Z: the user picks the up axis
    assert capture.up_axis == "+Z"
    assert np.nanmin(capture.positions[..., 0]) > 0.0
    assert 1.6 < np.nanmax(capture.positions[..., 0]) < 2.0


@needs_corpus
def test_bad_parameter_section_is_a_clear_error():
    with pytest.raises(GaitAnalogyError, match="bad_parameter_section.c3d: not a readable C3D"):
        read_c3d(corpus("bad_parameter_section"))


@needs_corpus
def test_optotrak_imports_the_frames_found_and_says_so():
    capture = read("Optotrak")
    assert capture.positions.shape == (29, 54, 3)
    (warning,) = [w for w in capture.warnings if "declares" in w]
    assert "1149 frames" in warning and "holds 29" in warning


@needs_corpus
def test_fp_type3_keeps_its_own_frame_numbers():
    capture = read("FP_Type3")
    assert capture.first_frame == 1166 and capture.frame_count == 2
    assert capture.times == pytest.approx([1165 / 250, 1166 / 250])
    assert capture.up_axis == "-Z"


@needs_corpus
def test_vicon_subject_prefixes_are_removed_consistently():
    capture = read("Vicon")
    assert capture.positions.shape == (580, 51, 3) and capture.rate == 100.0
    assert not any(":" in label for label in capture.labels)
    assert capture.subjects.count("boite") == 8 and capture.subjects.count("Daphnee") == 43
    assert capture.labels[0] == "gauche_ext" and capture.full_labels[0] == "boite:gauche_ext"
    assert capture.full_labels[8] == "Daphnee:ASISr"
    assert capture.events == ()  # EVENT:USED is 0 in this file


@needs_corpus
def test_bts_labels_stay_readable():
    capture = read("BTS")
    assert capture.positions.shape == (675, 22, 3) and capture.rate == 100.0
    assert capture.labels[:3] == ("c7", "r should", "l should")
    assert (~capture.valid).mean() == pytest.approx(0.52, abs=0.01)
    assert capture.up_axis == "+Y"


def walk(frames=240, markers=5, seed=0):
    rng = np.random.default_rng(seed)
    t = np.arange(frames)[:, None] / 120.0
    positions = np.stack([0.8 * t + rng.uniform(0, 1, markers),
                          0.05 * np.sin(6 * t) + rng.uniform(0, 1, markers),
                          0.3 + 0.02 * np.cos(9 * t) + rng.uniform(0, 0.5, markers)], axis=2)
    positions[30:55, 1] = np.nan
    positions[:10, markers - 1] = np.nan
    return positions


@pytest.mark.parametrize("backend", ["ezc3d", "python"])
def test_writer_round_trip(tmp_path, backend):
    positions = walk()
    labels = ["LASI", "RASI", "LKNE", "RKNE", "T10"]
    events = [Event("Foot Strike", "Left", 0.25), Event("Foot Off", "Right", 75.5)]
    sizes = {"marker_diameter": 14.0, "elbow_width": 41.5}
    path = tmp_path / "walk.c3d"
    write_c3d(path, labels, positions, 120.0, first_frame=7, events=events, measurements=sizes)
    capture = read_c3d(path, backend=backend)
    assert capture.labels == tuple(labels) and capture.rate == 120.0
    assert capture.first_frame == 7 and capture.units == "mm"
    assert np.array_equal(capture.valid, np.isfinite(positions).all(axis=2))
    np.testing.assert_allclose(capture.positions, positions, atol=1e-7)  # float32 storage
    assert capture.events == tuple(events)
    assert capture.measurements == sizes
    assert capture.up_axis == "+Z" and capture.warnings == ()


def test_captures_longer_than_65535_frames_keep_every_frame(tmp_path):
    positions = walk(frames=70_000, markers=2)
    path = tmp_path / "long.c3d"
    write_c3d(path, ["A", "B"], positions, 200.0)
    capture = read_c3d(path)
    assert capture.frame_count == 70_000 and capture.warnings == ()
    with pytest.raises(GaitAnalogyError, match="at most 65535 frames"):
        read_c3d(path, backend="ezc3d")
    np.testing.assert_allclose(capture.positions[-5:], positions[-5:], atol=1e-7)


def test_data_sections_of_more_than_65535_words_are_read_whole(tmp_path):
    # 300 markers x 120 frames: 144,000 words, past what the header's 16-bit words can count
    # (numpy 2 keeps their arithmetic in uint16).
    positions = walk(frames=120, markers=300)
    path = tmp_path / "wide.c3d"
    write_c3d(path, [f"M{i}" for i in range(300)], positions, 100.0)
    capture = read_c3d(path, backend="python")
    assert capture.positions.shape == (120, 300, 3) and capture.warnings == ()
    np.testing.assert_allclose(capture.positions, positions, atol=1e-7)


def test_ezc3d_reads_what_the_own_parser_refuses(tmp_path):
    path = tmp_path / "walk.c3d"
    positions = walk()
    write_c3d(path, ["A", "B", "C", "D", "E"], positions, 120.0)
    data = bytearray(path.read_bytes())
    data[20:24] = struct.pack("<f", 119.0)  # header rate no longer POINT:RATE
    path.write_bytes(bytes(data))
    with pytest.raises(GaitAnalogyError, match="inconsistent frame rate"):
        read_c3d(path, backend="python")
    capture = read_c3d(path)
    assert capture.reader == "ezc3d" and capture.rate == 120.0
    np.testing.assert_allclose(capture.positions, positions, atol=1e-7)


def test_truncated_file_imports_what_is_there_with_a_warning(tmp_path):
    path = tmp_path / "walk.c3d"
    write_c3d(path, ["A", "B", "C", "D", "E"], walk(), 120.0)
    data = path.read_bytes()
    start = (int.from_bytes(data[16:18], "little") - 1) * 512  # header word 9: data block
    cut = tmp_path / "cut.c3d"
    cut.write_bytes(data[: start + 140 * 5 * 16])  # 140 frames of 5 float markers
    capture = read_c3d(cut)
    assert capture.frame_count == 140
    assert any("declares 240 frames" in w and "holds 140" in w for w in capture.warnings)


def test_measurements_from_vicon_style_parameters(tmp_path):
    path = tmp_path / "static.c3d"
    write_c3d(path, ["A"], np.zeros((3, 1, 3)), 100.0)
    capture = ezc3d.c3d(str(path))
    capture.add_parameter("PROCESSING", "MarkerDiameter", 9.5)
    capture.add_parameter("PROCESSING", "LeftCarpusWidth", 30.0)
    capture.add_parameter("PROCESSING", "RightCarpusWidth", 34.0)
    capture.add_parameter("PROCESSING", "Bodymass", 31.0)
    capture.write(str(path))
    assert read_c3d(path).measurements == {"marker_diameter": 9.5, "carpus_width": 32.0}


def test_units_and_prefix_clashes(tmp_path):
    path = tmp_path / "two.c3d"
    write_c3d(path, ["Rex:LASI", "Fido:LASI"], np.full((4, 2, 3), 0.5), 100.0)
    capture = ezc3d.c3d(str(path))
    capture["parameters"]["POINT"]["UNITS"]["value"] = ["cm"]
    capture.write(str(path))
    capture = read_c3d(path)
    np.testing.assert_allclose(capture.positions, 5.0)  # 500 (written as mm) read as cm
    assert capture.labels == ("Rex:LASI", "Fido:LASI") and capture.subjects == ("", "")
    assert any("same label" in w for w in capture.warnings)


def test_a_file_without_one_valid_point_is_read_with_one_warning(tmp_path):
    path = tmp_path / "walk.c3d"
    write_c3d(path, ["A"], np.full((5, 1, 3), np.nan), 100.0)
    capture = read_c3d(path)
    assert capture.labels == ("A",) and np.isnan(capture.positions).all()
    (warning,) = capture.warnings
    assert "No point in the file is valid" in warning


@pytest.mark.parametrize("content, message", [
    (b"", "does not start with a C3D header"),
    (b"hello, this is text" * 100, "does not start with a C3D header"),
])
def test_files_that_are_not_c3d(tmp_path, content, message):
    path = tmp_path / "notes.c3d"
    path.write_bytes(content)
    with pytest.raises(GaitAnalogyError, match=message) as error:
        read_c3d(path)
    assert str(path) in str(error.value)


def test_a_parameter_section_of_too_many_entries_is_an_error(tmp_path):
    # read in this process: a corrupt section of millions of tiny entries must not take
    # gigabytes of Blender's memory
    entries = 100_001
    entry = struct.pack("<bbsh", 1, 1, b"A", 4) + struct.pack("<bB", 1, 0)  # 7 bytes, no data
    section = bytes([1, 80, 0, 84]) + entry * entries
    blocks = -(-len(section) // 512)
    header = bytearray(512)
    header[0], header[1] = 2, 0x50
    # 1 point, no analog channels, frame 1 to 1, float storage, data after the section, 100 Hz
    struct.pack_into("<HHHHHfHHf", header, 2, 1, 0, 1, 1, 0, -1.0, 2 + blocks, 0, 100.0)
    path = tmp_path / "many.c3d"
    path.write_bytes(bytes(header) + section.ljust(512 * blocks, b"\0") + bytes(512))
    with pytest.raises(GaitAnalogyError, match="more than 100000 entries") as error:
        read_c3d(path)
    assert str(path) in str(error.value)


def test_missing_file(tmp_path):
    with pytest.raises(GaitAnalogyError, match="no such file"):
        read_c3d(tmp_path / "absent.c3d")


def refused_by_the_own_reader(path):
    """A small C3D file at ``path`` whose header rate disagrees with POINT:RATE, which the own
    reader refuses and ezc3d reads (in the reader child)."""
    write_c3d(path, ["A"], np.zeros((3, 1, 3)), 120.0)
    data = bytearray(path.read_bytes())
    data[20:24] = struct.pack("<f", 119.0)
    path.write_bytes(bytes(data))
    return path


def with_fake_reader(tmp_path, monkeypatch, code):
    """A small C3D file that goes to ezc3d, and the reader child replaced by a script running
    ``code``."""
    script = tmp_path / "reader.py"
    script.write_text(code)
    monkeypatch.setattr(c3d_file, "CHILD", script)
    return refused_by_the_own_reader(tmp_path / "walk.c3d")


def test_a_reader_killed_by_a_signal_is_an_error(tmp_path, monkeypatch):
    path = with_fake_reader(tmp_path, monkeypatch,
                            "import os, signal\nos.kill(os.getpid(), signal.SIGSEGV)\n")
    with pytest.raises(GaitAnalogyError, match="killed by SIGSEGV after inconsistent frame rate"
                       ) as error:
        read_c3d(path)
    assert str(path) in str(error.value)


def test_a_reader_that_hangs_is_stopped(tmp_path, monkeypatch):
    path = with_fake_reader(tmp_path, monkeypatch, "import time\ntime.sleep(30)\n")
    with pytest.raises(GaitAnalogyError, match="longer than 1 s"):
        read_c3d(path, timeout=1.0)


def test_a_file_the_own_reader_reads_starts_no_child(tmp_path, monkeypatch):
    # the own reader is pure Python in this process: the child, which would die here, is for
    # ezc3d alone
    path = with_fake_reader(tmp_path, monkeypatch,
                            "import os, signal\nos.kill(os.getpid(), signal.SIGSEGV)\n")
    write_c3d(path, ["A"], np.zeros((3, 1, 3)), 100.0)
    assert read_c3d(path).frame_count == 3
    with pytest.raises(GaitAnalogyError, match="killed by SIGSEGV"):
        read_c3d(path, backend="ezc3d")


@pytest.mark.parametrize("up", ["+X", "-X", "+Y", "-Y", "+Z", "-Z"])
def test_up_axis_rotation_takes_up_to_z(up):
    rotation = up_axis_rotation(up)
    axis = np.zeros(3)
    axis["XYZ".index(up[1])] = 1.0 if up[0] == "+" else -1.0
    np.testing.assert_allclose(rotation @ axis, [0, 0, 1])
    np.testing.assert_allclose(rotation @ rotation.T, np.eye(3))
    assert np.linalg.det(rotation) == pytest.approx(1.0)


def test_the_core_does_not_import_bpy():
    code = "import sys, gait_analogy.capture.c3d_file; print('bpy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "False"


@pytest.mark.parametrize("dont_write", [False, True])
def test_the_reader_child_keeps_its_bytecode_where_the_host_does(tmp_path, dont_write):
    # the child runs isolated (-I), which ignores the environment: it is told the host's
    # cache settings, and runs from its bytecode there instead of compiling itself each time
    path = refused_by_the_own_reader(tmp_path / "walk.c3d")
    cache = tmp_path / "cache"
    env = {"PATH": "/usr/bin:/bin", "PYTHONPYCACHEPREFIX": str(cache)}
    if dont_write:
        env["PYTHONDONTWRITEBYTECODE"] = "1"
    code = ("from gait_analogy.capture.c3d_file import read_c3d; "
            f"print(read_c3d({str(path)!r}).frame_count)")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                         env=env, check=True)
    assert out.stdout.strip() == "3"
    children = [p.name for p in cache.rglob("c3d_child*.pyc")]
    assert children == ([] if dont_write else [f"c3d_child.{sys.implementation.cache_tag}.pyc"])
