"""Paper section 6.1-6.2: mirror grooves under a uniform DomeLight, seen by
an orthographic camera whose view lies in the cross-section plane, are a
2-D problem; tests/kernel/mirror_2d.py follows every reflection ray by ray.
The grooves method at 1 spp must match it per pixel column within 1%
relative RMSE, whatever the profile, view and depth budget."""
import math
import sys
from pathlib import Path

import numpy as np
import pytest
from pxr import Sdf, UsdLux, UsdRender

from furrow.render import RenderRequest, render
from grooves.scenes import grooved_plane
from stagekit import bind, preview_material

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "kernel"))
import mirror_2d  # noqa: E402

V = [(-0.01, 0.0), (0.0, -0.02), (0.01, 0.0)]
PROFILES = {
    "V45": V,
    "V30": [(-0.01, 0.0), (0.0, -0.0058), (0.01, 0.0)],
    "deepV": [(-0.005, 0.0), (0.0, -0.04), (0.005, 0.0)],
    "box": [(-0.01, 0.0), (-0.01, -0.01), (0.01, -0.01), (0.01, 0.0)],  # corner reflectors
    "asymmetric": [(-0.012, 0.0), (0.006, -0.02), (0.008, 0.0)],
    "W": [(-0.01, 0.0), (-0.005, -0.01), (0.0, 0.0), (0.005, -0.01), (0.01, 0.0)],
    "bump": [(-0.01, 0.0), (0.0, 0.01), (0.01, 0.0)],  # protruding: beams reach neighbours
}
METAL = dict(diffuseColor=(0.8, 0.8, 0.8), roughness=0.0, metallic=1.0)
RES = 64


def mirror_stage(path, profile, count=20, tilt=30.0, material=METAL, max_depth=None):
    stage = grooved_plane(path, profile, count=count, view_tilt_deg=tilt, lights=False)
    bind(stage.GetPrimAtPath("/World/Plane"), preview_material(stage, "/World/Mirror", **material))
    UsdLux.DomeLight.Define(stage, "/World/Dome").CreateIntensityAttr(1.0)
    if max_depth is not None:
        rs = UsdRender.Settings.Define(stage, "/Render/Settings")
        rs.GetPrim().ApplyAPI("GrooveRenderSettingsAPI")
        rs.GetPrim().CreateAttribute("groove:maxDepth", Sdf.ValueTypeNames.Int).Set(max_depth)
        rs.CreateCameraRel().SetTargets(["/World/Cam"])
    stage.Save()
    return stage


def reference(profile, count, tilt, columns=RES, reflectance=lambda c: 0.8, max_depth=8):
    u = (np.arange(count) + 0.5) / count
    points = mirror_2d.section_polyline(2 * u - 1, profile, 2.0)  # the plane's s = 2
    return mirror_2d.columns(points, tilt, columns, (-0.4, 0.4), rays=1024,
                             reflectance=reflectance, max_depth=max_depth)


def rel_rmse(a, b):
    return math.sqrt(float(np.mean((a - b) ** 2))) / math.sqrt(float(np.mean(b ** 2)))


def render_columns(path, res=RES, **kw):
    out = render(RenderRequest(stage=str(path), outputs=[], resolution=(res, res), **kw))
    return out.image[..., :3].mean(axis=(0, 2)), out.stats


CASES = [(name, tilt) for name in PROFILES for tilt in (0.0, 30.0, 60.0)] + [
    ("box", 75.0), ("deepV", 10.0), ("bump", 10.0), ("asymmetric", 80.0)]


@pytest.mark.parametrize("name,tilt", CASES)
def test_mirror_grooves_match_the_2d_reference(tmp_path, name, tilt):
    path = tmp_path / "m.usda"
    mirror_stage(path, PROFILES[name], tilt=tilt)
    cols, stats = render_columns(path)
    ref = reference(PROFILES[name], 20, tilt)
    assert rel_rmse(cols, ref) <= 0.01, (cols.round(3), ref.round(3))
    assert stats["effects"]["indirect"]["enabled"]


def test_many_grooves_per_pixel(tmp_path):
    prof = [(-0.002, 0.0), (0.0, -0.004), (0.002, 0.0)]
    path = tmp_path / "m.usda"
    mirror_stage(path, prof, count=200, tilt=30.0)
    cols, stats = render_columns(path, res=32)
    assert stats["counters"]["mean_grooves_per_footprint"] > 3
    assert rel_rmse(cols, reference(prof, 200, 30.0, columns=32)) <= 0.01


def test_protrusions_widen_the_section(tmp_path):
    path = tmp_path / "m.usda"
    mirror_stage(path, PROFILES["bump"], tilt=10.0)
    _, stats = render_columns(path)
    assert stats["counters"]["sections_widened"] > 0


def test_dielectric_fresnel(tmp_path):
    """metallic 0, roughness 0: Storm's F0 = ((1 - ior) / (1 + ior))^2, F90 = 1."""
    glass = dict(diffuseColor=(0.0, 0.0, 0.0), roughness=0.0, metallic=0.0, ior=1.5)
    f0 = ((1 - 1.5) / (1 + 1.5)) ** 2
    path = tmp_path / "m.usda"
    mirror_stage(path, PROFILES["deepV"], tilt=30.0, material=glass)
    cols, _ = render_columns(path)
    ref = reference(PROFILES["deepV"], 20, 30.0,
                    reflectance=lambda c: f0 + (1 - f0) * (1 - c) ** 5)
    assert rel_rmse(cols, ref) <= 0.01


@pytest.mark.parametrize("depth", [0, 1, 2, 3])
def test_the_bounce_budget_ends_chains_black(tmp_path, depth):
    path = tmp_path / "m.usda"
    mirror_stage(path, PROFILES["deepV"], tilt=10.0, max_depth=depth)
    cols, stats = render_columns(path)
    if depth == 0:
        assert not stats["effects"]["indirect"]["enabled"]
        assert "maxDepth is 0" in stats["effects"]["indirect"]["reason"]
        assert np.all(cols == 0)  # a metal mirror without bounces reflects nothing
        return
    assert stats["counters"]["depth_exhausted"] > 0
    assert stats["counters"]["depth_reached"] <= depth
    ref = reference(PROFILES["deepV"], 20, 10.0, max_depth=depth)
    assert rel_rmse(cols, ref) <= 0.01


def test_geometry_method_traces_the_same_bounces(tmp_path):
    path = tmp_path / "m.usda"
    mirror_stage(path, PROFILES["W"], tilt=30.0)
    cols, _ = render_columns(path, method="geometry", spp=16)
    assert rel_rmse(cols, reference(PROFILES["W"], 20, 30.0)) <= 0.02


@pytest.mark.parametrize("tilt", [89.0, 89.99])
def test_grazing_views_into_deep_grooves_stay_bounded(tmp_path, tilt):
    path = tmp_path / "m.usda"
    mirror_stage(path, PROFILES["deepV"], tilt=tilt, max_depth=64)
    img = render(RenderRequest(stage=str(path), outputs=[], resolution=(32, 32))).image
    assert np.all(np.isfinite(img))
    assert img[..., :3].max() <= 0.8 + 1e-5  # one bounce at least, each <= 0.8


def test_no_mirror_no_indirect_work(tmp_path):
    """The effect costs nothing where it is not called for."""
    path = tmp_path / "m.usda"
    grooved_plane(path, V, count=20, view_tilt_deg=30.0)
    out = render(RenderRequest(stage=str(path), outputs=[], resolution=(32, 32)))
    assert not out.stats["effects"]["indirect"]["enabled"]
    assert "no material is a mirror" in out.stats["effects"]["indirect"]["reason"]
    assert out.stats["counters"]["beams"] == 0 and out.stats["counters"]["scene_rays"] == 0
    off = render(RenderRequest(stage=str(path), outputs=[], resolution=(32, 32),
                               effects={"indirect": False}))
    assert np.array_equal(out.image, off.image)


def glass_reference(profile, tilt, ior, opacity, max_depth=8, count=20):
    u = (np.arange(count) + 0.5) / count
    points = mirror_2d.section_polyline(2 * u - 1, profile, 2.0)
    f0 = ((1 - ior) / (1 + ior)) ** 2  # Storm's metallic workflow, metallic 0
    return mirror_2d.glass_columns(points, tilt, RES, (-0.4, 0.4), ior, 1 - opacity, f0, 1.0,
                                   max_depth=max_depth)


GLASS_CASES = [("V45", 0.0, 1.5), ("V45", 30.0, 1.5), ("V45", 30.0, 3.0), ("deepV", 0.0, 1.5),
               ("deepV", 30.0, 3.0), ("bump", 30.0, 1.5), ("bump", 70.0, 3.0),
               ("box", 30.0, 1.5), ("asymmetric", 30.0, 1.5), ("asymmetric", 70.0, 1.5),
               ("W", 30.0, 1.0)]


@pytest.mark.parametrize("name,tilt,ior", GLASS_CASES)
def test_glass_grooves_match_the_2d_reference(tmp_path, name, tilt, ior):
    """Transmission (6.1, Et) through a grooved dielectric (opacity 0.3:
    refraction gain 0.7), rays from inside the solid, total internal
    reflection at ior 3, no bending at ior 1."""
    glass = dict(diffuseColor=(0.0, 0.0, 0.0), roughness=0.0, metallic=0.0, ior=ior,
                 opacity=0.3)
    path = tmp_path / "g.usda"
    mirror_stage(path, PROFILES[name], tilt=tilt, material=glass)
    cols, stats = render_columns(path)
    assert stats["effects"]["transmission"]["enabled"]
    assert rel_rmse(cols, glass_reference(PROFILES[name], tilt, ior, 0.3)) <= 0.01


def test_total_internal_reflection_is_counted_in_the_reflection(tmp_path):
    """ior 3 bumps at a grazing view: much of what enters is reflected inside;
    the image stays finite and below what a lossless interface returns."""
    glass = dict(diffuseColor=(0.0, 0.0, 0.0), roughness=0.0, metallic=0.0, ior=3.0,
                 opacity=0.0)
    path = tmp_path / "g.usda"
    mirror_stage(path, PROFILES["bump"], tilt=85.0, material=glass, max_depth=64)
    img = render(RenderRequest(stage=str(path), outputs=[], resolution=(32, 32))).image
    assert np.all(np.isfinite(img)) and img[..., :3].max() <= 1.0 + 1e-5


def test_switching_transmission_off(tmp_path):
    glass = dict(diffuseColor=(0.0, 0.0, 0.0), roughness=0.0, metallic=0.0, ior=1.5,
                 opacity=0.0)
    path = tmp_path / "g.usda"
    mirror_stage(path, PROFILES["V45"], tilt=30.0, material=glass)
    on, _ = render_columns(path)
    off, stats = render_columns(path, effects={"transmission": False})
    assert not stats["effects"]["transmission"]["enabled"]
    assert "switched off" in stats["effects"]["transmission"]["reason"]
    assert off.max() < on.max()  # only the Fresnel reflection is left
