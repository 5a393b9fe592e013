"""Grooved test scenes: a 2 x 2 plane (st = [0, 1]^2, so s = 2) under an
orthographic camera, with straight parallel grooves along v (image columns)."""
import math

import numpy as np
from pxr import UsdGeom

from furrow import authoring, patterns
from furrow.render import RenderRequest, render
from stagekit import (bind, distant_light, new_stage, ortho_camera, perspective_camera, plane,
                      preview_material)


def grooved_plane(path, profile, count=20, view_tilt_deg=0.0, light_elev=60.0, light_azim=90.0,
                  lights=True, roughness=0.5, paths=None, curve="linear", wrap="nonperiodic",
                  materials=(), facet_material_indices=None):
    """Grooves along v at u = (i + 0.5) / count; the camera looks down,
    tilted by view_tilt_deg about the v axis (towards +u) so that its view
    direction lies in the cross-section plane. Its aperture (8 cos(tilt)
    tenths of a unit wide) always frames u in [0.3, 0.7]."""
    stage = new_stage(path)
    m = plane(stage, size=1.0)
    bind(m, preview_material(stage, "/World/Mat", diffuseColor=(0.6, 0.5, 0.4),
                             roughness=roughness))
    t = np.radians(view_tilt_deg)
    cam = ortho_camera(stage, aperture=8.0 * np.cos(t), height=5.0)
    api = UsdGeom.XformCommonAPI(cam)
    api.SetTranslate((5.0 * np.sin(t), 0.0, 5.0 * np.cos(t)))
    api.SetRotate((0.0, view_tilt_deg, 0.0))
    if lights:
        distant_light(stage, elevation_deg=light_elev, azimuth_deg=light_azim, intensity=3.0,
                      specular=1.0)
    if paths is None:
        u = (np.arange(count) + 0.5) / count
        paths = [np.array([(x, -0.1), (x, 1.1)]) for x in u]
    mats = [preview_material(stage, f"/World/Facet{i}", **kw).GetPath()
            for i, kw in enumerate(materials)]
    prof = authoring.define_profile(stage, "/World/Grooves/Profile", profile, materials=mats,
                                    facet_material_indices=facet_material_indices)
    gset = authoring.define_groove_set(stage, "/World/Grooves/Set", paths, [prof], type=curve,
                                       wrap=wrap)
    authoring.apply_groove_surface(m.GetPrim(), [gset])
    stage.Save()
    return stage


def render_stats(path, res=(64, 64), **kw):
    out = render(RenderRequest(stage=str(path), outputs=[], resolution=res, **kw))
    return out.image, out.stats


def border_stage(path, near, light_deg=40.0, crossing=False, wall=False, v=(0.0, 1.0)):
    """Three V grooves along v from edge to edge of the plane [-1, 1]^2 (UV
    [0, 1]^2), seen 15 degrees above it looking at its near border (v = 0,
    y = -1, from outside the surface) or its far border (v = 1, y = 1, from
    over the surface); with `wall`, an emissive wall stands behind the far
    border (the scene the off-surface part sees)."""
    st = new_stage(path)
    m = plane(st, size=1.0)
    bind(m, preview_material(st, "/World/Mat", diffuseColor=(0.8, 0.8, 0.8), roughness=0.6))
    e = math.radians(15)
    edge = -1.0 if near else 1.0
    perspective_camera(st, "/World/Cam", eye=(0.0, edge - 0.6 * math.cos(e), 0.6 * math.sin(e)),
                       target=(0.0, edge, 0.0), aspect=1.0)
    distant_light(st, elevation_deg=light_deg, azimuth_deg=30.0, intensity=3.0)
    if wall:
        w = UsdGeom.Mesh.Define(st, "/World/Wall")
        w.CreatePointsAttr([(-2, 1.3, -1), (2, 1.3, -1), (2, 1.3, 1), (-2, 1.3, 1)])
        w.CreateFaceVertexCountsAttr([4])
        w.CreateFaceVertexIndicesAttr([0, 1, 2, 3])
        bind(w, preview_material(st, "/World/WallMat", diffuseColor=(0.0, 0.0, 0.0),
                                 emissiveColor=(0.1, 0.2, 0.6)))
    prof = authoring.define_profile(st, "/World/Grooves/V", patterns.v_profile(0.02, 0.01))
    paths = [np.array([(u, v[0]), (u, v[1])]) for u in (0.45, 0.5, 0.55)]
    if crossing:
        paths.append(np.array([(0.0, 0.97), (1.0, 0.97)]))
    gset = authoring.define_groove_set(st, "/World/Grooves/Set", paths, [prof])
    authoring.apply_groove_surface(m.GetPrim(), [gset])
    st.Save()
    return str(path)
