"""Preview bodies: a dog-shaped mesh bound to an armature's bones (one capsule per bone, an
Armature modifier, a vertex group per bone), so that playback and renders show a dog."""

import bpy
import numpy as np

from ..gait_analogy import body
from ..gait_analogy.gait.landmarks import find_trunk
from . import armature, gaits
from .keys import BODY_KEY


def add_preview_body(obj, collection, colour, *, paws=None, joints=None):
    """A new mesh object in ``collection``: ``obj``'s preview body, parented to it and deformed
    by it, in ``colour`` (RGBA, 0..1). ``paws`` names the paw bones where the paws found
    (:func:`gait_analogy.gait.paws.find_paws`) are not; ``joints`` ``(names, heads, tails)`` the
    bone positions over a motion that tells the paws and the head apart, as
    :func:`armature.joint_positions` gives them (by default over the action's frames).
    Returns the mesh object."""
    names, heads, tails = joints or armature.joint_positions(obj, *armature.frame_span(obj))
    found = gaits.paw_points(obj, names, heads, tails, paws)
    parents = found.parents
    head = find_trunk(parents, found.positions, found.paws).head
    bones = [obj.data.bones[name] for name in names]
    rest_heads = np.array([bone.head_local for bone in bones])
    rest_tails = np.array([bone.tail_local for bone in bones])
    geometry = body.preview_body(rest_heads, rest_tails, parents[:found.bones],
                                 found.paw_bones(), head)
    mesh = bpy.data.meshes.new(f"{obj.name} body")
    mesh.from_pydata(geometry.vertices.tolist(), [], geometry.faces)
    mesh.polygons.foreach_set("use_smooth", [True] * len(mesh.polygons))
    mesh.update()
    mesh.materials.append(solid_material(f"{obj.name} body", colour))
    body_obj = bpy.data.objects.new(f"{obj.name} body", mesh)
    collection.objects.link(body_obj)
    for j, name in enumerate(names):
        members = np.flatnonzero(geometry.bone == j)
        if members.size:
            body_obj.vertex_groups.new(name=name).add(members.tolist(), 1.0, "REPLACE")
    body_obj.parent = obj
    body_obj.matrix_parent_inverse.identity()
    modifier = body_obj.modifiers.new("Armature", "ARMATURE")
    modifier.object = obj
    body_obj[BODY_KEY] = obj.name
    return body_obj


def solid_material(name, colour):
    """A new material of one colour (RGBA, 0..1), as Workbench and the viewport show it."""
    material = bpy.data.materials.new(name)
    material.diffuse_color = colour
    return material
