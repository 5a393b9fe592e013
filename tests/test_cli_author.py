"""Tests of `furrow author` (furrow.cli_author): outputs, exit codes, errors."""
import os
import subprocess
import sys

import numpy as np
import pytest
from pxr import Sdf, Usd

import furrow  # noqa: F401  registers the schema plugin
from furrow.cli_author import main

SCENE = """#usda 1.0
(
    defaultPrim = "World"
    upAxis = "Z"
)
def Xform "World"
{
    def Camera "cam" {}
    def Mesh "plane"
    {
        int[] faceVertexCounts = [4]
        int[] faceVertexIndices = [0, 1, 2, 3]
        point3f[] points = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]
        texCoord2f[] primvars:st = [(0, 0), (1, 0), (1, 1), (0, 1)] (
            interpolation = "faceVarying"
        )
    }
    def Mesh "bare" {}
    def Material "mortar" {}
}
"""


@pytest.fixture
def scene(tmp_path):
    path = tmp_path / "scene.usda"
    path.write_text(SCENE)
    return path


def run(argv, capsys):
    """(exit code, stdout, stderr) of main(argv), whether it returns or exits."""
    try:
        code = main([str(a) for a in argv])
    except SystemExit as exc:
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err


def assert_one_error_line(err, *fragments):
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("furrow author: error: ")
    assert "Traceback" not in err
    for fragment in fragments:
        assert fragment in lines[0]


@pytest.mark.parametrize("argv, count, curve_type", [
    (["parallel", "--count", 5, "--angle", 30, "--explicit"], 5, "linear"),
    (["tiles", "--nu", 3, "--nv", 2, "--brick-offset", 0.5, "--profile", "square", "--explicit"],
     1 + 2 + 3, "linear"),
    (["circles", "--count", 4, "--r-min", 0.1, "--r-max", 0.4, "--profile", "u"], 4, "bezier"),
    (["scratches", "--count", 7, "--seed", 3, "--profile", "asym"], 7, "linear"),
])
def test_sub_commands_write_a_layer_over_the_stage(scene, tmp_path, capsys, argv, count, curve_type):
    before = scene.read_bytes()
    out = tmp_path / "grooves.usda"
    code, stdout, err = run(["author", argv[0], scene, "-o", out, *argv[1:]], capsys)
    assert (code, stdout) == (0, "")
    assert err.startswith(f"furrow author: wrote {out}: {count} grooves") and err.count("\n") == 1
    assert scene.read_bytes() == before
    assert list(Sdf.Layer.OpenAsAnonymous(str(out)).subLayerPaths) == ["./scene.usda"]
    stage = Usd.Stage.Open(str(out))
    mesh = stage.GetPrimAtPath("/World/plane")  # the first Mesh on the stage
    assert mesh.HasAPI("GrooveSurfaceAPI")
    set_path = Sdf.Path(f"/World/Grooves/{argv[0]}")
    assert mesh.GetRelationship("groove:sets").GetTargets() == [set_path]
    grooves = stage.GetPrimAtPath(set_path)
    assert len(grooves.GetAttribute("curveVertexCounts").Get()) == count
    assert grooves.GetAttribute("type").Get() == curve_type
    profile = grooves.GetRelationship("profiles").GetTargets()
    assert profile == [Sdf.Path(f"/World/Grooves/{argv[0]}Profile")]


@pytest.mark.parametrize("argv, sets", [
    (["parallel", "--count", 12, "--angle", 90], ["parallel"]),
    (["parallel", "--count", 7, "--angle", 30, "--length", 0.5], ["parallel"]),
    (["tiles", "--nu", 4, "--nv", 3, "--border"], ["tiles", "tiles_1"]),
])
def test_parallel_and_tiles_write_arrays_that_expand_to_the_explicit_paths(
        scene, tmp_path, capsys, argv, sets):
    """Author round trip: the default layer holds procedural arrays (one
    template path per set) whose copies are the --explicit layer's paths, in
    order, and furrow validate accepts it."""
    from furrow.validation import validate_file
    array_out, explicit_out = tmp_path / "array.usda", tmp_path / "explicit.usda"
    assert run(["author", argv[0], scene, "-o", array_out, *argv[1:]], capsys)[0] == 0
    assert run(["author", argv[0], scene, "-o", explicit_out, *argv[1:], "--explicit"],
               capsys)[0] == 0
    assert [i for i in validate_file(str(array_out)) if i.severity == "error"] == []
    stage = Usd.Stage.Open(str(array_out))
    targets = stage.GetPrimAtPath("/World/plane").GetRelationship("groove:sets").GetTargets()
    assert targets == [Sdf.Path(f"/World/Grooves/{name}") for name in sets]
    copies = []
    for target in targets:
        prim = stage.GetPrimAtPath(target)
        assert len(prim.GetAttribute("curveVertexCounts").Get()) == 1
        template = np.array(prim.GetAttribute("points").Get(), np.float64)
        d = np.array(prim.GetAttribute("groove:array:direction").Get(), np.float64)
        pitch = prim.GetAttribute("groove:array:pitch").Get()
        phase = prim.GetAttribute("groove:array:phase").Get()
        for k in range(prim.GetAttribute("groove:array:count").Get()):
            copies.append(template + (phase + k * pitch) * d / np.hypot(*d))
    explicit = Usd.Stage.Open(str(explicit_out))
    [only] = explicit.GetPrimAtPath("/World/plane").GetRelationship("groove:sets").GetTargets()
    points = np.array(explicit.GetPrimAtPath(only).GetAttribute("points").Get(), np.float64)
    np.testing.assert_allclose(np.concatenate(copies), points, atol=1e-6)


def test_options_reach_the_stage(scene, tmp_path, capsys):
    out = tmp_path / "grooves.usda"
    code, _, err = run(["author", "parallel", scene, "-o", out, "--count", 2, "--width", 0.04,
                        "--depth", 0.01, "--material", "/World/mortar", "--root", "/World/Engraving",
                        "--name", "lines", "--uv-wrap", "repeat", "--grid", 8, 8], capsys)
    assert code == 0 and "error" not in err
    stage = Usd.Stage.Open(str(out))
    profile = stage.GetPrimAtPath("/World/Engraving/linesProfile")
    np.testing.assert_allclose(np.array(profile.GetAttribute("points").Get()),
                               [(-0.02, 0), (0, -0.01), (0.02, 0)])
    assert profile.GetRelationship("materials").GetTargets() == [Sdf.Path("/World/mortar")]
    assert list(profile.GetAttribute("facetMaterialIndices").Get()) == [0, 0]
    mesh = stage.GetPrimAtPath("/World/plane")
    assert mesh.GetAttribute("groove:uvWrap").Get() == "repeat"
    assert tuple(mesh.GetAttribute("groove:gridResolution").Get()) == (8, 8)


def test_stacked_layers_keep_earlier_grooves_and_settings(scene, tmp_path, capsys):
    tiles, scratches = tmp_path / "tiles.usda", tmp_path / "scratches.usda"
    assert run(["author", "tiles", scene, "-o", tiles, "--uv-wrap", "repeat", "--explicit"],
               capsys)[0] == 0
    assert run(["author", "scratches", tiles, "-o", scratches], capsys)[0] == 0
    stage = Usd.Stage.Open(str(scratches))
    mesh = stage.GetPrimAtPath("/World/plane")
    assert mesh.GetRelationship("groove:sets").GetTargets() == [
        Sdf.Path("/World/Grooves/tiles"), Sdf.Path("/World/Grooves/scratches")]
    assert mesh.GetAttribute("groove:uvWrap").Get() == "repeat"


@pytest.mark.parametrize("argv, fragments", [
    (["parallel", "{scene}", "-o", "{out}", "--count", "abc"], ["--count", "invalid int"]),
    (["parallel", "{scene}"], ["--output"]),
    (["parallel", "{scene}", "-o", "{out}", "--profile", "w"], ["--profile", "invalid choice"]),
    (["spiral", "{scene}", "-o", "{out}"], ["invalid choice"]),
    ([], ["PATTERN"]),
    (["parallel", "{scene}", "-o", "{out}", "--width", "-1"], ["scene.usda: /World/Grooves/parallel: width must be > 0"]),
    (["parallel", "{scene}", "-o", "{out}", "--depth", "nan"], ["depth must be finite"]),
    (["parallel", "{scene}", "-o", "{out}", "--count", "50", "--spacing", "0.1"], ["/World/Grooves/parallel:"]),
    (["tiles", "{scene}", "-o", "{out}", "--brick-offset", "1.5"], ["brick_offset"]),
    (["circles", "{scene}", "-o", "{out}", "--r-min", "0.5", "--r-max", "0.1"], ["r_min"]),
    (["parallel", "{scene}", "-o", "{out}", "--mesh", "/World/cam"], ["/World/cam: is a Camera, not a Mesh"]),
    (["parallel", "{scene}", "-o", "{out}", "--mesh", "/World/bare"], ["/World/bare: has no primvar primvars:st"]),
    (["parallel", "{scene}", "-o", "{out}", "--mesh", "/World/none"], ["/World/none: no prim"]),
    (["parallel", "{scene}", "-o", "{out}", "--material", "/World/cam"], ["not a Material"]),
    (["parallel", "{scene}", "-o", "{out}", "--root", "Grooves"], ["not an absolute prim path"]),
    (["parallel", "{scene}", "-o", "{out}", "--grid", "4", "0"], ["gridResolution"]),
    (["parallel", "{scene}", "-o", "{scene}"], ["is a layer of the asset"]),
    (["parallel", "{scene}", "-o", "{tmp}/grooves.txt"], ["not a USD layer file name"]),
])
def test_bad_arguments_or_data_exit_1(scene, tmp_path, capsys, argv, fragments):
    before = scene.read_bytes()
    out = tmp_path / "grooves.usda"
    argv = [a.format(scene=scene, out=out, tmp=tmp_path) for a in argv]
    code, stdout, err = run(["author", *argv], capsys)
    assert code == 1
    assert_one_error_line(err, *fragments)
    assert not out.exists()
    assert scene.read_bytes() == before
    assert sorted(os.listdir(tmp_path)) == ["scene.usda"]


def test_no_mesh_on_the_stage_exits_1(tmp_path, capsys):
    stage = tmp_path / "empty.usda"
    stage.write_text('#usda 1.0\ndef Xform "World" {}\n')
    code, _, err = run(["author", "circles", stage, "-o", tmp_path / "o.usda"], capsys)
    assert code == 1
    assert_one_error_line(err, "empty.usda: /: the stage has no Mesh prim")


@pytest.mark.parametrize("content", [None, "#usda 1.0\ndef Xform \"a\" {\n", "not usd"])
def test_unreadable_stage_exits_2(tmp_path, capsys, content):
    stage = tmp_path / "scene.usda"
    if content is not None:
        stage.write_text(content)
    code, _, err = run(["author", "parallel", stage, "-o", tmp_path / "o.usda"], capsys)
    assert code == 2
    assert_one_error_line(err, str(stage))
    assert not (tmp_path / "o.usda").exists()


def test_unwritable_output_exits_2(scene, tmp_path, capsys):
    code, _, err = run(["author", "parallel", scene, "-o", tmp_path / "missing" / "o.usda"], capsys)
    assert code == 2
    assert_one_error_line(err, "o.usda: directory does not exist")


@pytest.mark.parametrize("verb", ["parallel", "tiles", "circles", "scratches"])
def test_help_explains_arguments_with_units(capsys, verb):
    code, out, _ = run(["author", verb, "--help"], capsys)
    assert code == 0
    for option in ("STAGE", "--output", "--mesh", "--profile", "--width", "--depth", "--material", "--root"):
        assert option in out
    assert "UV units" in out


def test_process_exit_code_and_no_traceback(tmp_path):
    env = dict(os.environ, PYTHONPATH=os.path.join(os.path.dirname(__file__), "..", "pysrc"))
    result = subprocess.run(
        [sys.executable, "-c", "import sys; from furrow.cli_author import main; sys.exit(main())",
         "author", "tiles", str(tmp_path / "missing.usda"), "-o", str(tmp_path / "o.usda")],
        capture_output=True, text=True, env=env, timeout=60)
    assert result.returncode == 2
    assert_one_error_line(result.stderr, "missing.usda")


def test_wired_into_the_furrow_command(scene, tmp_path, capsys):
    from furrow.cli import main as furrow_main
    out = tmp_path / "grooves.usda"
    assert furrow_main(["author", "circles", str(scene), "-o", str(out), "--segments", "32"]) == 0
    stage = Usd.Stage.Open(str(out))
    assert stage.GetPrimAtPath("/World/Grooves/circles").GetAttribute("wrap").Get() == "periodic"
