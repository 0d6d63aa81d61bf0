"""Names of the custom properties the extension stores on objects and collections.

Every key starts with ``gait_analogy_``. Files saved by older versions hold the keys under their
former names (``OLD_NAMES``); ``read`` and ``holds`` try the current name, then the former one,
so such files still open in Compare, keep their frame rate and their footskate helpers.
They live in a module that imports nothing, so that operators' ``poll()`` can read them while
registering the extension costs no import of the scene layer's numpy and scipy users.
"""

FPS_KEY = "gait_analogy_fps"  # armature: a capture's own frame rate (Hz), if not the scene's
RESULT_KEY = "gait_analogy_result"  # B' armature: "A : A' :: B"
INPUT_KEYS = {"A": "gait_analogy_healthy", "A'": "gait_analogy_affected",
              "B": "gait_analogy_target"}  # B' properties: the names of its three inputs
TARGET_FRAMES_KEY = "gait_analogy_target_frames"  # B': B's first and last frame B' spans
ROLE_KEY = "gait_analogy_compare_role"  # compare layout's copies, labels and bodies: their role
LAYOUT_KEY = "gait_analogy_compare_layout"  # collection: the B' it compares
BODY_KEY = "gait_analogy_body_of"  # preview body mesh: the armature it is the body of
VIEW_KEY = "gait_analogy_preview_view"  # preview camera: "side" or "top"
HELPER_KEY = "gait_analogy_footskate_of"  # footskate helper empty: the armature it serves
FOOTSKATE_KEY = "gait_analogy_footskate"  # armature: the last footskate cleanup's summary
PLANTS_KEY = "gait_analogy_footplants"  # armature: per paw bone, its plants' frame ranges
LABEL_KEY = "gait_analogy_c3d_label"  # marker empty: the marker's full C3D label
SOURCE_KEY = "gait_analogy_c3d_file"  # marker empty: the C3D file it was read from

OLD_NAMES = {
    INPUT_KEYS["A"]: "gait_healthy", INPUT_KEYS["A'"]: "gait_affected",
    INPUT_KEYS["B"]: "gait_target", TARGET_FRAMES_KEY: "gait_target_frames",
    ROLE_KEY: "gait_compare_role", LAYOUT_KEY: "gait_compare_layout",
    BODY_KEY: "gait_preview_body", VIEW_KEY: "gait_preview_view",
    HELPER_KEY: "gait_footskate_of", FOOTSKATE_KEY: "gait_footskate",
    PLANTS_KEY: "gait_footplants", LABEL_KEY: "c3d_label", SOURCE_KEY: "c3d_file",
}  # current key -> the name older versions saved it under

PREVIEW_SIZE = (480, 540)  # pixels of each view of the preview video: four lanes stacked


def holds(block, key):
    """Whether the object or collection ``block`` has ``key`` under its current or former name."""
    return key in block or OLD_NAMES.get(key, key) in block


def read(block, key, default=None):
    """The value of ``key`` on ``block`` (its current name, else its former one), or ``default``."""
    if key in block:
        return block[key]
    return block.get(OLD_NAMES.get(key, key), default)


def find_layout(scene):
    """The scene's most recent compare layout collection, or None."""
    layouts = [c for c in scene.collection.children_recursive if holds(c, LAYOUT_KEY)]
    return layouts[-1] if layouts else None
