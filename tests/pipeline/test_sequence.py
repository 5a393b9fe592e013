"""Frame ranges, frame tokens, and attributes read at each frame's time."""
import dataclasses
import subprocess
import sys

import numpy as np
import pytest

from furrow import _core
from furrow.errors import FurrowError
from furrow.frames import expand_frame_tokens, parse_frames
from pipeline_stages import HALF_WIDTH, add_render_settings, animated_stage

FRAMES = 24
VARS = [("color", "color", "color3f", ""), ("alpha", "alpha", "float", "A"),
        ("coverage", "groove:coverage", "float", None), ("depth", "depth", "float", None)]


def furrow(*args, cwd):
    return subprocess.run([sys.executable, "-m", "furrow.cli", *map(str, args)], cwd=cwd,
                          capture_output=True, text=True, timeout=600)


def make_animated(folder, product_name="anim.$F4.exr", resolution=(24, 24)):
    path = folder / "anim.usda"
    stage = animated_stage(str(path), FRAMES)
    add_render_settings(stage, "/Render/Settings",
                        [("Beauty", product_name, resolution, VARS)])
    stage.Save()
    return path


@pytest.mark.parametrize("text, frames", [
    ("7", [7.0]), ("1-5", [1.0, 2.0, 3.0, 4.0, 5.0]), ("1-240x2", [1.0 + 2 * i for i in range(120)]),
    ("1-4,10,3", [1.0, 2.0, 3.0, 4.0, 10.0]), ("1.5-2.5x0.5", [1.5, 2.0, 2.5])])
def test_parse_frames(text, frames):
    assert parse_frames(text) == frames


@pytest.mark.parametrize("text", ["", "a-b", "5-1", "1-5x0", "1-5x-1", "nan", "1-1e9"])
def test_bad_frame_ranges_are_errors(text):
    with pytest.raises(FurrowError):
        parse_frames(text)


def test_frame_tokens():
    assert expand_frame_tokens("a.$F4.exr", 12) == "a.0012.exr"
    assert expand_frame_tokens("a.####.exr", 7) == "a.0007.exr"
    assert expand_frame_tokens("a.$F.exr", 7) == "a.7.exr"
    assert expand_frame_tokens("a.$F4.exr", 12.5) == "a.0012.5.exr"
    assert expand_frame_tokens("a.#.exr", -3) == "a.-3.exr"


def test_sequence_follows_time_samples(tmp_path):
    """Each frame reads the camera and the groove profile at its time: the
    camera slides (the plane moves in the image) and the groove widens
    from 0.1 to 0.2 UV (coverage per row doubles)."""
    make_animated(tmp_path)
    r = furrow("render", "anim.usda", "--frames", f"1-{FRAMES}", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert r.stderr.count("furrow render: frame") == FRAMES and "ALF_PROGRESS 100%" in r.stderr
    images = [_core.read_image(str(tmp_path / f"anim.{f:04d}.exr")) for f in range(1, FRAMES + 1)]
    assert [im["attributes"]["furrow:frame"] for im in images] == list(range(1, FRAMES + 1))
    cov = [im["pixels"][..., im["channels"].index("coverage")] for im in images]
    pixel_u = 3.0 / 24 / 2  # a pixel's width in UV
    assert cov[0][12].sum() == pytest.approx(2 * HALF_WIDTH / pixel_u, rel=1e-3)
    assert cov[-1][12].sum() == pytest.approx(2 * 2 * HALF_WIDTH / pixel_u, rel=1e-3)
    alpha = [im["pixels"][..., im["channels"].index("A")] for im in images]
    first_column = [np.flatnonzero(a[12] > 0.5)[0] for a in alpha]
    assert first_column[-1] < first_column[0]  # camera moved +x: the plane moves left
    # -o names with #### work the same; a sequence without a token is refused.
    r = furrow("render", "anim.usda", "--frames", "3-4", "-o", "o.####.exr", "--res", 24, 24,
               "-q", cwd=tmp_path)
    assert r.returncode == 0 and r.stderr == ""
    assert np.array_equal(_core.read_image(str(tmp_path / "o.0004.exr"))["pixels"],
                          images[3]["pixels"][..., [images[3]["channels"].index(c)
                                                    for c in "RGBA"]])
    r = furrow("render", "anim.usda", "--frames", "3-4", "-o", "o.exr", cwd=tmp_path)
    assert r.returncode == 1 and "frame token" in r.stderr


def test_products_without_frame_token_refused_for_sequences(tmp_path):
    make_animated(tmp_path, product_name="still.exr")
    r = furrow("render", "anim.usda", "--frames", "1-3", cwd=tmp_path)
    assert r.returncode == 1 and "same file" in r.stderr and "Traceback" not in r.stderr
    assert not (tmp_path / "still.exr").exists()


def test_motion_blur_averages_the_shutter(tmp_path):
    """--motion-samples N: the beauty is the mean of the renders at the N
    stratum centres of [frame + shutter:open, frame + shutter:close]; the
    camera slides, so the blurred frame differs from the instant."""
    from pxr import Usd, UsdGeom, UsdRender

    from furrow.render import RenderRequest, render
    path = make_animated(tmp_path)
    stage = Usd.Stage.Open(str(path))
    cam = UsdGeom.Camera(stage.GetPrimAtPath("/World/Cam"))
    cam.CreateShutterOpenAttr(-0.5)
    cam.CreateShutterCloseAttr(0.5)
    stage.Save()
    r = furrow("render", path.name, "--frame", 10, "--motion-samples", 4, "-o", "mb.exr",
               cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    blurred = _core.read_image(str(tmp_path / "mb.exr"))
    times = [9.625, 9.875, 10.125, 10.375]
    assert blurred["attributes"]["furrow:shutterTimes"] == str(times)

    def beauty(frame, samples=1):
        return render(RenderRequest(stage=str(path), outputs=[], frame=frame,
                                    resolution=(32, 32), motion_samples=samples)).image
    instants = [beauty(t) for t in times]
    mean = (sum(i.astype(np.float64) for i in instants) / 4).astype(np.float32)
    rgba = np.stack([blurred["pixels"][..., blurred["channels"].index(c)] for c in "RGBA"], -1)
    assert np.array_equal(rgba, mean)
    assert np.array_equal(beauty(10, 4), mean) and not np.array_equal(mean, beauty(10))
    # disableMotionBlur on the settings turns it off.
    UsdRender.Settings(stage.GetPrimAtPath("/Render/Settings")).CreateDisableMotionBlurAttr(True)
    stage.Save()
    assert np.array_equal(beauty(10, 4), beauty(10))


def test_unchanged_layers_are_validated_once_an_edited_layer_again(tmp_path, monkeypatch):
    """Frames of one stage in one process (a sequence, a farm worker) pay
    its validation once; a layer edited between two frames is validated
    again, so invalid data written in between is still refused."""
    import furrow.validation
    from furrow.render import RenderRequest, render
    from pipeline_stages import grooved_plane
    from pxr import Usd
    calls = []
    validate = furrow.validation.validate_stage
    monkeypatch.setattr(furrow.validation, "validate_stage",
                        lambda *a: calls.append(a[1]) or validate(*a))
    path = tmp_path / "plane.usda"
    grooved_plane(str(path)).Save()
    request = RenderRequest(stage=str(path), outputs=[str(tmp_path / "f.$F4.png")],
                            resolution=(8, 8))
    for frame in (1, 2, 3):
        render(dataclasses.replace(request, frame=frame))
    assert len(calls) == 1
    stage = Usd.Stage.Open(str(path))
    stage.GetPrimAtPath("/World/Grooves/V").GetAttribute("points").Set(
        [(-0.05, 0.0), (0.0, float("nan")), (0.05, 0.0)])
    stage.Save()
    del stage
    with pytest.raises(FurrowError, match="/World/Grooves/V"):
        render(dataclasses.replace(request, frame=4))
    assert len(calls) == 2
