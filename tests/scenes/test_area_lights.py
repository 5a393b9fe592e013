"""UsdLux area and dome lights (issue 11): a diffuse plane under each light
type matches the light's irradiance, integrated numerically over the light
(its area, its cone, the hemisphere, or the dome texture's texels), within
1% at high spp. The plane's response is UsdPreviewSurface's diffuse lobe,
albedo / pi (1 - F) cos with Schlick F (F0 0, F90 1), so the reference
integrates exactly that; the lights' specular multiplier is 0."""
import math

import numpy as np
import pytest
from pxr import Gf, Sdf, UsdGeom, UsdLux

from furrow import _core
from furrow.render import RenderRequest, render
from stagekit import bind, new_stage, ortho_camera, plane, preview_material

ALBEDO = 0.5
SPP = 4096


def _response(wi):
    """Radiance towards +Z per unit radiance arriving along unit wi (N, 3),
    times the cosine: albedo / pi (1 - (1 - E.H)^5) cos."""
    e = np.array([0.0, 0.0, 1.0])
    h = wi + e
    h /= np.linalg.norm(h, axis=-1, keepdims=True)
    cos = np.clip(wi[..., 2], 0, None)
    return ALBEDO / math.pi * (1 - (1 - h @ e) ** 5) * cos


def _area_reference(points, normals, areas, radiance=1.0, two_sided=False):
    """Sum over light surface elements (emitting along their normals)."""
    d = points
    dist = np.linalg.norm(d, axis=-1)
    wi = d / dist[:, None]
    cos_l = -np.einsum("ij,ij->i", wi, normals)
    if two_sided:
        cos_l = np.abs(cos_l)
    w = np.where(cos_l > 0, cos_l, 0) * areas / dist ** 2
    return radiance * float((_response(wi) * w).sum())


def _grid(n):
    return (np.arange(n) + 0.5) / n


def _scene(tmp_path):
    stage = new_stage(tmp_path / "s.usda")
    m = plane(stage, size=3.0)
    bind(m, preview_material(stage, "/World/Mat", diffuseColor=(ALBEDO,) * 3,
                             useSpecularWorkflow=1, specularColor=(0, 0, 0)))
    # 0.02 scene units across 4 pixels: every sample shades (nearly) the origin.
    ortho_camera(stage, aperture=0.2)
    return stage


def _measure(tmp_path, stage):
    stage.Save()
    img = render(RenderRequest(stage=str(tmp_path / "s.usda"), outputs=[], resolution=(4, 4),
                               spp=SPP)).image
    return float(img[..., 0].mean()), img


def _light(stage, kind, path="/World/Light", translate=(0, 0, 0), rotate=None):
    light = getattr(UsdLux, kind).Define(stage, path)
    light.CreateIntensityAttr(1.0)
    light.CreateSpecularAttr(0.0)
    api = UsdGeom.XformCommonAPI(light)
    api.SetTranslate(Gf.Vec3d(*translate))
    if rotate:
        api.SetRotate(Gf.Vec3f(*rotate))
    return light


def test_rect_light(tmp_path):
    stage = _scene(tmp_path)
    light = _light(stage, "RectLight", translate=(0.3, 0.2, 1.0))
    light.CreateWidthAttr(1.0)
    light.CreateHeightAttr(0.5)
    got, _ = _measure(tmp_path, stage)
    u, v = np.meshgrid(_grid(400) - 0.5, (_grid(200) - 0.5) * 0.5, indexing="ij")
    pts = np.stack([0.3 + u.ravel(), 0.2 + v.ravel(), np.ones(u.size)], -1)
    ref = _area_reference(pts, np.tile([0, 0, -1.0], (len(pts), 1)),
                          np.full(len(pts), 0.5 / u.size))
    assert got == pytest.approx(ref, rel=0.01)


def test_disk_light(tmp_path):
    stage = _scene(tmp_path)
    light = _light(stage, "DiskLight", translate=(0.2, 0.0, 0.8))
    light.CreateRadiusAttr(0.5)
    got, _ = _measure(tmp_path, stage)
    r, phi = np.meshgrid(_grid(300) * 0.5, _grid(300) * 2 * math.pi, indexing="ij")
    pts = np.stack([0.2 + (r * np.cos(phi)).ravel(), (r * np.sin(phi)).ravel(),
                    np.full(r.size, 0.8)], -1)
    areas = (r * (0.5 / 300) * (2 * math.pi / 300)).ravel()
    ref = _area_reference(pts, np.tile([0, 0, -1.0], (len(pts), 1)), areas)
    assert got == pytest.approx(ref, rel=0.01)


def test_sphere_light(tmp_path):
    stage = _scene(tmp_path)
    light = _light(stage, "SphereLight", translate=(0.4, 0.1, 1.0))
    light.CreateRadiusAttr(0.3)
    light.CreateTreatAsPointAttr(False)
    got, _ = _measure(tmp_path, stage)
    c = np.array([0.4, 0.1, 1.0])
    theta, phi = np.meshgrid(_grid(300) * math.pi, _grid(600) * 2 * math.pi, indexing="ij")
    n = np.stack([(np.sin(theta) * np.cos(phi)).ravel(), (np.sin(theta) * np.sin(phi)).ravel(),
                  np.cos(theta).ravel()], -1)
    areas = (0.09 * np.sin(theta) * (math.pi / 300) * (2 * math.pi / 600)).ravel()
    ref = _area_reference(c + 0.3 * n, n, areas)  # the far side faces away: cos_l < 0
    assert got == pytest.approx(ref, rel=0.01)
    # The classic closed form for a sphere fully above the horizon, Lambert only.
    d2 = c @ c
    assert ref == pytest.approx(ALBEDO / math.pi * math.pi * 0.09 / d2 * c[2] / math.sqrt(d2),
                                rel=0.05)  # (1 - F) is within 5% of 1 here


def test_cylinder_light(tmp_path):
    stage = _scene(tmp_path)
    light = _light(stage, "CylinderLight", translate=(0.0, 0.0, 0.6))
    light.CreateRadiusAttr(0.1)
    light.CreateLengthAttr(1.0)
    got, _ = _measure(tmp_path, stage)
    x, phi = np.meshgrid(_grid(400) - 0.5, _grid(400) * 2 * math.pi, indexing="ij")
    n = np.stack([np.zeros(x.size), np.cos(phi).ravel(), np.sin(phi).ravel()], -1)
    pts = np.stack([x.ravel(), np.zeros(x.size), np.full(x.size, 0.6)], -1) + 0.1 * n
    areas = np.full(x.size, 2 * math.pi * 0.1 * 1.0 / x.size)
    ref = _area_reference(pts, n, areas)
    assert got == pytest.approx(ref, rel=0.01)


def _hemisphere(radiance_of):
    """Integral of radiance_of(wi) times the response over the upper hemisphere."""
    theta, phi = np.meshgrid(_grid(400) * math.pi / 2, _grid(800) * 2 * math.pi, indexing="ij")
    wi = np.stack([np.sin(theta) * np.cos(phi), np.sin(theta) * np.sin(phi), np.cos(theta)], -1)
    dw = np.sin(theta) * (math.pi / 2 / 400) * (2 * math.pi / 800)
    return float((radiance_of(wi) * _response(wi) * dw).sum())


def test_uniform_dome_light(tmp_path):
    stage = _scene(tmp_path)
    _light(stage, "DomeLight").GetIntensityAttr().Set(2.0)
    got, img = _measure(tmp_path, stage)
    assert got == pytest.approx(_hemisphere(lambda wi: 2.0), rel=0.01)
    # Lambert alone would be albedo * intensity; (1 - F) takes a little.
    assert 0.9 * ALBEDO * 2.0 < got < ALBEDO * 2.0


def test_textured_dome_light_against_its_texels(tmp_path):
    """A 32 x 16 lat-long texture of random texels, importance sampled; the
    reference integrates each texel's patch of directions, mapped as Storm
    maps lat-long domes (+Y zenith, turned to +Z on this Z-up stage)."""
    rng = np.random.default_rng(7)
    tex = rng.uniform(0.0, 4.0, (16, 32, 3)).astype(np.float32)
    tex[2:4, 5:9] = 40.0  # a bright patch, high in the sky
    rgba = np.concatenate([tex, np.ones((16, 32, 1), np.float32)], -1)
    _core.write_image(str(tmp_path / "sky.exr"), rgba)
    stage = _scene(tmp_path)
    dome = _light(stage, "DomeLight")
    dome.CreateTextureFileAttr(Sdf.AssetPath("./sky.exr"))
    got, _ = _measure(tmp_path, stage)

    def radiance_of(wi):
        lx, ly, lz = wi[..., 0], wi[..., 2], -wi[..., 1]  # world Z up -> the dome's Y up
        u = ((np.arctan2(lz, lx) + 0.5 * math.pi) / (2 * math.pi)) % 1.0
        v = np.arccos(np.clip(ly, -1, 1)) / math.pi
        return tex[np.minimum((v * 16).astype(int), 15), np.minimum((u * 32).astype(int), 31), 0]
    ref = _hemisphere(radiance_of)
    assert got == pytest.approx(ref, rel=0.01)


def test_exposure_color_temperature_and_diffuse_multiplier(tmp_path):
    stage = _scene(tmp_path)
    light = _light(stage, "DiskLight", translate=(0, 0, 1.0))
    got_plain, _ = _measure(tmp_path, stage)
    light.CreateExposureAttr(1.0)
    light.CreateDiffuseAttr(0.5)
    light.CreateEnableColorTemperatureAttr(True)
    light.CreateColorTemperatureAttr(3000.0)
    stage.Save()
    img = render(RenderRequest(stage=str(tmp_path / "s.usda"), outputs=[], resolution=(4, 4),
                               spp=SPP)).image
    rgb = img[..., :3].mean(axis=(0, 1))
    want = np.array(UsdLux.BlackbodyTemperatureAsRgb(3000.0)) * got_plain  # 2^1 * 0.5 = 1
    assert rgb == pytest.approx(want, rel=0.01)


def test_shaping_cone_limits_a_spot_light(tmp_path):
    stage = new_stage(tmp_path / "s.usda")
    bind(plane(stage, size=3.0), preview_material(stage, "/World/Mat", diffuseColor=(0.5,) * 3))
    ortho_camera(stage, aperture=30.0)
    light = _light(stage, "SphereLight", translate=(0, 0, 1.0))
    light.CreateRadiusAttr(0.01)
    UsdLux.ShapingAPI.Apply(light.GetPrim()).CreateShapingConeAngleAttr(30.0)
    got, img = _measure(tmp_path, stage)
    stage.Save()
    img = render(RenderRequest(stage=str(tmp_path / "s.usda"), outputs=[], resolution=(31, 31),
                               spp=4)).image
    # The cone of half-angle 30 degrees meets the plane 1 unit below within
    # tan(30) = 0.577 of the centre: 6 pixels of 0.097.
    row = img[15, :, 0]
    assert row[15] > 0 and row[15 + 4] > 0
    assert row[15 + 7] == 0 and row[15 - 7] == 0


def test_glossy_reflection_of_a_large_light_converges(tmp_path):
    """Multiple importance sampling: a near-mirror (roughness 0.1) reflecting
    a 1 x 1 rect light. Light samples alone rarely land in the narrow lobe
    (measured: a pixel-to-pixel deviation of 340% of the mean at 16 spp);
    with BSDF samples weighted by the power heuristic it is 7%."""
    stage = new_stage(tmp_path / "s.usda")
    bind(plane(stage, size=3.0), preview_material(
        stage, "/World/Mat", diffuseColor=(0, 0, 0), useSpecularWorkflow=1,
        specularColor=(0.9, 0.9, 0.9), roughness=0.1))
    ortho_camera(stage, aperture=0.2)
    light = UsdLux.RectLight.Define(stage, "/World/Light")
    UsdGeom.XformCommonAPI(light).SetTranslate(Gf.Vec3d(0, 0, 1))
    stage.Save()

    def pixels(spp):
        return render(RenderRequest(stage=str(tmp_path / "s.usda"), outputs=[],
                                    resolution=(8, 8), spp=spp)).image[..., 0]
    noisy, converged = pixels(16), pixels(4096)
    assert noisy.std() / noisy.mean() < 0.15
    assert noisy.mean() == pytest.approx(converged.mean(), rel=0.02)
