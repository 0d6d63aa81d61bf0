"""Checks shared by the operators' ``poll()``: each says why a button is grey."""


def active_animated_armature(cls, context, purpose):
    """True if the active object is an armature with an action; else sets the poll message.

    ``purpose`` ends the message: "The active armature has no action to {purpose}".
    """
    obj = context.active_object
    if obj is None or obj.type != "ARMATURE":
        cls.poll_message_set("Make an armature the active object")
        return False
    if obj.animation_data is None or obj.animation_data.action is None:
        cls.poll_message_set(f"The active armature has no action to {purpose}")
        return False
    return True


def marker_empties(collection):
    """The empties of ``collection``: one per marker in a marker collection."""
    return [obj for obj in collection.objects if obj.type == "EMPTY"]
