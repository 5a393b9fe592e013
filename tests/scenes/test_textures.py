"""Textured UsdPreviewSurface inputs (issue 11): UsdUVTexture through
OpenImageIO's TextureSystem (orientation, wrap, scale/bias, colour space,
fallback for a missing file, UsdTransform2d), primvar readers of
displayColor, emissive, normal and opacity cut-out inputs, and filtering by
the ray differentials at grazing angles."""
import math

import numpy as np
import pytest
from pxr import Sdf, UsdGeom, UsdLux, UsdShade

from furrow import _core
from furrow.render import RenderRequest, render
from stagekit import bind, new_stage, ortho_camera, perspective_camera, plane

# 2 x 2 quadrants of distinct colours; rows top to bottom as in the file.
QUADS = np.array([[[0.8, 0.1, 0.1], [0.1, 0.8, 0.1]],     # top-left red, top-right green
                  [[0.1, 0.1, 0.8], [0.8, 0.8, 0.1]]],    # bottom-left blue, bottom-right yellow
                 np.float32)


def _write(path, rgb):
    _core.write_image(str(path), np.concatenate([rgb, np.ones(rgb.shape[:2] + (1,), np.float32)],
                                                -1).astype(np.float32))


def _quad_texture(path, n=16):
    _write(path, np.repeat(np.repeat(QUADS, n // 2, 0), n // 2, 1))


def _network(stage, file, output="rgb", target="diffuseColor", varname="st", transform=None,
             **tex_inputs):
    """Material /World/Mat: UsdPrimvarReader_float2 -> [UsdTransform2d] ->
    UsdUVTexture.<output> -> UsdPreviewSurface.<target>."""
    mat = UsdShade.Material.Define(stage, "/World/Mat")
    surf = UsdShade.Shader.Define(stage, "/World/Mat/Surface")
    surf.CreateIdAttr("UsdPreviewSurface")
    surf.CreateInput("useSpecularWorkflow", Sdf.ValueTypeNames.Int).Set(1)
    surf.CreateInput("specularColor", Sdf.ValueTypeNames.Color3f).Set((0, 0, 0))
    mat.CreateSurfaceOutput().ConnectToSource(surf.ConnectableAPI(), "surface")
    reader = UsdShade.Shader.Define(stage, "/World/Mat/St")
    reader.CreateIdAttr("UsdPrimvarReader_float2")
    reader.CreateInput("varname", Sdf.ValueTypeNames.Token).Set(varname)
    st_source = reader.CreateOutput("result", Sdf.ValueTypeNames.Float2)
    if transform:
        xf = UsdShade.Shader.Define(stage, "/World/Mat/Xf")
        xf.CreateIdAttr("UsdTransform2d")
        xf.CreateInput("in", Sdf.ValueTypeNames.Float2).ConnectToSource(st_source)
        for name, value in transform.items():
            xf.CreateInput(name, Sdf.ValueTypeNames.Float2 if name != "rotation"
                           else Sdf.ValueTypeNames.Float).Set(value)
        st_source = xf.CreateOutput("result", Sdf.ValueTypeNames.Float2)
    tex = UsdShade.Shader.Define(stage, "/World/Mat/Tex")
    tex.CreateIdAttr("UsdUVTexture")
    tex.CreateInput("file", Sdf.ValueTypeNames.Asset).Set(Sdf.AssetPath(file))
    tex.CreateInput("st", Sdf.ValueTypeNames.Float2).ConnectToSource(st_source)
    for name, value in tex_inputs.items():
        kind = {"scale": Sdf.ValueTypeNames.Float4, "bias": Sdf.ValueTypeNames.Float4,
                "fallback": Sdf.ValueTypeNames.Float4}.get(name, Sdf.ValueTypeNames.Token)
        tex.CreateInput(name, kind).Set(value)
    out_type = Sdf.ValueTypeNames.Float3 if output == "rgb" else Sdf.ValueTypeNames.Float
    in_type = Sdf.ValueTypeNames.Float if target in ("opacity", "roughness") else \
        (Sdf.ValueTypeNames.Normal3f if target == "normal" else Sdf.ValueTypeNames.Color3f)
    surf.CreateInput(target, in_type).ConnectToSource(tex.CreateOutput(output, out_type))
    return mat, surf


def _lit_plane_scene(tmp_path):
    """A plane seen from above under a light from above of irradiance pi:
    its radiance is its diffuse colour exactly (no Fresnel head-on)."""
    stage = new_stage(tmp_path / "s.usda")
    m = plane(stage, size=1.0)
    ortho_camera(stage, aperture=20.0)  # [-1, 1]^2
    sun = UsdLux.DistantLight.Define(stage, "/World/Sun")
    sun.CreateIntensityAttr(math.pi)
    sun.CreateNormalizeAttr(True)
    sun.CreateAngleAttr(0.0)
    return stage, m


def _render(tmp_path, stage, res=16, **kw):
    stage.Save()
    return render(RenderRequest(stage=str(tmp_path / "s.usda"), outputs=[], resolution=(res, res),
                                **kw))


def _at(img, u, v):
    """The pixel showing st = (u, v) of the plane (st (0, 0) at world (-1, -1))."""
    h, w = img.shape[:2]
    return img[min(h - 1, int((1 - v) * h)), min(w - 1, int(u * w)), :3]


def test_texture_orientation_and_cache_in_stats(tmp_path):
    _quad_texture(tmp_path / "q.exr")
    stage, m = _lit_plane_scene(tmp_path)
    bind(m, _network(stage, "./q.exr")[0])
    out = _render(tmp_path, stage)
    img = out.image
    assert _at(img, 0.25, 0.25) == pytest.approx(QUADS[1, 0], abs=0.01)  # st (0,0): bottom-left
    assert _at(img, 0.75, 0.75) == pytest.approx(QUADS[0, 1], abs=0.01)
    assert out.stats["memory_bytes"]["texture_cache"] > 0


def test_scale_bias_transform2d_and_wrap(tmp_path):
    _quad_texture(tmp_path / "q.exr")
    stage, m = _lit_plane_scene(tmp_path)
    mat, _ = _network(stage, "./q.exr", transform={"translation": (0.5, 0.0)},
                      scale=(0.5, 0.5, 0.5, 1.0), bias=(0.1, 0.1, 0.1, 0.0), wrapS="repeat")
    bind(m, mat)
    img = _render(tmp_path, stage).image
    # Shifted by half the texture: st (0.25, 0.25) reads s = 0.75, the
    # bottom-right quadrant, and st (0.75, 0.25) s = 1.25, wrapped to 0.25.
    assert _at(img, 0.25, 0.25) == pytest.approx(QUADS[1, 1] * 0.5 + 0.1, abs=0.01)
    assert _at(img, 0.75, 0.25) == pytest.approx(QUADS[1, 0] * 0.5 + 0.1, abs=0.01)
    UsdShade.Shader(stage.GetPrimAtPath("/World/Mat/Tex")).GetInput("wrapS").Set("black")
    img = _render(tmp_path, stage).image
    assert _at(img, 0.75, 0.25) == pytest.approx([0.1, 0.1, 0.1], abs=0.01)  # black + bias
    assert _at(img, 0.25, 0.25) == pytest.approx(QUADS[1, 1] * 0.5 + 0.1, abs=0.01)


def test_srgb_png_is_decoded_and_missing_file_takes_the_fallback(tmp_path):
    _quad_texture(tmp_path / "q.png")  # write_image stores .png as sRGB
    stage, m = _lit_plane_scene(tmp_path)
    mat, _ = _network(stage, "./q.png")
    bind(m, mat)
    img = _render(tmp_path, stage).image
    assert _at(img, 0.25, 0.25) == pytest.approx(QUADS[1, 0], abs=0.01)  # auto: 8-bit is sRGB
    tex = UsdShade.Shader(stage.GetPrimAtPath("/World/Mat/Tex"))
    tex.GetInput("file").Set(Sdf.AssetPath("./missing.png"))
    tex.CreateInput("fallback", Sdf.ValueTypeNames.Float4).Set((0.2, 0.3, 0.4, 1.0))
    out = _render(tmp_path, stage)
    assert _at(out.image, 0.5, 0.5) == pytest.approx([0.2, 0.3, 0.4], abs=1e-3)
    assert any("missing.png" in w and "not found" in w for w in out.warnings)


def test_display_color_primvar_reader(tmp_path):
    stage, m = _lit_plane_scene(tmp_path)
    pv = UsdGeom.PrimvarsAPI(m).CreatePrimvar("displayColor", Sdf.ValueTypeNames.Color3fArray,
                                              UsdGeom.Tokens.uniform)
    pv.Set([(0.3, 0.6, 0.9)])
    mat = UsdShade.Material.Define(stage, "/World/Mat")
    surf = UsdShade.Shader.Define(stage, "/World/Mat/Surface")
    surf.CreateIdAttr("UsdPreviewSurface")
    surf.CreateInput("useSpecularWorkflow", Sdf.ValueTypeNames.Int).Set(1)
    surf.CreateInput("specularColor", Sdf.ValueTypeNames.Color3f).Set((0, 0, 0))
    reader = UsdShade.Shader.Define(stage, "/World/Mat/Color")
    reader.CreateIdAttr("UsdPrimvarReader_float3")
    reader.CreateInput("varname", Sdf.ValueTypeNames.Token).Set("displayColor")
    surf.CreateInput("diffuseColor", Sdf.ValueTypeNames.Color3f).ConnectToSource(
        reader.CreateOutput("result", Sdf.ValueTypeNames.Float3))
    mat.CreateSurfaceOutput().ConnectToSource(surf.ConnectableAPI(), "surface")
    bind(m, mat)
    assert _at(_render(tmp_path, stage).image, 0.5, 0.5) == pytest.approx([0.3, 0.6, 0.9],
                                                                             abs=1e-3)


def test_emissive_texture_and_opacity_cut_out(tmp_path):
    _quad_texture(tmp_path / "q.exr")
    stage, m = _lit_plane_scene(tmp_path)
    stage.GetPrimAtPath("/World/Sun").SetActive(False)
    mat, surf = _network(stage, "./q.exr", target="emissiveColor")
    surf.CreateInput("diffuseColor", Sdf.ValueTypeNames.Color3f).Set((0, 0, 0))
    bind(m, mat)
    img = _render(tmp_path, stage).image
    assert _at(img, 0.75, 0.25) == pytest.approx(QUADS[1, 1], abs=0.01)
    # Opacity from the red channel, threshold 0.5: only the red and yellow
    # quadrants (red 0.8) stay; the others are cut out to the background.
    surf.GetInput("emissiveColor").GetAttr().ClearConnections()
    surf.GetInput("emissiveColor").Set((1.0, 1.0, 1.0))
    tex = UsdShade.Shader(stage.GetPrimAtPath("/World/Mat/Tex"))
    surf.CreateInput("opacity", Sdf.ValueTypeNames.Float).ConnectToSource(
        tex.CreateOutput("r", Sdf.ValueTypeNames.Float))
    surf.CreateInput("opacityThreshold", Sdf.ValueTypeNames.Float).Set(0.5)
    img = _render(tmp_path, stage, edge_spp=1).image
    assert _render(tmp_path, stage).stats["ignored"] == []
    alpha = lambda u, v: img[min(15, int((1 - v) * 16)), min(15, int(u * 16)), 3]  # noqa: E731
    assert alpha(0.25, 0.75) == 1 and alpha(0.75, 0.25) == 1        # red, yellow
    assert alpha(0.75, 0.75) == 0 and alpha(0.25, 0.25) == 0        # green, blue


def test_normal_map_tilts_the_shading_normal(tmp_path):
    # A constant tangent-space normal (sin 60, 0, cos 60) stored as n / 2 + 0.5.
    n = np.array([math.sin(math.radians(60)), 0.0, math.cos(math.radians(60))], np.float32)
    _write(tmp_path / "n.exr", np.tile(n / 2 + 0.5, (4, 4, 1)).astype(np.float32))
    stage, m = _lit_plane_scene(tmp_path)
    mat, surf = _network(stage, "./n.exr", target="normal", scale=(2, 2, 2, 1),
                         bias=(-1, -1, -1, 0), sourceColorSpace="raw")
    surf.CreateInput("diffuseColor", Sdf.ValueTypeNames.Color3f).Set((0.5, 0.5, 0.5))
    bind(m, mat)
    img = _render(tmp_path, stage).image
    # The light from above meets the bent normal at 60 degrees: cos 60 of the
    # flat plane's 0.5 (less the Fresnel of the half vector there).
    flat = 0.5 * 0.5
    assert 0.8 * flat < _at(img, 0.5, 0.5)[0] < 1.01 * flat


@pytest.mark.parametrize("eye_height", [1.2, 2.5])
def test_grazing_texture_is_filtered_like_a_supersampled_reference(tmp_path, eye_height):
    """A fine checker on a plane seen at grazing angles (the camera 1.2 or
    2.5 units above it): one filtered sample per pixel against 256 samples
    with footprints of 1/16 pixel (the box filter). Each lookup assembles
    the footprint from near-square strata along its longer side
    (textures.cpp). Measured: 1.78% mean absolute difference at both
    heights (2.8% and 2.4% with one anisotropic OpenImageIO lookup of 0.875
    of the pixel), and no moire: the filtered image varies no more than the
    reference (0.96x and 0.80x its standard deviation; too small a
    footprint aliases, 1.7x)."""
    checks = (np.indices((256, 256)).sum(0) // 4 % 2).astype(np.float32)[..., None]
    _write(tmp_path / "c.exr", np.repeat(checks * 0.8 + 0.1, 3, -1))
    stage = new_stage(tmp_path / "s.usda")
    m = plane(stage, size=20.0)
    mat, _ = _network(stage, "./c.exr", sourceColorSpace="raw", wrapS="repeat", wrapT="repeat",
                      transform={"scale": (8.0, 8.0)})
    bind(m, mat)
    perspective_camera(stage, "/World/Cam", eye=(0, -10, eye_height), target=(0, 10, 0),
                       focal=24.0)
    sun = UsdLux.DistantLight.Define(stage, "/World/Sun")
    sun.CreateIntensityAttr(math.pi)
    sun.CreateNormalizeAttr(True)
    sun.CreateAngleAttr(0.0)
    stage.Save()
    kw = dict(stage=str(tmp_path / "s.usda"), outputs=[], resolution=(96, 54))
    one = render(RenderRequest(edge_spp=1, **kw)).image
    ref = render(RenderRequest(spp=256, **kw)).image
    covered = ref[..., 3] == 1
    err = np.abs(one[..., 0] - ref[..., 0])[covered].sum() / ref[..., 0][covered].sum()
    assert err < 0.02
    assert one[..., 0][covered].std() < 1.02 * ref[..., 0][covered].std()


def test_light_passes_through_cut_outs(tmp_path):
    """Shadow rays skip cut-outs too (Embree's occlusion filter): the ground
    seen through the cut quadrants of a card above it is lit."""
    _quad_texture(tmp_path / "q.exr")
    stage, card = _lit_plane_scene(tmp_path)
    UsdGeom.XformCommonAPI(card).SetTranslate((0, 0, 0.5))
    plane(stage, "/World/Ground", size=1.0)  # the default material, grey 0.18
    mat, surf = _network(stage, "./q.exr", output="r", target="opacity")
    surf.CreateInput("opacityThreshold", Sdf.ValueTypeNames.Float).Set(0.5)
    bind(card, mat)
    img = _render(tmp_path, stage, edge_spp=1).image
    # The blue quadrant (red 0.1) is cut out: the ground below is lit (its
    # 0.18 diffuse and the default specular highlight), not in shadow (0).
    assert img[..., 3].min() == 1 and _at(img, 0.25, 0.25)[0] > 0.18
