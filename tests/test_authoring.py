"""Tests of furrow.authoring: round trips, validation, layering, atomic save."""
import os

import numpy as np
import pytest
from pxr import Sdf, Usd, UsdGeom, UsdShade

import furrow  # noqa: F401  registers the schema plugin
from furrow.authoring import (
    apply_groove_surface, author_over, define_groove_set, define_profile, edit_target, save_layer,
)

V = [(-0.01, 0.0), (0.0, -0.005), (0.01, 0.0)]


def make_asset(path):
    """A published asset: a UV-mapped plane, a camera and a material."""
    stage = Usd.Stage.CreateNew(str(path))
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z)
    world = UsdGeom.Xform.Define(stage, "/World")
    stage.SetDefaultPrim(world.GetPrim())
    mesh = UsdGeom.Mesh.Define(stage, "/World/plane")
    mesh.CreatePointsAttr([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)])
    mesh.CreateFaceVertexCountsAttr([4])
    mesh.CreateFaceVertexIndicesAttr([0, 1, 2, 3])
    st = UsdGeom.PrimvarsAPI(mesh).CreatePrimvar(
        "st", Sdf.ValueTypeNames.TexCoord2fArray, UsdGeom.Tokens.faceVarying)
    st.Set([(0, 0), (1, 0), (1, 1), (0, 1)])
    UsdGeom.Camera.Define(stage, "/World/cam")
    UsdShade.Material.Define(stage, "/World/Looks/mortar")
    UsdShade.Material.Define(stage, "/World/Looks/brick")
    stage.Save()
    return path


@pytest.fixture
def asset(tmp_path):
    return make_asset(tmp_path / "asset.usda")


@pytest.fixture
def stage(asset):
    return Usd.Stage.Open(str(asset))


# ---------------------------------------------------------------- round trips

def test_profile_round_trip(stage):
    points = [(-0.02, 0.0), (-0.02, -0.01), (0.01, -0.01), (0.02, 0.004), (0.03, 0.0)]
    prim = define_profile(stage, "/Grooves/p", points,
                          materials=["/World/Looks/mortar", stage.GetPrimAtPath("/World/Looks/brick")],
                          facet_material_indices=[0, 1, -1, 1])
    assert prim.GetTypeName() == "GrooveProfile"
    np.testing.assert_array_equal(np.array(prim.GetAttribute("points").Get()),
                                  np.array(points, dtype=np.float32))
    assert prim.GetRelationship("materials").GetTargets() == [
        Sdf.Path("/World/Looks/mortar"), Sdf.Path("/World/Looks/brick")]
    assert list(prim.GetAttribute("facetMaterialIndices").Get()) == [0, 1, -1, 1]
    assert stage.GetPrimAtPath("/Grooves").GetTypeName() == "Scope"


def test_profile_defaults_author_empty_lists(stage):
    prim = define_profile(stage, "/Grooves/p", V)
    assert prim.GetRelationship("materials").GetTargets() == []
    assert list(prim.GetAttribute("facetMaterialIndices").Get()) == []


def test_groove_set_round_trip(stage):
    a = define_profile(stage, "/Grooves/a", V)
    b = define_profile(stage, "/Grooves/b", [(-0.01, 0), (0, 0.002), (0.01, 0)])
    first = np.array([(0.1, 0.1), (0.2, 0.3), (0.3, 0.3), (0.4, 0.1)])
    second = np.linspace((0.0, 0.5), (1.0, 0.5), 7)
    prim = define_groove_set(stage, "/Grooves/set", [first, second], [a, "/Grooves/b"],
                             type="bezier", wrap="nonperiodic", profile_indices=[1, 0],
                             scales=[2.0, np.linspace(0.0, 1.0, 7)])
    assert list(prim.GetAttribute("curveVertexCounts").Get()) == [4, 7]
    np.testing.assert_array_equal(np.array(prim.GetAttribute("points").Get()),
                                  np.concatenate([first, second]).astype(np.float32))
    assert prim.GetAttribute("type").Get() == "bezier"
    assert prim.GetAttribute("wrap").Get() == "nonperiodic"
    assert prim.GetRelationship("profiles").GetTargets() == [a.GetPath(), b.GetPath()]
    assert list(prim.GetAttribute("profileIndices").Get()) == [1, 0]
    np.testing.assert_allclose(np.array(prim.GetAttribute("scales").Get()),
                               np.r_[np.full(4, 2.0), np.linspace(0.0, 1.0, 7)], rtol=1e-7)


def test_groove_set_defaults_and_single_profile_index(stage):
    profile = define_profile(stage, "/Grooves/p", V)
    square = [(0.2, 0.2), (0.8, 0.2), (0.8, 0.8), (0.2, 0.8)]
    prim = define_groove_set(stage, "/Grooves/set", [square], [profile], wrap="periodic")
    assert prim.GetAttribute("type").Get() == "linear"
    assert list(prim.GetAttribute("profileIndices").Get()) == []
    assert list(prim.GetAttribute("scales").Get()) == []
    prim = define_groove_set(stage, "/Grooves/set", [square, square], [profile], profile_indices=0)
    assert list(prim.GetAttribute("profileIndices").Get()) == [0]


def test_surface_round_trip(stage):
    profile = define_profile(stage, "/Grooves/p", V)
    grooves = define_groove_set(stage, "/Grooves/set", [[(0, 0.5), (1, 0.5)]], [profile])
    mesh = stage.GetPrimAtPath("/World/plane")
    apply_groove_surface(mesh, [grooves], uv_primvar="st", grid_resolution=(8, 4), uv_wrap="repeat")
    assert mesh.HasAPI("GrooveSurfaceAPI")
    assert mesh.GetRelationship("groove:sets").GetTargets() == [grooves.GetPath()]
    assert mesh.GetAttribute("groove:uvPrimvar").Get() == "st"
    assert tuple(mesh.GetAttribute("groove:gridResolution").Get()) == (8, 4)
    assert mesh.GetAttribute("groove:uvWrap").Get() == "repeat"


def test_surface_accepts_mesh_schema_object(stage):
    profile = define_profile(stage, "/Grooves/p", V)
    grooves = define_groove_set(stage, "/Grooves/set", [[(0, 0.5), (1, 0.5)]], [profile])
    apply_groove_surface(UsdGeom.Mesh.Get(stage, "/World/plane"), ["/Grooves/set"])
    assert stage.GetPrimAtPath("/World/plane").GetRelationship("groove:sets").GetTargets() == [
        grooves.GetPath()]


def test_surface_append_keeps_sets_of_weaker_layers(asset, tmp_path):
    base = Usd.Stage.Open(str(asset))
    profile = define_profile(base, "/World/Grooves/p", V)
    old = define_groove_set(base, "/World/Grooves/old", [[(0, 0.2), (1, 0.2)]], [profile])
    apply_groove_surface(base.GetPrimAtPath("/World/plane"), [old])
    base.Save()
    stage = author_over(asset, tmp_path / "over.usda")
    new = define_groove_set(stage, "/World/Grooves/new", [[(0, 0.8), (1, 0.8)]], [profile])
    apply_groove_surface(stage.GetPrimAtPath("/World/plane"), [new], append=True)
    assert stage.GetPrimAtPath("/World/plane").GetRelationship("groove:sets").GetTargets() == [
        old.GetPath(), new.GetPath()]


# ---------------------------------------------------------------- validation

@pytest.mark.parametrize("kwargs, message", [
    (dict(points=[(-1, 0), (0, float("nan")), (1, 0)]), r"points\[1\] is not finite"),
    (dict(points=[(-1, 0), (0, float("inf")), (1, 0)]), "not finite"),
    (dict(points=[(-1, 0), (0, -1e39), (1, 0)]), "float32 range"),
    (dict(points=[(-1, 0, 0), (1, 0, 0)]), r"shape \(N, 2\)"),
    (dict(points=[(0, 0)]), "at least 2"),
    (dict(points=[(-1, 0), (0, -1), (1, 0.1)]), r"points\[2\]\.w = 0.1;.*\(w = 0\)"),
    (dict(points=[(-1, -0.5), (1, 0)]), r"points\[0\]\.w"),
    (dict(points=[(-1, 0), (0.5, -1), (0.2, -1), (1, 0)]), r"points\[2\]\.b .* non-decreasing"),
    (dict(points=V, facet_material_indices=[0, 0]), r"facetMaterialIndices\[0\] = 0 is out of range"),
    (dict(points=V, materials=["/World/Looks/brick"], facet_material_indices=[0]), "2 facets"),
    (dict(points=V, materials=["/World/Looks/brick"], facet_material_indices=[0.5, 0]), "integers"),
    (dict(points=V, materials=["/World/plane"]), "is a Mesh, not a Material"),
    (dict(points=V, materials=["/World/Looks/missing"]), "does not exist"),
])
def test_profile_rejects(stage, kwargs, message):
    with pytest.raises(ValueError, match=message):
        define_profile(stage, "/Grooves/p", **kwargs)
    assert not stage.GetPrimAtPath("/Grooves/p"), "nothing is authored on bad input"


@pytest.mark.parametrize("paths, kwargs, message", [
    ([[(0, 0), (1, 0), (1, 1), (0, 1), (0, 0.5)]], dict(type="bezier"), r"5 vertices.*3n\+1"),
    ([[(0, 0), (1, 0), (1, 1), (0, 1)]], dict(type="bezier", wrap="periodic"), r"4 vertices.*3n "),
    ([[(0, 0)]], {}, "at least 2"),
    ([], {}, "at least one path"),
    ([[(0, 0), (1, float("nan"))]], {}, r"paths\[0\]\[1\] is not finite"),
    ([[0, 0, 1, 1]], {}, r"shape \(N, 2\)"),
    ([[(0, 0), (1, 0)]], dict(type="cubic"), "type must be one of linear, bezier"),
    ([[(0, 0), (1, 0)]], dict(wrap="closed"), "wrap must be one of"),
    ([[(0, 0), (1, 0)]], dict(profile_indices=[1]), r"profileIndices\[0\] = 1 is out of range"),
    ([[(0, 0), (1, 0)]] * 3, dict(profile_indices=[0, 0]), "one per path"),
    ([[(0, 0), (1, 0)]], dict(scales=[-1.0]), "must be >= 0"),
    ([[(0, 0), (1, 0)]], dict(scales=[[1, 2, 3]]), r"scales\[0\] must be a number or 2 numbers"),
    ([[(0, 0), (1, 0)]], dict(scales=[1.0, 1.0]), "one per path"),
])
def test_groove_set_rejects(stage, paths, kwargs, message):
    profile = define_profile(stage, "/Grooves/p", V)
    with pytest.raises(ValueError, match=message):
        define_groove_set(stage, "/Grooves/set", paths, [profile], **kwargs)
    assert not stage.GetPrimAtPath("/Grooves/set")


def test_groove_set_rejects_non_profile(stage):
    with pytest.raises(ValueError, match="is a Camera, not a GrooveProfile"):
        define_groove_set(stage, "/Grooves/set", [[(0, 0), (1, 0)]], ["/World/cam"])
    with pytest.raises(ValueError, match="at least one GrooveProfile"):
        define_groove_set(stage, "/Grooves/set", [[(0, 0), (1, 0)]], [])


def test_define_refuses_to_retype_an_existing_prim(stage):
    with pytest.raises(ValueError, match="already exists as a Mesh"):
        define_profile(stage, "/World/plane", V)
    assert stage.GetPrimAtPath("/World/plane").GetTypeName() == "Mesh"


@pytest.mark.parametrize("path", ["relative/p", "/bad path", "/a.attr"])
def test_bad_prim_paths(stage, path):
    with pytest.raises(ValueError, match="prim path"):
        define_profile(stage, path, V)


@pytest.mark.parametrize("prim_path, kwargs, message", [
    ("/World/cam", {}, "is a Camera, not a Mesh"),
    ("/World/plane", dict(uv_primvar="uv"), "has no primvar primvars:uv"),
    ("/World/plane", dict(uv_primvar="not valid"), "not a valid primvar name"),
    ("/World/plane", dict(grid_resolution=(4, 0)), "both > 0"),
    ("/World/plane", dict(grid_resolution=(-1, -1)), "gridResolution"),
    ("/World/plane", dict(grid_resolution=(1.5, 2)), "gridResolution"),
    ("/World/plane", dict(uv_wrap="clamp"), "uvWrap must be one of none, repeat"),
])
def test_surface_rejects(stage, prim_path, kwargs, message):
    define_profile(stage, "/Grooves/p", V)
    grooves = define_groove_set(stage, "/Grooves/set", [[(0, 0.5), (1, 0.5)]], ["/Grooves/p"])
    prim = stage.GetPrimAtPath(prim_path)
    with pytest.raises(ValueError, match=message):
        apply_groove_surface(prim, [grooves], **kwargs)
    assert not prim.HasAPI("GrooveSurfaceAPI")


def test_surface_rejects_invalid_prim_and_non_groove_set(stage):
    with pytest.raises(ValueError, match="not a valid prim"):
        apply_groove_surface(stage.GetPrimAtPath("/nothing"), [])
    with pytest.raises(ValueError, match="is a Mesh, not a GrooveSet"):
        apply_groove_surface(stage.GetPrimAtPath("/World/plane"), ["/World/plane"])


# ---------------------------------------------------------------- layering

def test_author_over_leaves_asset_untouched(asset, tmp_path):
    before = asset.read_bytes()
    out = tmp_path / "layers" / "grooves.usda"
    out.parent.mkdir()
    stage = author_over(asset, out)
    assert stage.GetEditTarget().GetLayer() == stage.GetRootLayer()
    assert not out.exists(), "nothing is written before save_layer"
    profile = define_profile(stage, "/World/Grooves/p", V, materials=["/World/Looks/brick"],
                             facet_material_indices=[0, -1])
    grooves = define_groove_set(stage, "/World/Grooves/set", [[(0, 0.5), (1, 0.5)]], [profile])
    apply_groove_surface(stage.GetPrimAtPath("/World/plane"), [grooves])
    save_layer(stage.GetRootLayer())
    assert asset.read_bytes() == before

    layer = Sdf.Layer.OpenAsAnonymous(str(out))
    assert list(layer.subLayerPaths) == ["../asset.usda"]
    assert layer.defaultPrim == "World"
    reopened = Usd.Stage.Open(str(out))
    assert UsdGeom.GetStageUpAxis(reopened) == UsdGeom.Tokens.z
    mesh = reopened.GetPrimAtPath("/World/plane")
    assert mesh.HasAPI("GrooveSurfaceAPI")
    assert mesh.GetRelationship("groove:sets").GetTargets() == [Sdf.Path("/World/Grooves/set")]
    assert reopened.GetPrimAtPath("/World/cam").IsA(UsdGeom.Camera)


def test_author_over_same_output_twice_starts_afresh(asset, tmp_path):
    out = tmp_path / "grooves.usda"
    first = author_over(asset, out)
    define_profile(first, "/World/Grooves/p", V)
    second = author_over(asset, out)
    assert not second.GetPrimAtPath("/World/Grooves/p")
    assert list(second.GetRootLayer().subLayerPaths) == ["./asset.usda"]


def test_author_over_refuses_to_write_the_asset(asset):
    with pytest.raises(ValueError, match="is a layer of the asset"):
        author_over(asset, asset)


def test_author_over_refuses_an_asset_sublayer(asset, tmp_path):
    sub = tmp_path / "sub.usda"
    Sdf.Layer.CreateNew(str(sub)).Save()
    layer = Sdf.Layer.FindOrOpen(str(asset))
    layer.subLayerPaths.append("./sub.usda")
    layer.Save()
    with pytest.raises(ValueError, match="is a layer of the asset"):
        author_over(asset, sub)


def test_author_over_unreadable_assets(tmp_path):
    with pytest.raises(FileNotFoundError) as missing:
        author_over(tmp_path / "missing.usda", tmp_path / "out.usda")
    assert missing.value.filename == str(tmp_path / "missing.usda")
    broken = tmp_path / "broken.usda"
    broken.write_text("#usda 1.0\ndef Xform \"a\" {\n")
    with pytest.raises(OSError, match="cannot read USD layer"):
        author_over(broken, tmp_path / "out.usda")
    with pytest.raises(ValueError, match="not a USD layer file name"):
        author_over(make_asset(tmp_path / "a.usda"), tmp_path / "out.txt")


def test_edit_target_authors_into_the_chosen_layer(asset, tmp_path):
    sub = Sdf.Layer.CreateNew(str(tmp_path / "sub.usda"))
    root = Sdf.Layer.FindOrOpen(str(asset))
    root.subLayerPaths.append(sub.identifier)
    stage = Usd.Stage.Open(root)
    with edit_target(stage, sub) as layer:
        assert layer == sub
        define_profile(stage, "/Grooves/a", V)
    with edit_target(stage, str(tmp_path / "sub.usda")):
        define_profile(stage, "/Grooves/b", V)
    assert stage.GetEditTarget().GetLayer() == root
    assert sub.GetPrimAtPath("/Grooves/a") and sub.GetPrimAtPath("/Grooves/b")
    assert not root.GetPrimAtPath("/Grooves")
    with pytest.raises(ValueError, match="not in the local layer stack"):
        with edit_target(stage, Sdf.Layer.CreateAnonymous()):
            pass


# ---------------------------------------------------------------- atomic save

def _grooved_overlay(asset, out):
    stage = author_over(asset, out)
    define_profile(stage, "/World/Grooves/p", V)
    return stage.GetRootLayer()


@pytest.mark.parametrize("previous", [None, "#usda 1.0\n# the previous, complete file\n"])
def test_save_failure_mid_write_leaves_nothing_partial(asset, tmp_path, monkeypatch, previous):
    out = tmp_path / "grooves.usda"
    if previous is not None:
        out.write_text(previous)
    layer = _grooved_overlay(asset, out)

    def export_half_then_fail(self, filename, *args, **kwargs):
        with open(filename, "w") as partial:
            partial.write(self.ExportToString()[:40])
        raise OSError(28, "No space left on device", filename)

    monkeypatch.setattr(Sdf.Layer, "Export", export_half_then_fail)
    with pytest.raises(OSError, match="No space left"):
        save_layer(layer)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        ["asset.usda"] + ([] if previous is None else ["grooves.usda"]))
    if previous is not None:
        assert out.read_text() == previous


def test_save_failure_at_rename_leaves_nothing_partial(asset, tmp_path, monkeypatch):
    out = tmp_path / "grooves.usda"
    layer = _grooved_overlay(asset, out)
    monkeypatch.setattr(os, "replace", lambda *a: (_ for _ in ()).throw(OSError(5, "I/O error")))
    with pytest.raises(OSError, match="I/O error"):
        save_layer(layer)
    assert [p.name for p in tmp_path.iterdir()] == ["asset.usda"]


def test_save_writes_complete_file(asset, tmp_path):
    out = tmp_path / "grooves.usda"
    out.write_text("old")
    layer = _grooved_overlay(asset, out)
    save_layer(layer)
    assert Sdf.Layer.OpenAsAnonymous(str(out)).GetPrimAtPath("/World/Grooves/p")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["asset.usda", "grooves.usda"]


def test_save_errors(tmp_path):
    with pytest.raises(ValueError, match="anonymous"):
        save_layer(Sdf.Layer.CreateAnonymous())
    layer = Sdf.Layer.New(Sdf.FileFormat.FindByExtension("usda"), str(tmp_path / "no" / "x.usda"))
    with pytest.raises(FileNotFoundError, match="directory does not exist"):
        save_layer(layer)
