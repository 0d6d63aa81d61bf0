"""The shared real dog captures, for the tests and the benchmark: where they are, how they are
imported (Blender's BVH importer at 0.01: the files are in centimetres) and how their paw
sliding is measured without the contact detector."""


import bpy
import numpy as np

from tests.conftest import SHARED, shared_path

CAPTURES = SHARED / "dog-captures"
FEET = {"LH": "LeftFoot", "LF": "LeftHand", "RH": "RightFoot", "RF": "RightHand"}
GAITS = {  # what the dog does in each capture (../shared/dog-captures/README.md)
    "D1_008_KAN01_001": "walk", "D1_053_KAN01_001": "walk", "D1_047z_KAN01_005": "walk",
    "D1_009_KAN01_002": "trot", "D1_010_KAN01_002": "gallop",
}


def capture(stem):
    """The path of a shared capture; the calling test fails (never skips) if it is missing."""
    return shared_path("dog-captures", f"{stem}.bvh")


def import_centimetre_bvh(path):
    """Blender's BVH importer at 0.01 (the captures are in centimetres); the new armature."""
    from gait_analogy_extension.scene import files

    before = set(bpy.data.objects)
    bpy.ops.import_anim.bvh(filepath=str(path), global_scale=0.01, frame_start=1,
                            use_fps_scale=False, update_scene_fps=False,
                            update_scene_duration=False, rotate_mode="NATIVE",
                            axis_forward="-Z", axis_up="Y")
    (obj,) = [o for o in bpy.data.objects if o not in before and o.type == "ARMATURE"]
    obj[files.FPS_KEY] = files.bvh_frame_rate(path)
    return obj


def low_sliding(obj, bones):
    """Mean over the paw ``bones`` of :func:`footplant.low_sliding` of their tips (m/s)."""
    from gait_analogy_extension.gait_analogy.gait import footplant
    from gait_analogy_extension.scene import armature

    names, _, tails = armature.joint_positions(obj, *armature.frame_span(obj))
    fps = armature.frame_rate(obj)
    return float(np.mean([footplant.low_sliding(tails[:, names.index(b)], fps)
                          for b in bones]))
