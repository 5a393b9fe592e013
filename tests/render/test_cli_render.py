"""furrow render from the command line: outputs, stats, exit codes, no
tracebacks, no partial files, determinism across thread counts."""
import json
import shutil
import subprocess
import sys

import numpy as np
import pytest

from furrow.cli import main
from stagekit import bind, distant_light, new_stage, ortho_camera, plane, preview_material


@pytest.fixture
def stage_path(tmp_path):
    path = tmp_path / "scene.usda"
    stage = new_stage(path)
    m = plane(stage, size=2.0)
    bind(m, preview_material(stage, "/World/Mat", diffuseColor=(0.6, 0.5, 0.4), roughness=0.3))
    ortho_camera(stage, aperture=30.0)
    distant_light(stage, elevation_deg=50.0, azimuth_deg=20.0, intensity=3.0, specular=1.0)
    stage.Save()
    return path


def run(*args):
    """Run the CLI in a subprocess, as users do (checks exit codes and stderr)."""
    return subprocess.run([sys.executable, "-m", "furrow.cli", *map(str, args)],
                          capture_output=True, text=True)


def test_writes_exr_png_and_stats(tmp_path, stage_path):
    exr, png, stats = tmp_path / "o.exr", tmp_path / "o.png", tmp_path / "s.json"
    r = run("render", stage_path, "-o", exr, "-o", png, "--res", 40, 30, "--stats", stats)
    assert r.returncode == 0, r.stderr
    data = json.loads(stats.read_text())
    for key in ("render_seconds", "load_seconds", "threads", "spp", "resolution", "effects",
                "counters", "memory_bytes"):
        assert key in data
    assert data["resolution"] == [40, 30] and data["spp"] == 1
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not list(tmp_path.glob("*.tmp*")), "no temporary file left behind"


@pytest.mark.skipif(shutil.which("oiiotool") is None, reason="oiiotool not installed")
def test_exr_is_float_rgba_for_oiiotool(tmp_path, stage_path):
    exr = tmp_path / "o.exr"
    assert main(["render", str(stage_path), "-o", str(exr), "--res", "16", "16"]) == 0
    info = subprocess.run(["oiiotool", "--info", "-v", str(exr)], capture_output=True,
                          text=True).stdout
    assert "16 x   16, 4 channel, float" in info and "R, G, B, A" in info


@pytest.mark.parametrize("method", ["grooves", "geometry"])
def test_same_image_for_any_thread_count(tmp_path, stage_path, method):
    from furrow.render import RenderRequest, render
    def run(threads, seed):
        return render(RenderRequest(stage=str(stage_path), outputs=[], resolution=(37, 23), spp=5,
                                    threads=threads, seed=seed, method=method)).image
    imgs = [run(t, 3) for t in (1, 2, 3)]
    assert all(np.array_equal(imgs[0], im) for im in imgs[1:])
    # Point-sampled geometry jitters samples in their strata, so the seed
    # moves them; the grooves method integrates each stratum from its centre.
    assert np.array_equal(imgs[0], run(2, 4)) == (method == "grooves")


def test_no_file_for_missing_stage(tmp_path):
    out = tmp_path / "o.exr"
    r = run("render", tmp_path / "nope.usda", "-o", out)
    assert r.returncode == 2 and "nope.usda" in r.stderr and "Traceback" not in r.stderr
    assert not out.exists()


def test_unparsable_stage_exits_2(tmp_path):
    bad = tmp_path / "bad.usda"
    bad.write_text('#usda 1.0\ndef Xform "A" {\n  float x = \n')
    r = run("render", bad, "-o", tmp_path / "o.exr")
    assert r.returncode == 2 and "bad.usda" in r.stderr and "Traceback" not in r.stderr


def test_failed_render_keeps_the_previous_output(tmp_path, stage_path):
    out = tmp_path / "o.exr"
    out.write_bytes(b"previous")
    r = run("render", stage_path, "-o", out, "--camera", "/World/Nope")
    assert r.returncode == 1 and "/World/Nope" in r.stderr and "Traceback" not in r.stderr
    assert out.read_bytes() == b"previous"


def test_stage_without_camera_or_light_is_framed_and_lit_with_warnings(tmp_path):
    """As usdrecord: a camera framing the stage's bounds from the front and a
    camera headlight, each announced by one warning line (issue 11)."""
    from furrow.render import RenderRequest, render
    path = tmp_path / "nocam.usda"
    stage = new_stage(path)  # Z up: the front is -Y, so the plane stands in XZ
    m = plane(stage)
    m.GetPointsAttr().Set([(-1, 0, -1), (1, 0, -1), (1, 0, 1), (-1, 0, 1)])
    stage.Save()
    r = run("render", path, "-o", tmp_path / "o.exr", "--res", "32", "24")
    assert r.returncode == 0 and "Traceback" not in r.stderr
    warnings = [ln for ln in r.stderr.splitlines() if "warning" in ln]
    assert len(warnings) == 2
    assert "no camera" in warnings[0] and "no lights" in warnings[1]
    img = render(RenderRequest(stage=str(path), outputs=[], resolution=(32, 24))).image
    # The square fills the height of the 50 mm lens' view, centred, lit
    # head-on: grey 0.18 Lambert under irradiance pi is 0.18 (less Fresnel),
    # plus the default material's specular highlight (ior 1.5) at the centre.
    assert img[12, 16, 3] == 1 and img[0, 0, 3] == 0
    assert img[12, 2, 3] == 0 and img[12, 10, 3] == 1  # the square's sides, at y 1 and x 0.75
    assert 0.17 < img[12, 16, 0] < 0.5


@pytest.mark.parametrize("args,code", [
    (["--spp", "0"], 1),
    (["--res", "0", "10"], 1),
    (["-o", "x.bmpx"], 1),
    (["-o", "/nonexistent/dir/o.exr"], 2),
])
def test_bad_arguments(tmp_path, stage_path, args, code):
    argv = ["render", stage_path, "-o", tmp_path / "o.exr", *args]
    r = run(*argv)
    assert r.returncode == code, r.stderr
    assert "Traceback" not in r.stderr and r.stderr.strip()


def test_help_explains(tmp_path):
    r = run("render", "--help")
    assert r.returncode == 0 and "--spp" in r.stdout and "footprint" in r.stdout
