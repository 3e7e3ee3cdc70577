"""Task objects (peg, base with a hole, handle) generated with trimesh from task parameters."""
from demobot.objects.shapes import SHAPES, ObjectAsset, make_object

__all__ = ["SHAPES", "ObjectAsset", "make_object"]
