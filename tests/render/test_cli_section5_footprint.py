"""furrow render --section5-footprint polygon|segments and the RenderSettings
attribute furrow:section5Footprint (paper 5.6's two-segment alternative):
validated (one line, exit 1), the flag over the settings, reported in
--stats (the setting, the counters, the effects' reasons)."""
import json

import numpy as np
import pytest
from pxr import Gf, Sdf, Usd, UsdRender

from grooves.scenes import grooved_plane
from render.test_cli_filter import assert_flag_refused, run

V = np.array([(-0.05, 0.0), (0.0, -0.04), (0.05, 0.0)])
CROSS = [np.array([(0.5, -0.1), (0.5, 1.1)]), np.array([(-0.1, 0.5), (1.1, 0.5)])]


def _stage(path, value=None, type_name=Sdf.ValueTypeNames.Token):
    grooved_plane(str(path), V, paths=CROSS, view_tilt_deg=30.0, light_elev=40.0,
                  light_azim=120.0)
    stage = Usd.Stage.Open(str(path))
    settings = UsdRender.Settings.Define(stage, "/Render/Settings")
    settings.CreateResolutionAttr(Gf.Vec2i(16, 16))
    if value is not None:
        settings.GetPrim().CreateAttribute("furrow:section5Footprint", type_name).Set(value)
    stage.Save()
    return path


def _stats(tmp_path, stage, *args):
    out, stats = tmp_path / "o.exr", tmp_path / "s.json"
    r = run("render", stage, "-o", out, "--stats", stats, "-q", *args)
    assert r.returncode == 0, r.stderr
    return json.loads(stats.read_text())


def test_flag_and_settings(tmp_path):
    plain = _stage(tmp_path / "a.usda")
    st = _stats(tmp_path, plain)
    c = st["counters"]
    assert st["section5_footprint"] == "polygon"
    assert c["section5_footprints"] > 0 and c["section5_segment_footprints"] == 0
    assert "as polygons" in st["effects"]["intersections"]["reason"]
    st = _stats(tmp_path, plain, "--section5-footprint", "segments")
    c = st["counters"]
    assert st["section5_footprint"] == "segments"
    assert c["section5_segment_footprints"] == c["section5_footprints"] > 0
    assert "two segments" in st["effects"]["intersections"]["reason"]
    assert "Jones and Perry" in st["effects"]["ends"]["reason"] or \
        not st["effects"]["ends"]["enabled"]
    authored = _stage(tmp_path / "b.usda", "segments")
    assert _stats(tmp_path, authored)["counters"]["section5_segment_footprints"] > 0
    over = _stats(tmp_path, authored, "--section5-footprint", "polygon")
    assert over["section5_footprint"] == "polygon"
    assert over["counters"]["section5_segment_footprints"] == 0


@pytest.mark.parametrize("value", ["rhombus", "", "Segments"])
def test_bad_flag_is_one_line(tmp_path, value):
    assert_flag_refused(_stage(tmp_path / "a.usda"), tmp_path / "o.exr", "--section5-footprint",
                        value)


@pytest.mark.parametrize("value,type_name,fragment", [
    ("rhombus", Sdf.ValueTypeNames.Token, "is 'rhombus'"),
    (3, Sdf.ValueTypeNames.Int, "expected a token"),
])
def test_bad_settings_are_refused(tmp_path, value, type_name, fragment):
    stage = _stage(tmp_path / "a.usda", value, type_name)
    for cmd in (["validate", stage], ["render", stage, "-o", tmp_path / "o.exr"]):
        r = run(*cmd)
        assert r.returncode == 1, r.stderr
        text = r.stderr + r.stdout
        assert "furrow:section5Footprint" in text and fragment in text, text
        assert "RenderSettingsSection5Footprint" in text and "Traceback" not in r.stderr
        assert len(r.stderr.strip().splitlines()) <= 1
    assert not (tmp_path / "o.exr").exists()
