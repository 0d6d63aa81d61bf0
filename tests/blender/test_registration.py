"""Registering the extension costs nothing: the heavy packages wait until they are needed.

Blender registers every enabled extension on every start, so an import at register time is
paid by every user on every start (1.8 s for scipy, matplotlib and the rest at once).
``benchmarks/startup.py`` measures the time; this checks the imports, in a new process.
"""

import json
import subprocess
import sys

import batch

HEAVY = {"scipy", "matplotlib", "ezc3d", "PIL", "numpy"}

REGISTER = f"""
import json, sys
import bpy
before = {{name.split(".")[0] for name in sys.modules}}
sys.path.insert(0, {str(batch.ROOT)!r})
import batch
batch.load_extension()
after = {{name.split(".")[0] for name in sys.modules}}
print(json.dumps({{"before": sorted(before), "added": sorted(after - before),
                  "registered": hasattr(bpy.types, "GAIT_OT_synthesize")}}))
sys.stdout.flush()
batch.skip_crashing_exit(0)
"""


def test_registering_imports_none_of_the_heavy_packages():
    done = subprocess.run([sys.executable, "-c", REGISTER], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stderr
    imports = json.loads(done.stdout.strip().splitlines()[-1])
    assert imports["registered"]
    assert not HEAVY & set(imports["added"]), imports["added"]
    # numpy may come with bpy itself (5.x does import it, 4.2 does not); never with us
    assert "gait_analogy_extension" in imports["added"]


SYNTHESIZE = f"""
import json, sys
sys.path.insert(0, {str(batch.ROOT)!r})
import batch
samples = batch.ROOT / "samples"
roles = ("--healthy", "--affected", "--target")
inputs = [part for role, stem in zip(roles, batch.DEMO_INPUTS)
          for part in (role, str(samples / (stem + ".bvh")))]
status = batch.main(["batch.py", "synthesize", "--no-cleanup", *inputs])
print(json.dumps({{"status": status,
                  "scipy": sorted(name for name in sys.modules if name.startswith("scipy"))}}))
sys.stdout.flush()
batch.skip_crashing_exit(0)
"""


def test_a_synthesis_of_bvh_files_imports_no_scipy():
    """Its rotations and banded solves are numpy's: scipy.spatial and scipy.linalg took a
    synthesis 0.15 s to import."""
    done = subprocess.run([sys.executable, "-c", SYNTHESIZE], capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, done.stderr
    result = json.loads(done.stdout.strip().splitlines()[-1])
    assert result == {"status": 0, "scipy": []}
