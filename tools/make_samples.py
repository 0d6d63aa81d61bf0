"""Write the bundled sample captures into ``samples/``: BVH (through Blender's exporter) and
C3D marker captures with their measurement JSON.

    python tools/make_samples.py [FOLDER]

Made-up dogs from ``tools.made_up_dogs.synthetic``: three strides of a lateral-sequence
walk. BVH at 60 fps, with 0.3 degree of joint-angle noise, a healthy dog's paw tips then held
still through their stances (``tools.made_up_dogs.planting``; an affected dog's condition is a
change of its joint curves, which moves its paws); C3D at 100 Hz with the 63 appendix-B markers
on the skin (``tools.made_up_dogs.synthetic_markers``: soft-tissue wobble, 1 mm noise, four
short gaps) and ``<name>.json`` beside each. Fixed seeds: the files come out the same on every run.
"""

import sys
from pathlib import Path

import bpy

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
import batch  # noqa: E402

SAMPLES = {
    # file stem: (breed, condition or None, noise seed)
    "labrador_healthy": ("labrador", None, 1),
    "labrador_hip_dysplasia": ("labrador", "hip_dysplasia", 2),
    "german_shepherd_healthy": ("german_shepherd", None, 3),
    "golden_retriever_healthy_1": ("golden_retriever", None, 4),
    "golden_retriever_healthy_2": ("golden_retriever", None, 5),
    "golden_retriever_muscular_dystrophy_1": ("golden_retriever", "muscular_dystrophy", 6),
    "golden_retriever_muscular_dystrophy_2": ("golden_retriever", "muscular_dystrophy", 7),
    "golden_retriever_muscular_dystrophy_3": ("golden_retriever", "muscular_dystrophy", 8),
}
FPS = 60.0
NOISE_DEG = 0.3
C3D_RATE = 100.0


def sample_motion(breed_name, condition_name, seed, *, noise=True, strides=3):
    """The skeleton and motion of one sample (noise-free with ``noise=False``); a healthy
    dog's paws are planted through their stances after the noise."""
    from gait_analogy_extension.gait_analogy import skeleton

    from tools.made_up_dogs import planting, synthetic

    dog = synthetic.breed(breed_name)
    motion = synthetic.walk(dog, strides=strides, fps=FPS)
    if condition_name is not None:
        motion = synthetic.apply_condition(motion, synthetic.condition(condition_name), dog)
    if noise:
        motion = synthetic.add_noise(motion, degrees=NOISE_DEG, metres=0.0, seed=seed)
    skel = skeleton.canine(dog.proportions)
    return skel, motion if condition_name else planting.plant_paws(skel, motion)


def write_bvh(path, skel, motion):
    """Build the armature in a fresh scene and export it with Blender's BVH exporter."""
    from gait_analogy_extension.scene import armature, files

    batch.empty_scene()
    obj = armature.create_armature(bpy.context, bpy.context.scene.collection, Path(path).stem,
                                   skel, motion)
    files.export_bvh(bpy.context, obj, path, motion.fps, motion.frames)


def write_capture(path, breed_name, condition_name, seed):
    """The sample as a C3D marker capture with ``<name>.json`` beside it."""
    from tools.made_up_dogs import synthetic_markers

    synthetic_markers.write_sample(path, breed_name, condition_name, fps=C3D_RATE, seed=seed)


def main(folder):
    batch.load_extension()
    folder.mkdir(parents=True, exist_ok=True)
    for stem, (breed_name, condition_name, seed) in SAMPLES.items():
        write_bvh(folder / f"{stem}.bvh", *sample_motion(breed_name, condition_name, seed))
        print(folder / f"{stem}.bvh")
        write_capture(folder / f"{stem}.c3d", breed_name, condition_name, seed)
        print(folder / f"{stem}.c3d")


if __name__ == "__main__":
    root = Path(__file__).resolve().parent.parent
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else root / "samples")
