"""How EXRs are stored: the compression (a RenderProduct's
driver:parameters:OpenEXR:compression, as husk reads it, or
--exr-compression) and half channels for RenderVars of dataType half or
color3h. Checked by reading the files back through OpenImageIO."""
import dataclasses
import subprocess
import sys

import numpy as np
import pytest
from pxr import Sdf, Usd

from furrow import _core, contract
from furrow.cli_farm import write_stitched
from furrow.render import RenderRequest, render
from pipeline_stages import add_render_settings, grooved_plane

LOSSLESS = ("none", "rle", "zips", "zip", "piz", "b44", "b44a")  # b44: lossy on half only
ATTR = "driver:parameters:OpenEXR:compression"


def furrow(*args, cwd):
    return subprocess.run([sys.executable, "-m", "furrow.cli", *map(str, args)], cwd=cwd,
                          capture_output=True, text=True, timeout=300)


def random_pixels(seed=0, shape=(17, 23, 3)):
    rng = np.random.default_rng(seed)
    return (rng.standard_normal(shape) * 10.0 ** rng.integers(-6, 6, shape)).astype(np.float32)


def test_the_core_writes_the_compressions_the_contract_lists():
    assert tuple(_core.EXR_COMPRESSIONS) == contract.EXR_COMPRESSIONS


@pytest.mark.parametrize("name", contract.EXR_COMPRESSIONS)
def test_every_compression_round_trips(tmp_path, name):
    px = random_pixels()
    path = str(tmp_path / "c.exr")
    _core.write_exr(path, px, ["R", "G", "B"], (0, 0), (23, 17), {}, compression=name)
    back = _core.read_image(path)
    assert back["attributes"]["compression"] == name
    if name in LOSSLESS:
        assert np.array_equal(back["pixels"], px)
    elif name == "pxr24":  # float rounded to a 15-bit mantissa: relative error <= 2^-16
        assert np.all(np.abs(back["pixels"] - px) <= np.abs(px) * 2.0 ** -15)
    else:  # dwaa/dwab: lossy, but every pixel reads back finite
        assert np.all(np.isfinite(back["pixels"]))


def test_half_channels_hold_the_nearest_half(tmp_path):
    px = np.random.default_rng(1).random((9, 11, 4)).astype(np.float32)
    path = str(tmp_path / "h.exr")
    _core.write_exr(path, px, ["R", "G", "B", "A"], (0, 0), (11, 9), {},
                    half_channels=["R", "G", "B"])
    back = _core.read_image(path)["pixels"]
    assert np.array_equal(back[..., :3], px[..., :3].astype(np.float16).astype(np.float32))
    assert np.array_equal(back[..., 3], px[..., 3])  # A stays float


def test_unknown_compression_is_refused_by_the_core(tmp_path):
    with pytest.raises(ValueError, match="unknown OpenEXR compression 'lzma'"):
        _core.write_exr(str(tmp_path / "x.exr"), random_pixels(), ["R", "G", "B"], (0, 0),
                        (23, 17), {}, compression="lzma")
    assert not (tmp_path / "x.exr").exists()


@pytest.fixture
def product_stage(tmp_path):
    """One product: color3h beauty, float alpha, rle from the product."""
    path = tmp_path / "scene.usda"
    stage = grooved_plane(str(path))
    settings = add_render_settings(stage, "/Render/Settings", [
        ("Main", "main.exr", None, [("color", "color", "color3h", ""),
                                    ("alpha", "alpha", "float", "A")])])
    stage.SetMetadata("renderSettingsPrimPath", str(settings.GetPath()))
    product = stage.GetPrimAtPath("/Render/Settings/Main")
    product.CreateAttribute(ATTR, Sdf.ValueTypeNames.String).Set("rle")
    stage.Save()
    return path


def test_product_compression_and_half_beauty(tmp_path, product_stage):
    """The product's rle and its color3h beauty, then --exr-compression."""
    r = furrow("render", product_stage.name, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    main = _core.read_image(str(tmp_path / "main.exr"))
    assert main["attributes"]["compression"] == "rle"
    rgb = main["pixels"][..., [main["channels"].index(c) for c in "RGB"]]
    assert rgb.max() > 0 and np.array_equal(rgb, rgb.astype(np.float16).astype(np.float32))
    # The command line overrides every product's compression.
    r = furrow("render", product_stage.name, "--exr-compression", "piz", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert _core.read_image(str(tmp_path / "main.exr"))["attributes"]["compression"] == "piz"


def test_a_token_compression_is_read_too(tmp_path, product_stage):
    stage = Usd.Stage.Open(str(product_stage))
    prim = stage.GetPrimAtPath("/Render/Settings/Main")
    prim.RemoveProperty(ATTR)
    prim.CreateAttribute(ATTR, Sdf.ValueTypeNames.Token).Set("zips")
    stage.Save()
    assert furrow("render", product_stage.name, cwd=tmp_path).returncode == 0
    assert _core.read_image(str(tmp_path / "main.exr"))["attributes"]["compression"] == "zips"


@pytest.mark.parametrize("value,type_name", [("lzma", "String"), (3, "Int")])
def test_a_bad_product_compression_is_one_line(tmp_path, product_stage, value, type_name):
    stage = Usd.Stage.Open(str(product_stage))
    prim = stage.GetPrimAtPath("/Render/Settings/Main")
    prim.RemoveProperty(ATTR)
    prim.CreateAttribute(ATTR, getattr(Sdf.ValueTypeNames, type_name)).Set(value)
    stage.Save()
    for verb in ("validate", "render"):
        r = furrow(verb, product_stage.name, cwd=tmp_path)
        assert r.returncode == 1, (verb, r.stderr)
        assert "Traceback" not in r.stderr
        assert ATTR in r.stdout + r.stderr and "/Render/Settings/Main" in r.stdout + r.stderr
    assert not (tmp_path / "main.exr").exists()
    r = furrow("render", product_stage.name, "--exr-compression", "lzw", cwd=tmp_path)
    assert r.returncode == 1 and "invalid choice: 'lzw'" in r.stderr


def test_stitched_buckets_keep_the_storage(tmp_path, product_stage):
    """The farm's --buckets path writes the client-side file with the
    product's compression and half channels, equal to a whole-frame render."""
    base = RenderRequest(stage=str(product_stage), outputs=[], products=True,
                         base_dir=str(tmp_path), frame=1.0, exr_compression="zips")
    whole = render(base).stats["products"][0]["outputs"][0]
    reference = _core.read_image(whole)
    bands = []
    for b in range(3):
        stats = render(dataclasses.replace(base, bucket=(b, 3))).stats
        bands.append({"frame": 1.0, "render_seconds": 0.0, "load_seconds": 0.0,
                      "task_seconds": 0.0, "worker": "here", "outputs": [whole],
                      "products": stats["products"]})
    write_stitched(bands)
    stitched = _core.read_image(whole)
    assert stitched["attributes"]["compression"] == "zips"
    assert np.array_equal(stitched["pixels"], reference["pixels"])
