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
    """(empties in the collection "Eb015pi", all objects and meshes, timeline markers) of a
    saved .blend, read in a fresh process."""
    code = (
        "import bpy, sys\n"
        f"bpy.ops.wm.open_mainfile(filepath={str(path)!r})\n"
        "print(len(bpy.data.collections['Eb015pi'].objects),"
        " len(bpy.data.objects) + len(bpy.data.meshes),"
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


EMPTY_SCENES = """
import bpy, sys
sys.path.insert(0, {root!r})
import batch

def simple(struct, depth=0):
    values = {{}}
    for prop in struct.bl_rna.properties:
        name = prop.identifier
        if name in ("rna_type", "session_uid") or prop.type == "COLLECTION":
            continue
        value = getattr(struct, name)
        if prop.type == "POINTER":
            if isinstance(value, bpy.types.ID) or value is None:
                values[name] = getattr(value, "name", None)
            elif depth < 1:
                values[name] = simple(value, depth + 1)
        elif isinstance(value, set):
            values[name] = sorted(value)
        else:
            values[name] = value if isinstance(value, (bool, int, float, str)) else tuple(value)
    return values

def state():
    blocks = {{prop.identifier: sorted(block.name for block in getattr(bpy.data, prop.identifier))
              for prop in bpy.data.bl_rna.properties if prop.type == "COLLECTION"}}
    scene = bpy.context.scene
    return blocks, simple(scene), [layer.name for layer in scene.view_layers]

batch.load_extension()
batch._factory_startup_as_loaded = bpy.app.factory_startup and not bpy.data.filepath
assert batch._factory_startup_as_loaded
batch.empty_scene()  # the startup file's datablocks removed
quick = state()
batch.empty_scene()  # the factory file read again, emptied
print(quick == state(), sum(len(names) for names in quick[0].values()), flush=True)
batch.skip_crashing_exit(0)
"""


def test_the_first_empty_scene_is_the_factory_empty_file():
    # batch.py's first empty scene removes the startup file's datablocks instead of reading
    # the factory file again: the same datablocks and the same scene settings
    done = subprocess.run([sys.executable, "-c", EMPTY_SCENES.format(root=str(ROOT))],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    same, blocks = done.stdout.split()[-2:]
    assert same == "True"
    # a scene, its window manager and the factory workspaces with their screens
    assert int(blocks) == 1 + 1 + 2 * 11
