"""Task objects (peg, base with a hole, handle) generated with trimesh from task parameters.

The names below are imported on first use (PEP 562), so importing a registry of this package (as the
plug-in loader does) needs neither trimesh nor scipy: the GPU machine trains without them.
"""
__all__ = ["SHAPES", "ObjectAsset", "make_object"]


def __getattr__(name):
    if name in __all__:
        from demobot.objects import shapes

        return getattr(shapes, name)
    raise AttributeError(f"module 'demobot.objects' has no attribute '{name}'")
