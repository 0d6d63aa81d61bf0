"""Names of the custom properties the extension stores on objects and collections.

They live in a module that imports nothing, so that operators' ``poll()`` can read them while
registering the extension costs no import of the scene layer's numpy and scipy users.
"""

RESULT_KEY = "gait_analogy_result"  # B' armature: "A : A' :: B"
INPUT_KEYS = {"A": "gait_healthy", "A'": "gait_affected", "B": "gait_target"}  # B' properties
TARGET_FRAMES_KEY = "gait_target_frames"  # B' property: B's first and last frame B' spans
ROLE_KEY = "gait_compare_role"  # property of a compare layout's copies, labels and bodies
LAYOUT_KEY = "gait_compare_layout"  # collection property: the B' it compares
PREVIEW_SIZE = (480, 540)  # pixels of each view of the preview video: four lanes stacked


def find_layout(scene):
    """The scene's most recent compare layout collection, or None."""
    layouts = [c for c in scene.collection.children_recursive if LAYOUT_KEY in c]
    return layouts[-1] if layouts else None
