"""batch.py leaves the temporary folder it shares with other programs and other runs alone."""

import os
import subprocess
import sys

import batch

# Blender's paths hold at most 1,024 characters: in a temporary folder this deep it cannot make
# its session folder ("blender_XXXXXX") and works in the temporary folder itself.
DEPTH = 1012


def deep_folder(root):
    folder = str(root)
    while len(folder) < DEPTH:
        folder = os.path.join(folder, "d" * min(200, DEPTH - len(folder) - 1))
    os.makedirs(folder)
    return folder


def test_a_run_without_a_session_folder_keeps_the_temporary_folders_files(tmp_path):
    shared = deep_folder(tmp_path / "tmp")
    others = [os.path.join(shared, "other_program.txt"),
              os.path.join(shared, "other_run", "walk.c3d")]
    os.makedirs(os.path.dirname(others[1]))
    for path in others:
        with open(path, "w") as handle:
            handle.write("not batch.py's\n")
    done = subprocess.run(
        [sys.executable, str(batch.ROOT / "batch.py"), "synthesize",
         "--healthy", tmp_path / "missing.bvh", "--affected", tmp_path / "missing.bvh",
         "--target", tmp_path / "missing.bvh"],
        capture_output=True, text=True, timeout=120, env={**os.environ, "TMPDIR": shared})
    assert "falling back" in done.stdout + done.stderr, "Blender made a session folder"
    assert done.returncode == batch.EXIT_BAD_INPUT, done.stderr
    assert "missing.bvh: no such file" in done.stderr
    assert all(os.path.isfile(path) for path in others), "batch.py removed others' files"
