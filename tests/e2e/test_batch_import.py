"""``python batch.py import FILE.c3d --out FILE.blend`` in a subprocess, as users call it."""

import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import SHARED

ROOT = Path(__file__).resolve().parents[2]
CORPUS = SHARED / "c3d-corpus"
needs_corpus = pytest.mark.shared_data("c3d-corpus")


def batch(*args):
    return subprocess.run([sys.executable, str(ROOT / "batch.py"), *map(str, args)],
                          capture_output=True, text=True, timeout=300)


def blend_summary(path):
    """(empties in the collection "Eb015pi", all empties, timeline markers) of a saved .blend,
    read in a fresh process."""
    code = (
        "import bpy, sys\n"
        f"bpy.ops.wm.open_mainfile(filepath={str(path)!r})\n"
        "print(len(bpy.data.collections['Eb015pi'].objects),"
        " sum(o.type == 'EMPTY' for o in bpy.data.objects),"
        " len(bpy.context.scene.timeline_markers))\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=300, check=True)
    return tuple(int(n) for n in done.stdout.split()[-3:])


@needs_corpus
def test_import_a_good_file(tmp_path):
    out = tmp_path / "scenes" / "eb015.blend"
    done = batch("import", CORPUS / "c3d-org" / "Eb015pi.c3d", "--out", out)
    assert done.returncode == 0, done.stderr
    assert "26 markers, 450 frames at 50 Hz, 3 events" in done.stdout
    assert blend_summary(out) == (26, 26, 3)


@needs_corpus
def test_import_a_truncated_file_warns(tmp_path):
    out = tmp_path / "optotrak.blend"
    done = batch("import", CORPUS / "ezc3d-testfiles" / "Optotrak.c3d", "--out", out)
    assert done.returncode == 0, done.stderr
    assert "declares 1149 frames" in done.stdout + done.stderr
    assert out.is_file()


@needs_corpus
def test_import_a_corrupt_file(tmp_path):
    out = tmp_path / "bad.blend"
    done = batch("import", CORPUS / "c3d-org" / "bad_parameter_section.c3d", "--out", out)
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("gait-analogy: error: ")
    assert "bad_parameter_section.c3d: not a readable C3D file" in lines[0]
    assert not out.exists()


def test_import_a_file_that_is_not_c3d(tmp_path):
    path = tmp_path / "notes.c3d"
    path.write_text("not a capture\n" * 50)
    done = batch("import", path, "--out", tmp_path / "notes.blend")
    assert done.returncode == 2
    (line,) = done.stderr.strip().splitlines()
    assert "notes.c3d" in line and "does not start with a C3D header" in line
