"""Section 6.3 (not in the paper): glossy and diffuse inter-reflection,
groove:glossyDirections directions sampled from each glossy facet's
UsdPreviewSurface lobe (and a plain glossy surface's) and traced like a
mirror's beams. Checked against an independent quadrature of Storm's BRDF
(the directional albedo), the geometry method's triangles at high spp, a
furnace, the bounce budget and thread counts."""
import math

import numpy as np
import pytest
from pxr import Sdf, UsdGeom, UsdLux, UsdRender

from furrow.render import RenderRequest, render
from grooves.scenes import grooved_plane
from stagekit import bind, distant_light, new_stage, ortho_camera, plane, preview_material

V45 = [(-0.01, 0.0), (0.0, -0.02), (0.01, 0.0)]
DEEP_V = [(-0.005, 0.0), (0.0, -0.04), (0.005, 0.0)]
PAINT = dict(diffuseColor=(0.8, 0.8, 0.8), roughness=0.6)
WHITE_METAL = dict(diffuseColor=(1.0, 1.0, 1.0), roughness=0.3, metallic=1.0)


def furnace(stage):
    """Radiance 1 from every direction without a light to sample: an
    emissive sphere around the scene (its own lobe reflects nothing: no
    diffuse, F0 = 0 seen head-on from its centre) and a DomeLight of
    intensity 0 (no camera headlight)."""
    sky = UsdGeom.Sphere.Define(stage, "/World/Sky")
    sky.CreateRadiusAttr(100.0)
    bind(sky, preview_material(stage, "/World/SkyMat", diffuseColor=(0.0, 0.0, 0.0),
                               emissiveColor=(1.0, 1.0, 1.0), useSpecularWorkflow=1,
                               specularColor=(0.0, 0.0, 0.0)))
    UsdLux.DomeLight.Define(stage, "/World/Dome").CreateIntensityAttr(0.0)


def settings(stage, **attrs):
    rs = UsdRender.Settings.Define(stage, "/Render/Settings")
    rs.GetPrim().ApplyAPI("GrooveRenderSettingsAPI")
    for name, value in attrs.items():
        rs.GetPrim().CreateAttribute(f"groove:{name}", Sdf.ValueTypeNames.Int).Set(value)
    rs.CreateCameraRel().SetTargets(["/World/Cam"])


def glossy_grooves(path, material, light="distant", profile=V45, tilt=30.0, **attrs):
    stage = grooved_plane(path, profile, count=20, view_tilt_deg=tilt, lights=False)
    bind(stage.GetPrimAtPath("/World/Plane"), preview_material(stage, "/World/Glossy", **material))
    if light == "distant":  # in the cross-section plane: exact direct light, no sampling noise
        distant_light(stage, elevation_deg=60.0, azimuth_deg=0.0, intensity=3.0, specular=1.0)
    else:
        furnace(stage)
    if attrs:
        settings(stage, **attrs)
    stage.Save()


def columns(path, res=(32, 8), **kw):
    out = render(RenderRequest(stage=str(path), outputs=[], resolution=res, **kw))
    return out.image[..., :3].mean(axis=(0, 2)), out


def rel_rmse(a, b):
    return math.sqrt(float(np.mean((a - b) ** 2))) / math.sqrt(float(np.mean(b ** 2)))


# -- an independent reference: Storm's UsdPreviewSurface by quadrature ------

def storm_albedo(theta, diffuse, roughness, metallic, ior=1.5, n=(600, 1200)):
    """The directional albedo of Storm's previewSurface (Lambert x (1 - F),
    GGX alpha = roughness^2, Schlick-Smith k = alpha / 2, Schlick Fresnel
    between the metallic workflow's F0 and F90) for a viewer at angle theta,
    by a midpoint rule over the hemisphere."""
    E = np.array([math.sin(theta), 0.0, math.cos(theta)])
    t = (np.arange(n[0]) + 0.5) / n[0] * (math.pi / 2)
    p = (np.arange(n[1]) + 0.5) / n[1] * (2 * math.pi)
    T, P = np.meshgrid(t, p, indexing="ij")
    L = np.stack([np.sin(T) * np.cos(P), np.sin(T) * np.sin(P), np.cos(T)], -1)
    H = L + E
    H /= np.linalg.norm(H, axis=-1, keepdims=True)
    nl, ne, nh, eh = L[..., 2], E[2], H[..., 2], H @ E
    a = roughness ** 2
    D = a * a / (math.pi * (nh * nh * (a * a - 1) + 1) ** 2)
    k = a / 2
    G = (ne / (ne * (1 - k) + k)) * (nl / (nl * (1 - k) + k))
    R = ((1 - ior) / (1 + ior)) ** 2
    spec_color = (1 - metallic) * 1.0 + metallic * diffuse
    f0 = (1 - metallic) * spec_color * R + metallic * spec_color
    F = f0 + (spec_color - f0) * (1 - eh) ** 5
    f = diffuse / math.pi * (1 - metallic) * (1 - F) + F * D * G / (4 * ne * nl)
    dw = (math.pi / 2 / n[0]) * (2 * math.pi / n[1]) * np.sin(T)
    return float(np.sum(f * nl * dw))


@pytest.mark.parametrize("tilt", [0.0, 60.0])
@pytest.mark.parametrize("material", [PAINT, WHITE_METAL])
def test_a_plain_glossy_plane_in_a_furnace_reflects_its_albedo(tmp_path, tilt, material):
    # No grooves: the integrator's plain path; each pixel estimates the
    # directional albedo from 64 directions (weights f cos / pdf).
    path = tmp_path / "p.usda"
    stage = new_stage(path)
    m = plane(stage, size=1.0)
    bind(m, preview_material(stage, "/World/Glossy", **material))
    cam = ortho_camera(stage, aperture=4.0, height=5.0)
    t = math.radians(tilt)
    UsdGeom.XformCommonAPI(cam).SetTranslate((5.0 * math.sin(t), 0.0, 5.0 * math.cos(t)))
    UsdGeom.XformCommonAPI(cam).SetRotate((0.0, tilt, 0.0))
    furnace(stage)
    stage.Save()
    _, out = columns(path, res=(16, 16), glossy_directions=64)
    ref = storm_albedo(t, material["diffuseColor"][0], material["roughness"],
                       material.get("metallic", 0.0))
    assert abs(float(out.image[..., :3].mean()) - ref) <= 0.01 * ref, ref


def test_grooves_match_the_geometry_method(tmp_path):
    path = tmp_path / "g.usda"
    glossy_grooves(path, PAINT)
    direct, _ = columns(path, glossy_directions=0)
    grooves, out = columns(path, glossy_directions=32, spp=2)
    geo_direct, _ = columns(path, method="geometry", spp=1024, glossy_directions=0)
    geometry, _ = columns(path, method="geometry", spp=1024, glossy_directions=1)
    assert rel_rmse(grooves, geometry) <= 0.02
    # The inter-reflected part alone (the direct light is exact and equal).
    assert rel_rmse(direct, geo_direct) <= 0.002
    indirect, geo_indirect = grooves - direct, geometry - geo_direct
    assert geo_indirect.mean() > 0.05 * geometry.mean()  # the effect is not negligible
    assert abs(indirect.mean() - geo_indirect.mean()) <= 0.03 * geo_indirect.mean()
    assert rel_rmse(indirect, geo_indirect) <= 0.08
    c = out.stats["counters"]
    assert c["glossy_directions"] > 0 and c["beams"] > 0
    assert out.stats["effects"]["glossy_indirect"]["enabled"]


def test_white_furnace_never_creates_energy(tmp_path):
    # Albedo-1 metal grooves under radiance 1: what they reflect is <= 1
    # (each column's mean; a single direction's weight f cos / pdf may pass
    # 1, so a pixel is only bounded), and both methods agree on what the
    # grooves keep (8 bounces).
    path = tmp_path / "f.usda"
    glossy_grooves(path, WHITE_METAL, light="furnace", profile=DEEP_V, maxDepth=8)
    means = []
    for method, spp in (("grooves", 1), ("geometry", 16)):
        cols, out = columns(path, res=(32, 16), glossy_directions=16, spp=spp, method=method)
        img = out.image[..., :3]
        assert np.all(np.isfinite(img)) and float(img.max()) <= 1.05
        assert float(cols.max()) <= 1.0
        means.append(float(img.mean()))
    assert 0.5 < means[0] <= 1.0
    assert abs(means[0] - means[1]) <= 0.01 * means[1]


def test_default_renders_exactly_as_before(tmp_path):
    # groove:glossyDirections 0 (the default): nothing is sampled, the
    # effect says why; a scene without glossy surfaces is unchanged by any N.
    path = tmp_path / "g.usda"
    glossy_grooves(path, PAINT)
    _, default = columns(path)
    _, zero = columns(path, glossy_directions=0)
    assert np.array_equal(default.image, zero.image)
    assert default.stats["counters"]["glossy_directions"] == 0
    effect = default.stats["effects"]["glossy_indirect"]
    assert not effect["enabled"] and "glossyDirections is 0" in effect["reason"]
    mirror = tmp_path / "m.usda"
    glossy_grooves(mirror, dict(diffuseColor=(0.8, 0.8, 0.8), roughness=0.0, metallic=1.0))
    _, off = columns(mirror)
    _, on = columns(mirror, glossy_directions=16)
    assert np.array_equal(off.image, on.image)
    assert "no surface is glossy" in on.stats["effects"]["glossy_indirect"]["reason"]


def test_the_bounce_budget_bounds_glossy_chains(tmp_path):
    path = tmp_path / "g.usda"
    glossy_grooves(path, PAINT, maxDepth=0)
    _, out = columns(path, glossy_directions=8)
    assert "maxDepth is 0" in out.stats["effects"]["glossy_indirect"]["reason"]
    assert out.stats["counters"]["glossy_directions"] == 0
    results = []
    for depth in (1, 2, 64):
        glossy_grooves(path, PAINT, light="furnace", profile=DEEP_V, maxDepth=depth)
        cols, out = columns(path, glossy_directions=8)
        assert np.all(np.isfinite(out.image))
        assert out.stats["counters"]["depth_reached"] <= depth
        results.append(cols.mean())
    assert results[0] <= results[1] <= results[2] <= 1.0


@pytest.mark.parametrize("tilt", [89.0, 89.99])
def test_grazing_views_into_deep_glossy_grooves_stay_bounded(tmp_path, tilt):
    path = tmp_path / "g.usda"
    glossy_grooves(path, WHITE_METAL, light="furnace", profile=DEEP_V, tilt=tilt, maxDepth=64)
    _, out = columns(path, glossy_directions=4)
    img = out.image[..., :3]
    assert np.all(np.isfinite(img)) and float(img.mean()) <= 1.0


@pytest.mark.parametrize("method", ["grooves", "geometry"])
def test_deterministic_for_any_thread_count(tmp_path, method):
    path = tmp_path / "g.usda"
    glossy_grooves(path, PAINT, glossyDirections=4)
    _, one = columns(path, threads=1, method=method)
    _, two = columns(path, threads=2, method=method)
    assert one.stats["counters"]["glossy_directions"] > 0
    assert np.array_equal(one.image, two.image)
