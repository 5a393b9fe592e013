"""Issue 11, item 3: a grooved surface takes its base (ground facet) and
groove facet materials through the textured material path. The grooves
method at 1 spp (each textured facet looked up where the footprint
centre's view ray meets it, with the footprint's derivatives) against the
geometry method at 256 spp (the same surface as triangles with the UVs of
the base points they are raised from, each textured where it is hit)."""
import numpy as np
import pytest
from pxr import Sdf, Usd, UsdShade

from furrow import _core
from furrow.bench import errors
from furrow.render import RenderRequest, render
from grooves.scenes import grooved_plane

V = np.array([(-0.05, 0.0), (0.0, -0.04), (0.05, 0.0)])


def _write(path, rgb):
    alpha = np.ones(rgb.shape[:2] + (1,), np.float32)
    _core.write_image(str(path), np.concatenate([rgb, alpha], -1).astype(np.float32))


def _texture_diffuse(stage, material, file, target="diffuseColor", **inputs):
    """Connects material's `target` (diffuseColor) to UsdUVTexture(file) at
    st, with the texture's other float4 `inputs` (scale, bias)."""
    surf = UsdShade.Shader(stage.GetPrimAtPath(f"{material}/Surface"))
    reader = UsdShade.Shader.Define(stage, f"{material}/St")
    reader.CreateIdAttr("UsdPrimvarReader_float2")
    reader.CreateInput("varname", Sdf.ValueTypeNames.Token).Set("st")
    tex = UsdShade.Shader.Define(stage, f"{material}/Tex")
    tex.CreateIdAttr("UsdUVTexture")
    tex.CreateInput("file", Sdf.ValueTypeNames.Asset).Set(Sdf.AssetPath(file))
    tex.CreateInput("sourceColorSpace", Sdf.ValueTypeNames.Token).Set("raw")
    tex.CreateInput("st", Sdf.ValueTypeNames.Float2).ConnectToSource(
        reader.CreateOutput("result", Sdf.ValueTypeNames.Float2))
    for name, value in inputs.items():
        tex.CreateInput(name, Sdf.ValueTypeNames.Float4).Set(value)
    kind = Sdf.ValueTypeNames.Normal3f if target == "normal" else Sdf.ValueTypeNames.Color3f
    surf.CreateInput(target, kind).ConnectToSource(
        tex.CreateOutput("rgb", Sdf.ValueTypeNames.Float3))


def _textured_stage(tmp_path, tilt, base, facet, name="s", profile=V):
    """grooved_plane's 20 V grooves (the left facet of each with its own
    material), the base material's diffuseColor from `base` and the facet
    material's from `facet` (texture files, or None for the constants)."""
    path = tmp_path / f"{name}.usda"
    grooved_plane(str(path), profile, view_tilt_deg=tilt, light_elev=50.0, light_azim=120.0,
                  materials=[dict(diffuseColor=(0.2, 0.5, 0.7), roughness=0.4)],
                  facet_material_indices=[0, -1])
    stage = Usd.Stage.Open(str(path))
    if base:
        _texture_diffuse(stage, "/World/Mat", base)
    if facet:
        _texture_diffuse(stage, "/World/Facet0", facet)
    stage.Save()
    return str(path)


def _textures(tmp_path):
    """A checker of 8 x 8 squares (20 pixels wide in these views) and a
    colour ramp along u and v."""
    checks = ((np.indices((64, 64)) // 8).sum(0) % 2).astype(np.float32)[..., None]
    _write(tmp_path / "checker.exr", np.repeat(checks * 0.6 + 0.2, 3, -1))
    u, v = np.meshgrid(np.linspace(0, 1, 64), np.linspace(1, 0, 64))
    _write(tmp_path / "ramp.exr", np.stack([0.2 + 0.7 * u, 0.3 + 0.0 * u, 0.2 + 0.7 * v],
                                           -1).astype(np.float32))
    return "./checker.exr", "./ramp.exr"


@pytest.mark.parametrize("tilt, base", [(0.0, "checker"), (35.0, "ramp"), (35.0, "checker")])
def test_textured_base_and_facets_match_the_geometry_method(tmp_path, tilt, base):
    """The facets take the ramp, the base (the ground and every groove's
    right facet) the checker head-on and at 35 degrees, and the ramp at 35
    degrees. Measured relative RMSE: 0.23%, 0.82% and 0.28%. An oblique
    view sees a facet at depth w (UV units) at UV offset w tan(theta) from
    the footprint centre, and there it is looked up (docs/grooves.md):
    looked up at the centre instead, the checker at 35 degrees is 28% off,
    the ramp 1.6%."""
    checker, ramp = _textures(tmp_path)
    stage = _textured_stage(tmp_path, tilt, checker if base == "checker" else ramp, ramp)
    kw = dict(stage=stage, outputs=[], resolution=(64, 64))
    grooves = render(RenderRequest(**kw))
    geometry = render(RenderRequest(method="geometry", spp=256, **kw))
    err = errors(grooves.image, geometry.image)[0]
    assert err <= 0.02, err
    # The textures show: the image differs from the untextured one.
    plain = render(RenderRequest(**dict(kw, stage=_textured_stage(tmp_path, tilt, None, None,
                                                                    "plain"))))
    assert errors(grooves.image, plain.image)[0] > 0.1
    assert grooves.stats["memory_bytes"]["texture_cache"] > 0


def test_a_constant_texture_renders_as_the_constant(tmp_path):
    """Base and facet materials read from textures of one texel value
    render as those values authored as constants (the base 0.6 0.5 0.4 of
    grooved_plane, the facet 0.2 0.5 0.7)."""
    _write(tmp_path / "base.exr", np.full((64, 64, 3), (0.6, 0.5, 0.4), np.float32))
    _write(tmp_path / "facet.exr", np.full((64, 64, 3), (0.2, 0.5, 0.7), np.float32))
    textured = _textured_stage(tmp_path, 35.0, "./base.exr", "./facet.exr")
    constant = _textured_stage(tmp_path, 35.0, None, None, "constant")
    a = render(RenderRequest(stage=textured, outputs=[], resolution=(32, 32))).image
    b = render(RenderRequest(stage=constant, outputs=[], resolution=(32, 32))).image
    assert np.abs(a - b).max() < 1e-5


def test_a_normal_map_bends_each_facet_in_its_own_frame(tmp_path):
    """A constant tangent-space normal 25 degrees off (towards +u) on the
    base material, which the right facet of every groove takes: the grooves
    method bends each facet in its plane's UV frame as the geometry
    method's triangles are bent in theirs. Measured at 35 degrees: relative
    RMSE 0.28%, while the image moves by 22% from the unbent one."""
    n = np.array([np.sin(np.radians(25)), 0.0, np.cos(np.radians(25))], np.float32)
    _write(tmp_path / "n.exr", np.tile(n / 2 + 0.5, (64, 64, 1)).astype(np.float32))
    path = _textured_stage(tmp_path, 35.0, None, None)
    stage = Usd.Stage.Open(path)
    _texture_diffuse(stage, "/World/Mat", "./n.exr", target="normal", scale=(2, 2, 2, 1),
                     bias=(-1, -1, -1, 0))
    stage.Save()
    kw = dict(stage=path, outputs=[], resolution=(64, 64))
    grooves = render(RenderRequest(**kw))
    geometry = render(RenderRequest(method="geometry", spp=256, **kw))
    assert errors(grooves.image, geometry.image)[0] <= 0.02
    plain = render(RenderRequest(**dict(kw, stage=_textured_stage(tmp_path, 35.0, None, None,
                                                                    "plain"))))
    assert errors(grooves.image, plain.image)[0] > 0.1
