"""A light at a finite distance lights each facet from the facet's own depth
(grooved_shading.cpp): a groove floor 0.1 below the surface under a point
light 0.4 above it receives (0.4 / 0.5)^2 of the irradiance the top would,
before the cosine. Checked against the geometry method, whose triangles put
the floor at its real depth (1 spp: both shade the pixel centre, so they must
agree to float rounding), and against the inverse-square law directly."""
import numpy as np
import pytest
from pxr import UsdGeom

from furrow.render import RenderRequest, render
from stagekit import (bind, box_groove_along_v, new_stage, ortho_camera, plane,
                      preview_material, sphere_light)

RES = 64
APERTURE = 0.8  # world units across the image: u in [0.3, 0.7]
LIGHT = (0.05, 0.0, 0.4)  # world; the plane is 2 x 2 at z = 0, st = [0, 1]^2 (s = 2)


def _stage(path, depth_uv, light=LIGHT, tilt_deg=0.0):
    """One square groove along v at u = 0.5, 0.2 UV (0.4 world) wide, seen
    straight down (or tilted about v), a matte white-ish plane without a
    specular lobe, so radiance is albedo / pi times irradiance times cos."""
    stage = new_stage(path)
    m = plane(stage, size=1.0)
    bind(m, preview_material(stage, "/World/Mat", diffuseColor=(0.8, 0.8, 0.8), roughness=1.0,
                             useSpecularWorkflow=1, specularColor=(0.0, 0.0, 0.0)))
    cam = ortho_camera(stage, aperture=10.0 * APERTURE, height=5.0)
    t = np.radians(tilt_deg)
    UsdGeom.XformCommonAPI(cam).SetTranslate((5.0 * np.sin(t), 0.0, 5.0 * np.cos(t)))
    UsdGeom.XformCommonAPI(cam).SetRotate((0.0, tilt_deg, 0.0))
    sphere_light(stage, "/World/Lamp", light, intensity=1.0)
    box_groove_along_v(stage, m, 0.2, depth_uv)
    stage.Save()
    return str(path)


def _render(path, method):
    return render(RenderRequest(stage=path, outputs=[], resolution=(RES, RES), method=method,
                                edge_spp=1)).image


def _floor_columns():
    """Pixel columns whose footprint lies on the floor, clear of the walls:
    world x in (-0.18, 0.18) (the floor spans +-0.2)."""
    x = (np.arange(RES) + 0.5) / RES * APERTURE - APERTURE / 2
    return np.nonzero(np.abs(x) < 0.18)[0], x


def test_floor_lit_from_its_depth_matches_the_triangles(tmp_path):
    path = _stage(tmp_path / "box.usda", depth_uv=0.05)
    grooves, geometry = _render(path, "grooves"), _render(path, "geometry")
    cols, _ = _floor_columns()
    g, r = grooves[:, cols, :3], geometry[:, cols, :3]
    assert np.all(np.isfinite(g)) and g.min() > 0
    np.testing.assert_allclose(g, r, rtol=2e-4)
    # The whole image too: tops and walls (unseen from straight above).
    rows = slice(8, RES - 8)
    err = np.sqrt(np.mean((grooves[rows, :, :3] - geometry[rows, :, :3]) ** 2))
    assert err <= 2e-3 * np.sqrt(np.mean(geometry[rows, :, :3] ** 2))


def test_floor_follows_the_inverse_square_law(tmp_path):
    """Floor pixel (x, y) against the same render's radiance law:
    L = k cos(theta) / d^2 at the floor point (x, y, -0.1), with k fitted on
    one pixel: every floor pixel must follow the law, which a floor lit
    from the surface's height (d measured to z = 0) does not."""
    path = _stage(tmp_path / "box.usda", depth_uv=0.05)
    img = _render(path, "grooves")[..., 0].astype(float)
    cols, x = _floor_columns()
    y = (np.arange(RES) + 0.5) / RES * APERTURE - APERTURE / 2
    X, Y = np.meshgrid(x[cols], -y, indexing="xy")  # image rows go down: -v
    rows = slice(8, RES - 8)
    X, Y = X[rows], Y[rows]
    h = LIGHT[2] + 0.1
    d2 = (X - LIGHT[0]) ** 2 + (Y - LIGHT[1]) ** 2 + h * h
    law = h / d2 ** 1.5
    seen = img[rows][:, cols]
    k = seen / law
    assert k.std() / k.mean() < 2e-4
    # Measured from the top surface instead, the fit would spread by %.
    h0 = LIGHT[2]
    wrong = h0 / ((X - LIGHT[0]) ** 2 + (Y - LIGHT[1]) ** 2 + h0 * h0) ** 1.5
    k0 = seen / wrong
    assert k0.std() / k0.mean() > 20 * k.std() / k.mean()


@pytest.mark.parametrize("tilt", [30.0, 60.0])
def test_tilted_views_see_walls_and_floor_like_the_triangles(tmp_path, tilt):
    """Walls and floor in view: the grooves method at 1 spp against the
    geometry method at 64 spp (the walls' lit parts are weighed at the
    facet's mid-height: an approximation, so a tolerance)."""
    path = _stage(tmp_path / "box.usda", depth_uv=0.05, tilt_deg=tilt)
    grooves = _render(path, "grooves")
    geometry = render(RenderRequest(stage=path, outputs=[], resolution=(RES, RES),
                                    method="geometry", spp=64)).image
    rows = slice(8, RES - 8)
    a, b = grooves[rows, :, :3], geometry[rows, :, :3]
    assert np.all(np.isfinite(a))
    assert np.sqrt(np.mean((a - b) ** 2)) <= 0.01 * np.sqrt(np.mean(b ** 2))
