"""Scene delegate: reads a USD stage with pxr and hands flat arrays to the
C++ render core (furrow._core), one adapter per prim family as in Hydra."""
__all__ = ["SceneDelegate", "TranslatedScene"]


def __getattr__(name):
    """Load the scene delegate (and with it the render core, ~0.3 s) on first
    use, so that commands needing only furrow.delegate.limits start fast."""
    if name in __all__:
        from . import scene_delegate
        return getattr(scene_delegate, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
