"""`furrow author` on real assets' meshes (issue 11, item 7): instanced
meshes authored on their prototype's source or refused in one line, lengths
in scene units (--units world, converted with the mesh's UV-to-world
scale), and the mesh's texture-coordinate primvars named when the UV
primvar is absent. The assets of ../shared/assets are used when present."""
import math
import pathlib

import numpy as np
import pytest
from pxr import Usd, UsdGeom

import furrow  # noqa: F401  registers the schema plugin
from furrow.validation import validate_stage
from test_cli_author import assert_one_error_line, run

ASSETS = pathlib.Path(__file__).resolve().parents[1] / ".." / "shared" / "assets"

PLANE = """
        int[] faceVertexCounts = [4]
        int[] faceVertexIndices = [0, 1, 2, 3]
        point3f[] points = [(0, 0, 0), (2, 0, 0), (2, 3, 0), (0, 3, 0)]
        texCoord2f[] primvars:st = [(0, 0), (1, 0), (1, 1), (0, 1)] (
            interpolation = "faceVarying"
        )
"""

INSTANCED = """#usda 1.0
(
    defaultPrim = "World"
)
class "Prototypes"
{
    def Xform "Tile"
    {
        def Mesh "Geom"
        {%s}
    }
}
def Xform "World"
{
    def "I0" (instanceable = true
              prepend references = </Prototypes/Tile>)
    {
    }
    def "I1" (instanceable = true
              prepend references = </Prototypes/Tile>)
    {
        double3 xformOp:translate = (3, 0, 0)
        uniform token[] xformOpOrder = ["xformOp:translate"]
    }
}
""" % PLANE


@pytest.fixture
def instanced(tmp_path):
    path = tmp_path / "instanced.usda"
    path.write_text(INSTANCED)
    return path


def test_an_instance_proxy_is_engraved_on_its_prototype_source(instanced, tmp_path, capsys):
    out = tmp_path / "g.usda"
    code, _, err = run(["author", "parallel", instanced, "-o", out, "--mesh", "/World/I1/Geom",
                        "--count", 3], capsys)
    assert code == 0, err
    assert "on /Prototypes/Tile/Geom (the source of instance /World/I1's prototype" in err
    stage = Usd.Stage.Open(str(out))
    assert stage.GetPrimAtPath("/Prototypes/Tile/Geom").HasAPI("GrooveSurfaceAPI")
    for instance in ("/World/I0", "/World/I1"):  # every instance, through its proxy
        proxy = stage.GetPrimAtPath(f"{instance}/Geom")
        assert proxy.IsInstanceProxy() and proxy.HasAPI("GrooveSurfaceAPI")
        (target,) = proxy.GetRelationship("groove:sets").GetTargets()
        assert target == f"{instance}/Grooves/parallel"
        assert stage.GetPrimAtPath(target).GetTypeName() == "GrooveSet"
    assert [i for i in validate_stage(stage) if i.severity == "error"] == []


def test_grooves_outside_an_instance_source_are_refused(instanced, tmp_path, capsys):
    code, _, err = run(["author", "parallel", instanced, "-o", tmp_path / "g.usda",
                        "--mesh", "/World/I0/Geom", "--root", "/World/Grooves"], capsys)
    assert code == 1
    assert_one_error_line(err, "/World/Grooves: --root is outside /Prototypes/Tile",
                          "give one under /Prototypes/Tile")
    assert not (tmp_path / "g.usda").exists()


def test_an_instance_of_another_file_is_refused_naming_the_way(tmp_path, capsys):
    (tmp_path / "asset.usda").write_text(
        '#usda 1.0\n(\n    defaultPrim = "Tile"\n)\ndef Xform "Tile"\n{\n    def Mesh "Geom"\n'
        '    {%s}\n}\n' % PLANE)
    scene = tmp_path / "scene.usda"
    scene.write_text('#usda 1.0\ndef Xform "World"\n{\n    def "I0" (instanceable = true\n'
                     '        prepend references = @./asset.usda@)\n    {\n    }\n}\n')
    code, _, err = run(["author", "tiles", scene, "-o", tmp_path / "g.usda",
                        "--mesh", "/World/I0/Geom"], capsys)
    assert code == 1
    assert_one_error_line(err, "/World/I0/Geom: is an instance proxy of /World/I0",
                          "set instanceable = false on /World/I0")


@pytest.mark.parametrize("primvars, fragment", [
    ('texCoord2f[] primvars:uvA = [(0, 0), (1, 0), (1, 1), (0, 1)]\n'
     'float2[] primvars:uvB = [(0, 0), (1, 0), (1, 1), (0, 1)]\n'
     'float3[] primvars:rest = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]',
     "its texture-coordinate primvars are uvA, uvB: choose one (furrow author --uv-primvar NAME)"),
    ("", "it has no texture-coordinate primvar (texCoord2f[] or float2[])"),
])
def test_a_missing_uv_primvar_names_the_mesh_texture_coordinates(tmp_path, capsys, primvars,
                                                                   fragment):
    scene = tmp_path / "scene.usda"
    scene.write_text('#usda 1.0\ndef Mesh "M" {\n int[] faceVertexCounts = [4]\n'
                     ' int[] faceVertexIndices = [0, 1, 2, 3]\n'
                     ' point3f[] points = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]\n'
                     f'{primvars}\n}}\n')
    code, _, err = run(["author", "parallel", scene, "-o", tmp_path / "g.usda"], capsys)
    assert code == 1
    assert_one_error_line(err, "/M: has no primvar primvars:st", fragment)


def _profile_width_depth(path):
    stage = Usd.Stage.Open(str(path))
    (profile,) = [p for p in stage.Traverse() if p.GetTypeName() == "GrooveProfile"]
    pts = np.array(profile.GetAttribute("points").Get(), np.float64)
    return pts[:, 0].max() - pts[:, 0].min(), -pts[:, 1].min(), stage


def test_world_units_are_divided_by_the_uv_to_world_scale(tmp_path, capsys):
    """A 2 x 3 plane with UVs over the unit square, scaled 10x by its
    parent: s = sqrt(|dP/du x dP/dv|) = sqrt(20 * 30) in the world."""
    scene = tmp_path / "scene.usda"
    scene.write_text('#usda 1.0\ndef Xform "W"\n{\n    double3 xformOp:scale = (10, 10, 10)\n'
                     '    uniform token[] xformOpOrder = ["xformOp:scale"]\n'
                     '    def Mesh "M"\n    {%s}\n}\n' % PLANE)
    out = tmp_path / "g.usda"
    code, _, err = run(["author", "parallel", scene, "-o", out, "--units", "world", "--width",
                        0.5, "--depth", 0.2, "--spacing", 2.0, "--count", 4, "--explicit"], capsys)
    assert code == 0 and "warning" not in err, err
    s = math.sqrt(20 * 30)
    width, depth, stage = _profile_width_depth(out)
    assert width == pytest.approx(0.5 / s, rel=1e-6) and depth == pytest.approx(0.2 / s, rel=1e-6)
    pts = np.array(stage.GetPrimAtPath("/Grooves/parallel").GetAttribute("points").Get())
    assert np.linalg.norm(pts[2] - pts[0]) == pytest.approx(2.0 / s, rel=1e-5)  # the pitch
    code, _, err = run(["author", "parallel", scene, "-o", tmp_path / "uv.usda"], capsys)
    assert _profile_width_depth(tmp_path / "uv.usda")[:2] == pytest.approx((0.01, 0.005))


def test_a_non_uniform_scale_is_reported_with_figures(tmp_path, capsys):
    """Two quads of equal world size, one with twice the other's UV extent."""
    scene = tmp_path / "scene.usda"
    scene.write_text('#usda 1.0\ndef Mesh "M" {\n int[] faceVertexCounts = [4, 4]\n'
                     ' int[] faceVertexIndices = [0, 1, 2, 3, 1, 4, 5, 2]\n'
                     ' point3f[] points = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), '
                     '(2, 0, 0), (2, 1, 0)]\n'
                     ' texCoord2f[] primvars:st = [(0, 0), (0.25, 0), (0.25, 0.5), (0, 0.5), '
                     '(0.25, 0), (1, 0), (1, 1), (0.25, 1)] (interpolation = "faceVarying")\n}\n')
    out = tmp_path / "g.usda"
    code, _, err = run(["author", "parallel", scene, "-o", out, "--units", "world",
                        "--width", 0.1], capsys)
    assert code == 0
    warning, wrote = err.splitlines()
    # local scales: sqrt(1 / (0.25 * 0.5)) = 2.828 and sqrt(1 / (0.75 * 1)) = 1.155;
    # by UV area: sqrt(2 / (0.125 + 0.75)) = 1.512
    assert warning.startswith("furrow author: warning: /M: the UV-to-world scale varies over the "
                              "mesh from 1.155 to 2.828 scene units per UV unit")
    assert "its UV-area-weighted value 1.512" in warning
    assert wrote.startswith("furrow author: wrote")
    assert _profile_width_depth(out)[0] == pytest.approx(0.1 / math.sqrt(2 / 0.875), rel=1e-6)


def test_help_documents_units_instances_and_texture_coordinates(capsys):
    code, out, _ = run(["author", "parallel", "--help"], capsys)
    text = " ".join(out.split())
    assert code == 0
    for fragment in ("--units {uv,world}", "sqrt(world area / UV area)", "instance proxy",
                     "prototype's source", "texture-coordinate primvars", "--uv-primvar NAME",
                     "by more than 1%", "positions (--bounds, --center) are always UV"):
        assert fragment in text, fragment


needs_assets = pytest.mark.skipif(not ASSETS.is_dir(), reason="../shared/assets is absent")


@needs_assets
def test_an_asset_with_map1_uvs(tmp_path, capsys):
    """The Vehicles kit names its UVs map1: refused naming it, then authored
    with --uv-primvar map1 and lengths in the asset's units."""
    sedan = ASSETS / "full_assets/Vehicles/USD_Mini_Car_Kit/assets/vehicles/sedan/asset" \
        / "sedanFullAsset.usda"
    out = tmp_path / "g.usda"
    code, _, err = run(["author", "scratches", sedan, "-o", out], capsys)
    assert code == 1
    assert_one_error_line(err, "has no primvar primvars:st",
                          "its texture-coordinate primvars are map1")
    code, _, err = run(["author", "scratches", sedan, "-o", out, "--uv-primvar", "map1",
                        "--units", "world", "--width", 0.5, "--depth", 0.2], capsys)
    assert code == 0, err
    assert err.splitlines()[-1].startswith(f"furrow author: wrote {out}")


@needs_assets
def test_an_asset_instance_is_refused_naming_the_instance(tmp_path, capsys):
    """SubdivisionSurfaces' pyramids are instanceable references to another
    file (with variants and payloads): no single source in the stage."""
    stage = ASSETS / "full_assets/SubdivisionSurfaces/Creases_SpinningPyramids.usda"
    opened = Usd.Stage.Open(str(stage))
    proxy = next(p for p in opened.Traverse(Usd.TraverseInstanceProxies())
                 if p.IsInstanceProxy() and p.IsA(UsdGeom.Mesh))
    instance = proxy.GetParent()
    while not instance.IsInstance():
        instance = instance.GetParent()
    code, _, err = run(["author", "parallel", stage, "-o", tmp_path / "g.usda",
                        "--mesh", proxy.GetPath()], capsys)
    assert code == 1
    assert_one_error_line(err, f"is an instance proxy of {instance.GetPath()}",
                          f"set instanceable = false on {instance.GetPath()}")
