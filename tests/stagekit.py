"""The tests build stages with the same helpers as the example stages."""
import numpy as np

from furrow import authoring, patterns
from furrow.examples.scenekit import *  # noqa: F401,F403


def box_groove_along_v(stage, mesh, width_uv, depth_uv, u=0.5):
    """One square groove along v at u, past both ends of the st square,
    applied to mesh (its UV width and depth; a 2 x 2 plane's world sizes
    are twice these)."""
    prof = authoring.define_profile(stage, "/World/Grooves/Box",
                                    patterns.square_profile(width_uv, depth_uv))
    gset = authoring.define_groove_set(stage, "/World/Grooves/Set",
                                       [np.array([(u, -0.1), (u, 1.1)])], [prof])
    authoring.apply_groove_surface(mesh.GetPrim(), [gset])
