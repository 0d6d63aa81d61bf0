"""Paws, footfalls and gait figures of armatures imported with Blender's own BVH importer."""

import re
from pathlib import Path

import bpy
import pytest
from gait_analogy_extension.gait_analogy.gait import footfall_patterns, metrics, strides
from gait_analogy_extension.scene import armature, files

from tools.made_up_dogs import synthetic

SAMPLES = Path(__file__).resolve().parents[2] / "samples"


def gait_of(obj):
    frames = obj.animation_data.action.frame_range
    names, heads, tails = armature.joint_positions(obj, int(frames[0]), int(frames[1]))
    parents = [names.index(b.parent.name) if b.parent else -1 for b in obj.pose.bones]
    return strides.analyse(names, parents, heads, tails, obj[files.FPS_KEY])


def test_paws_of_a_bvh_with_meaningless_bone_names(scene, tmp_path):
    text = (SAMPLES / "german_shepherd_healthy.bvh").read_text()
    names = re.findall(r"(?:ROOT|JOINT) (\S+)", text)
    for k, name in enumerate(sorted(names, key=len, reverse=True)):
        text = re.sub(rf"\b{name}\b", f"bone{k:02d}", text)
    renamed = {f"bone{k:02d}": name for k, name in enumerate(sorted(names, key=len,
                                                                        reverse=True))}
    path = tmp_path / "anonymous.bvh"
    path.write_text(text)
    gait = gait_of(files.import_bvh(bpy.context, path))
    found = {label: renamed[gait.names[j].removesuffix(".tail")] for label, j in
             gait.paws.items()}
    assert found == {"LH": "rear_paw_L", "LF": "front_paw_L",
                     "RH": "rear_paw_R", "RF": "front_paw_R"}
    dog = synthetic.breed("german_shepherd")
    figures = metrics.gait_figures(gait.tips, files.bvh_frame_rate(path), gait.footfalls)
    assert figures["pattern"].startswith("lateral-sequence walk")
    assert figures["stride_length_m"] == pytest.approx(dog.stride_length, rel=0.03)
    assert figures["cadence_strides_per_min"] == pytest.approx(60 * dog.stride_frequency,
                                                               rel=0.03)


def test_healthy_and_affected_samples_are_compatible_lateral_walks(scene):
    patterns = []
    for name in ("labrador_healthy", "labrador_hip_dysplasia", "german_shepherd_healthy"):
        patterns.append(gait_of(files.import_bvh(bpy.context, SAMPLES / f"{name}.bvh")).pattern)
    assert {p.name for p in patterns} == {"lateral-sequence walk"}
    footfall_patterns.check_compatible(patterns[0], patterns[2], "A", "B")
    footfall_patterns.check_compatible(patterns[1], patterns[2], "A'", "B")
