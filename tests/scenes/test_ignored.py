"""Nothing is silently dropped (issue 11): a stage with one prim of each
unsupported kind lists every one under --stats `ignored`, and the render
prints them on one warning line; `furrow validate` warns about a missing
sublayer, naming it, and still exits 0 on clean groove data."""
import json
import subprocess
import sys

from pxr import Sdf, UsdGeom, UsdLux, UsdShade

from stagekit import bind, distant_light, new_stage, ortho_camera, plane


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "furrow.cli", *map(str, args)],
                          capture_output=True, text=True)


def test_every_unsupported_kind_is_listed_once(tmp_path):
    stage = new_stage(tmp_path / "s.usda")
    ortho_camera(stage)
    distant_light(stage)
    plane(stage)
    UsdGeom.BasisCurves.Define(stage, "/World/Hair").CreatePointsAttr([(0, 0, 0), (0, 0, 1)] * 2)
    UsdGeom.Points.Define(stage, "/World/Dust")
    UsdGeom.NurbsPatch.Define(stage, "/World/Patch")
    stage.DefinePrim("/World/Cloud", "Volume")
    UsdLux.PortalLight.Define(stage, "/World/Portal")
    rect = UsdLux.RectLight.Define(stage, "/World/Softbox")
    rect.CreateTextureFileAttr(Sdf.AssetPath("./gobo.png"))
    mat = UsdShade.Material.Define(stage, "/World/Mtlx")
    std = UsdShade.Shader.Define(stage, "/World/Mtlx/Std")
    std.CreateIdAttr("ND_standard_surface_surfaceshader")
    mat.CreateSurfaceOutput("mtlx").ConnectToSource(std.CreateOutput("out",
                                                                     Sdf.ValueTypeNames.Token))
    bind(plane(stage, "/World/Other", z=0.5), mat)
    moving = plane(stage, "/World/Moving", z=0.2)
    moving.CreateVelocitiesAttr([(1, 0, 0)] * 4)
    UsdGeom.PrimvarsAPI(moving).CreatePrimvar("displayOpacity", Sdf.ValueTypeNames.FloatArray,
                                              UsdGeom.Tokens.constant).Set([0.5])
    stage.Save()
    r = _cli("render", tmp_path / "s.usda", "-o", tmp_path / "o.exr", "--res", "8", "8",
             "--stats", tmp_path / "st.json")
    assert r.returncode == 0, r.stderr
    ignored = {i["what"]: i for i in json.load(open(tmp_path / "st.json"))["ignored"]}
    for what in ("prim type BasisCurves", "prim type Points", "prim type NurbsPatch",
                 "prim type Volume", "prim type PortalLight",
                 "RectLight inputs:texture:file",
                 "material network without a universal surface output",
                 "Mesh velocities (no motion blur)", "displayOpacity < 1 (rendered opaque)"):
        assert what in ignored, (what, sorted(ignored))
    assert ignored["prim type BasisCurves"]["example"] == "/World/Hair"
    lines = [ln for ln in r.stderr.splitlines() if "ignored" in ln]
    assert len(lines) == 1 and "BasisCurves" in lines[0] and "Volume" in lines[0]


def test_validate_warns_about_a_missing_sublayer_and_exits_0(tmp_path):
    stage = new_stage(tmp_path / "s.usda")
    plane(stage)
    stage.GetRootLayer().subLayerPaths.append("./lost_layout.usda")
    ref = stage.DefinePrim("/World/Prop")
    ref.GetReferences().AddReference("./lost_prop.usda")
    stage.Save()
    r = _cli("validate", tmp_path / "s.usda")
    assert r.returncode == 0, r.stdout
    warnings = [ln for ln in r.stdout.splitlines() if "warning" in ln]
    assert any("lost_layout.usda" in w and "sublayer" in w for w in warnings)
    assert any("lost_prop.usda" in w and "/World/Prop" in w for w in warnings)
    assert "no errors in 1 file (2 warnings)" in r.stdout
    render = _cli("render", tmp_path / "s.usda", "-o", tmp_path / "o.exr", "--res", "8", "8")
    assert render.returncode == 0 and "lost_layout.usda" in render.stderr
