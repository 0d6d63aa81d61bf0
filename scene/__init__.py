"""Blender-side readers and writers: core data to and from objects, armatures and actions."""
