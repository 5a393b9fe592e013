"""UsdLux lights in the documented units (docs/conventions.md)."""
import math

import numpy as np
import pytest
from pxr import Gf, UsdGeom, UsdLux

from furrow.render import RenderRequest, render
from stagekit import bind, distant_light, new_stage, ortho_camera, plane, preview_material

ALBEDO = 0.5


def _scene(tmp_path):
    stage = new_stage(tmp_path / "s.usda")
    m = plane(stage, size=2.0)
    bind(m, preview_material(stage, "/World/Mat", diffuseColor=(ALBEDO,) * 3,
                             useSpecularWorkflow=1, specularColor=(0, 0, 0)))
    ortho_camera(stage, aperture=20.0)
    return stage


def _render(tmp_path, stage, res=(33, 33)):
    stage.Save()
    return render(RenderRequest(stage=str(tmp_path / "s.usda"), outputs=[str(tmp_path / "o.exr")],
                                resolution=res)).image


def _lambert_fresnel(cos_l):
    """(1 - F) for the view straight down and the light at cos_l."""
    L = np.array([math.sqrt(max(0, 1 - cos_l ** 2)), 0, cos_l])
    E = np.array([0, 0, 1.0])
    H = (E + L) / np.linalg.norm(E + L)
    return 1 - (1 - E @ H) ** 5


def test_point_light_falls_off_with_inverse_square(tmp_path):
    stage = _scene(tmp_path)
    light = UsdLux.SphereLight.Define(stage, "/World/Bulb")
    light.CreateTreatAsPointAttr(True)
    light.CreateIntensityAttr(8.0)
    light.CreateSpecularAttr(0.0)
    UsdGeom.XformCommonAPI(light).SetTranslate((0, 0, 2.0))
    img = _render(tmp_path, stage)
    # Centre pixel (0, 0, 0): d = 2, cos = 1.
    centre = img[16, 16, 0]
    assert centre == pytest.approx(ALBEDO / math.pi * 8.0 / 4.0 * _lambert_fresnel(1.0), rel=1e-3)
    # A pixel at x = 1.0 (pixel width 2 / 33): d^2 = 5, cos = 2 / sqrt(5).
    px = 16 + round(1.0 / (2.0 / 33))
    x = (px + 0.5) * 2.0 / 33 - 1.0
    d2 = x * x + 4.0
    cos_l = 2.0 / math.sqrt(d2)
    want = ALBEDO / math.pi * 8.0 / d2 * cos_l * _lambert_fresnel(cos_l)
    assert img[16, px, 0] == pytest.approx(want, rel=2e-3)


def test_sphere_light_radius_and_normalize(tmp_path):
    stage = _scene(tmp_path)
    light = UsdLux.SphereLight.Define(stage, "/World/Bulb")
    light.CreateRadiusAttr(0.1)
    light.CreateIntensityAttr(100.0)
    light.CreateSpecularAttr(0.0)
    UsdGeom.XformCommonAPI(light).SetTranslate((0, 0, 2.0))
    unnormalised = _render(tmp_path, stage)[16, 16, 0]
    light.CreateNormalizeAttr(True)
    normalised = _render(tmp_path, stage)[16, 16, 0]
    base = ALBEDO / math.pi / 4.0 * _lambert_fresnel(1.0)
    assert unnormalised == pytest.approx(base * 100.0 * math.pi * 0.01, rel=1e-3)
    assert normalised == pytest.approx(base * 100.0 / 4.0, rel=1e-3)


def test_unnormalised_distant_light_is_luminance_times_solid_angle(tmp_path):
    stage = _scene(tmp_path)
    distant_light(stage, elevation_deg=90.0, intensity=50000.0, normalize=False, angle=0.53)
    img = _render(tmp_path, stage)
    omega = 2 * math.pi * (1 - math.cos(math.radians(0.53) / 2))
    assert img[16, 16, 0] == pytest.approx(ALBEDO / math.pi * 50000.0 * omega, rel=1e-3)


def test_diffuse_multiplier_and_color(tmp_path):
    stage = _scene(tmp_path)
    light = distant_light(stage, elevation_deg=90.0, intensity=2.0)
    light.CreateColorAttr(Gf.Vec3f(1.0, 0.5, 0.25))
    light.CreateDiffuseAttr(0.5)
    img = _render(tmp_path, stage)
    want = ALBEDO / math.pi * 2.0 * 0.5 * np.array([1.0, 0.5, 0.25])
    assert np.allclose(img[16, 16, :3], want, rtol=1e-4)


def test_light_below_the_surface_adds_nothing_and_casts_no_ray(tmp_path):
    stage = _scene(tmp_path)
    distant_light(stage, elevation_deg=-10.0, intensity=5.0)
    stage.Save()
    out = render(RenderRequest(stage=str(tmp_path / "s.usda"), outputs=[str(tmp_path / "o.exr")],
                               resolution=(8, 8)))
    assert (out.image[..., :3] == 0).all()
    assert out.stats["counters"]["shadow_rays"] == 0


def test_occluder_casts_a_shadow(tmp_path):
    stage = _scene(tmp_path)
    blocker = plane(stage, "/World/Blocker", size=0.25, st=False, z=0.5)
    UsdGeom.XformCommonAPI(blocker).SetTranslate((0.25, 0.0, 0))
    # Light at 45 degrees towards -Y: the 0.5 x 0.5 blocker's shadow lands
    # 0.5 units away from it, entirely on the plane and beside the blocker.
    distant_light(stage, elevation_deg=45.0, intensity=1.0)
    img = _render(tmp_path, stage, res=(40, 40))
    dark = (img[..., 0] == 0).sum()
    shadow_pixels = 0.25 / 4.0 * 40 * 40  # blocker area / visible area
    assert dark == pytest.approx(shadow_pixels, rel=0.15)
