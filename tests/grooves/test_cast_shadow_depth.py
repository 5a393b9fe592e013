"""A shadow cast by other geometry falls on a groove's floor where the
floor's own shadow rays say (grooved_shading.cpp): a floor d below the
surface under a light at elevation e sees the cast edge d / tan(e) further
from the caster than the surface does. One box groove along v seen straight
down, a wall beside it (out of view) whose shadow edge crosses the floor,
a sharp distant light 30 degrees high across the groove; the geometry
method's triangles put the floor at its real depth, and at 1 spp both
methods shade the pixel centre, so the floor must agree pixel for pixel."""
import math

import numpy as np
from pxr import UsdGeom

from furrow.render import RenderRequest, render
from stagekit import (bind, box_groove_along_v, distant_light, new_stage, ortho_camera, plane,
                      preview_material)

RES = 64
APERTURE = 0.8  # world units across the image: x in [-0.4, 0.4]
ELEVATION = 30.0
DEPTH = 0.1  # world (0.05 UV on the 2 x 2 plane)
HALF_WIDTH = 0.2  # the groove's floor spans x in (-0.2, 0.2)
FLOOR_EDGE = -0.1  # where the wall's shadow edge falls on the floor


def _stage(path, depth_uv=DEPTH / 2, edge_x=FLOOR_EDGE, wall=True):
    stage = new_stage(path)
    m = plane(stage, size=1.0)
    white = preview_material(stage, "/World/Mat", diffuseColor=(0.8, 0.8, 0.8), roughness=1.0,
                             useSpecularWorkflow=1, specularColor=(0.0, 0.0, 0.0))
    bind(m, white)
    ortho_camera(stage, aperture=10.0 * APERTURE, height=5.0)
    distant_light(stage, elevation_deg=ELEVATION, azimuth_deg=90.0, intensity=3.0)  # from +x
    if wall:  # along v at x = 0.5, as tall as puts its shadow edge at edge_x on the floor
        cot = 1.0 / math.tan(math.radians(ELEVATION))
        height = (0.5 - edge_x) / cot - 2 * depth_uv
        cube = UsdGeom.Cube.Define(stage, "/World/Wall")
        xf = UsdGeom.XformCommonAPI(cube)
        xf.SetTranslate((0.525, 0.0, height / 2))
        xf.SetScale((0.025, 1.0, height / 2))
        bind(cube, white)
    box_groove_along_v(stage, m, HALF_WIDTH, depth_uv)  # 0.2 UV wide: 0.4 world
    stage.Save()
    return str(path)


def _render(path, method):
    out = render(RenderRequest(stage=path, outputs=[], resolution=(RES, RES), method=method,
                               edge_spp=1))
    return out.image, out.stats


def _x():
    return (np.arange(RES) + 0.5) / RES * APERTURE - APERTURE / 2


def _floor_columns(x, away_from):
    """Floor pixel columns at least 1.5 pixels from the walls and from the
    given edges (the kernel integrates the groove's own shadow over the
    footprint, a centre ray does not)."""
    px = APERTURE / RES
    keep = np.abs(x) < HALF_WIDTH - 1.5 * px
    for e in away_from:
        keep &= np.abs(x - e) > 1.5 * px
    return np.nonzero(keep)[0]


def test_cast_shadow_edge_on_the_floor_matches_the_triangles(tmp_path):
    path = _stage(tmp_path / "wall.usda")
    (grooves, _), (geometry, _) = _render(path, "grooves"), _render(path, "geometry")
    x = _x()
    cot = 1.0 / math.tan(math.radians(ELEVATION))
    own = HALF_WIDTH - DEPTH * cot  # the groove's +x wall shades the floor beyond this
    cols = _floor_columns(x, [FLOOR_EDGE, own])
    rows = slice(8, RES - 8)
    g, r = grooves[rows][:, cols, 0], geometry[rows][:, cols, 0]
    assert np.all(np.isfinite(g))
    np.testing.assert_allclose(g, r, rtol=2e-4, atol=1e-6)
    lit = x[cols] < FLOOR_EDGE
    assert g[:, lit].min() > 0.05 and g[:, ~lit].max() == 0.0  # the edge is on the floor
    # From the surface's height the floor would be lit up to where the
    # surface's edge is, d / tan(30 deg) = 0.17 further: in this image, the
    # whole floor that the groove's own wall leaves lit.
    assert np.count_nonzero(~lit) >= 4


def test_shadow_rays_only_where_a_facet_is_deep_against_the_footprint(tmp_path):
    """Facets whose shadow ray would leave the surface within an eighth of
    the footprint's half-axis keep the footprint's own ray: a groove 1e-4
    deep casts no extra shadow ray, one 0.1 deep traces its floor's."""
    shallow = _stage(tmp_path / "shallow.usda", depth_uv=5e-5, wall=False)
    deep = _stage(tmp_path / "deep.usda", wall=False)
    _, s_shallow = _render(shallow, "grooves")
    _, s_deep = _render(deep, "grooves")
    assert s_shallow["counters"]["shadow_rays"] == RES * RES  # one light, one ray a pixel
    assert s_shallow["counters"]["facet_shadow_rays"] == 0
    extra = s_deep["counters"]["facet_shadow_rays"]
    assert extra > 0 and s_deep["counters"]["shadow_rays"] == RES * RES + extra
