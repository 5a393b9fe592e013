"""Scene delegate: reads a USD stage with pxr and hands flat arrays to the
C++ render core (furrow._core), one adapter per prim family as in Hydra."""
from .scene_delegate import SceneDelegate, TranslatedScene

__all__ = ["SceneDelegate", "TranslatedScene"]
