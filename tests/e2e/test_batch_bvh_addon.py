"""batch.py in a Blender whose BVH add-on is turned off: one line saying how to turn it on."""

import subprocess
import sys

import batch
from tests.e2e.conftest import SAMPLES

# Turns the add-on off as a user's preferences would, then runs batch.py as its own script.
OFF_THEN_BATCH = ("import runpy, sys, bpy, addon_utils; addon_utils.disable('io_anim_bvh'); "
                  "sys.argv = sys.argv[1:]; runpy.run_path(sys.argv[0], run_name='__main__')")


def test_bvh_inputs_with_the_add_on_off_exit_2_with_how_to_enable_it(tmp_path):
    healthy = SAMPLES / "labrador_healthy.bvh"
    done = subprocess.run(
        [sys.executable, "-c", OFF_THEN_BATCH, str(batch.ROOT / "batch.py"), "synthesize",
         "--healthy", str(healthy), "--affected", str(SAMPLES / "labrador_hip_dysplasia.bvh"),
         "--target", str(SAMPLES / "german_shepherd_healthy.bvh"),
         "--out", str(tmp_path / "result.blend")],
        capture_output=True, text=True, timeout=300)
    assert done.returncode == 2, done.stdout + done.stderr
    assert done.stderr.strip().splitlines() == [
        f"gait-analogy: error: {healthy}: cannot import it: Blender's BVH add-on (io_anim_bvh) "
        'is disabled: enable "BioVision Motion Capture (BVH) format" in Edit > Preferences > '
        'Add-ons (or run bpy.ops.preferences.addon_enable(module="io_anim_bvh"))'
    ]
    assert "Traceback" not in done.stdout + done.stderr
    assert not (tmp_path / "result.blend").exists()
