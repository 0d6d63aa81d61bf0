"""The armatures of a ``gait.synthesize`` call from a script, as its role properties."""


def armatures(healthy, affected, target):
    """``gait.synthesize`` keyword arguments naming each role's armatures: a name or a list of
    names per role, each an item ``{"name": ...}`` of the role's collection."""
    roles = {"healthy": healthy, "affected": affected, "target": target}
    return {role: [{"name": name} for name in ([names] if isinstance(names, str) else names)]
            for role, names in roles.items()}
