"""furrow render --filter NAME[:WIDTH] and the RenderSettings attributes
furrow:pixelFilter / furrow:pixelFilterWidth: parsed, validated (one line,
exit 1), reported in --stats, the flag over the settings."""
import contextlib
import io
import json
import math
import types

import pytest
from pxr import Gf, Sdf, UsdRender

from furrow.cli import main
from stagekit import bind, distant_light, new_stage, ortho_camera, plane, preview_material


def _stage(path, name=None, width=None, type_name=Sdf.ValueTypeNames.Token):
    stage = new_stage(path)
    bind(plane(stage, size=2.0), preview_material(stage, "/World/Mat", roughness=0.3))
    cam = ortho_camera(stage, aperture=30.0)
    distant_light(stage, elevation_deg=50.0, intensity=3.0)
    settings = UsdRender.Settings.Define(stage, "/Render/Settings")
    settings.CreateCameraRel().SetTargets([cam.GetPath()])
    settings.CreateResolutionAttr(Gf.Vec2i(16, 12))
    if name is not None:
        settings.GetPrim().CreateAttribute("furrow:pixelFilter", type_name).Set(name)
    if width is not None:
        settings.GetPrim().CreateAttribute("furrow:pixelFilterWidth",
                                           Sdf.ValueTypeNames.Float).Set(width)
    stage.Save()
    return path


def run(*args):
    """The CLI in-process (its exit code, stdout and stderr)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main([str(a) for a in args])
    return types.SimpleNamespace(returncode=code, stdout=out.getvalue(), stderr=err.getvalue())


def _stats(tmp_path, stage, *args):
    out, stats = tmp_path / "o.exr", tmp_path / "s.json"
    r = run("render", stage, "-o", out, "--stats", stats, "-q", *args)
    assert r.returncode == 0, r.stderr
    return json.loads(stats.read_text())["pixel_filter"]


def test_flag_and_settings(tmp_path):
    plain = _stage(tmp_path / "a.usda")
    assert _stats(tmp_path, plain) == {"name": "box", "width": 1.0}
    assert _stats(tmp_path, plain, "--filter", "tent") == {"name": "tent", "width": 2.0}
    assert _stats(tmp_path, plain, "--filter", "gaussian:2.5") == {"name": "gaussian",
                                                                   "width": 2.5}
    set_ = _stage(tmp_path / "b.usda", "blackman-harris", 4.0)
    assert _stats(tmp_path, set_) == {"name": "blackman-harris", "width": 4.0}
    assert _stats(tmp_path, set_, "--filter", "box") == {"name": "box", "width": 1.0}
    assert _stats(tmp_path, _stage(tmp_path / "c.usda", "tent")) == {"name": "tent",
                                                                    "width": 2.0}


@pytest.mark.parametrize("value", ["sinc", "tent:nan", "tent:-1", "tent:0", "gaussian:1e9",
                                   "box:inf", "tent:wide", ":2", ""])
def test_bad_flag_is_one_line(tmp_path, value):
    assert_flag_refused(_stage(tmp_path / "a.usda"), tmp_path / "o.exr", "--filter", value)


def assert_flag_refused(stage, out, flag, value):
    """render STAGE -o OUT FLAG=VALUE: exit 1, one line naming the flag, no
    output written."""
    r = run("render", stage, "-o", out, f"{flag}={value}")
    assert r.returncode == 1, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and flag in lines[0] and "Traceback" not in r.stderr
    assert not out.exists()


@pytest.mark.parametrize("name,width,fragment", [
    ("sinc", None, "furrow:pixelFilter"),
    ("tent", math.nan, "furrow:pixelFilterWidth"),
    ("tent", -1.0, "furrow:pixelFilterWidth"),
    ("gaussian", 1e9, "furrow:pixelFilterWidth"),
    ("box", 0.0, "furrow:pixelFilterWidth"),
])
def test_bad_settings_are_refused(tmp_path, name, width, fragment):
    stage = _stage(tmp_path / "a.usda", name, width)
    for cmd in (["validate", stage], ["render", stage, "-o", tmp_path / "o.exr"]):
        r = run(*cmd)
        assert r.returncode == 1, r.stderr
        assert fragment in r.stderr + r.stdout and "Traceback" not in r.stderr
        assert "RenderSettingsPixelFilter" in r.stderr + r.stdout


def test_a_string_filter_name_is_refused(tmp_path):
    stage = _stage(tmp_path / "a.usda", 7, type_name=Sdf.ValueTypeNames.Int)
    r = run("validate", stage)
    assert r.returncode == 1 and "expected a token" in r.stdout + r.stderr
