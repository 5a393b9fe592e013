"""UsdRender products and vars: `furrow render STAGE` with no -o writes one
multi-channel EXR per RenderProduct, channels named by the RenderVars, AOV
values equal to the renderer's own per-pixel data and to closed forms."""
import json
import subprocess
import sys

import numpy as np
import pytest
from pxr import Gf

from furrow import _core
from furrow.delegate.camera_adapter import CONFORM_POLICIES, conform_window
from pipeline_stages import (CAMERA_HEIGHT, GROOVE_U, HALF_WIDTH, add_render_settings,
                             expected_groove_coverage, grooved_plane, pixel_u_ranges)

FIVE_VARS = [
    ("Main", "main.exr", None, [("color", "color", "color3f", ""),
                                ("alpha", "alpha", "float", "A"),
                                ("depth", "depth", "float", None)]),
    ("Grooves", "grooves.exr", (48, 48), [("N", "normal", "normal3f", None),
                                          ("coverage", "groove:coverage", "float", None)]),
]
IDS = [("Ids", "ids.exr", None, [("st", "st", "texCoord2f", None),
                                 ("primId", "primId", "int", None),
                                 ("facet", "groove:facetId", "int", None),
                                 ("groove", "groove:id", "int", None)])]


def furrow(*args, cwd):
    return subprocess.run([sys.executable, "-m", "furrow.cli", *map(str, args)], cwd=cwd,
                          capture_output=True, text=True, timeout=300)


def channel(image, name):
    return image["pixels"][..., image["channels"].index(name)]


@pytest.fixture
def stage_path(tmp_path):
    path = tmp_path / "scene.usda"
    stage = grooved_plane(str(path))
    settings = add_render_settings(stage, "/Render/Settings", FIVE_VARS)
    add_render_settings(stage, "/Render/Ids", IDS)
    stage.SetMetadata("renderSettingsPrimPath", str(settings.GetPath()))
    stage.Save()
    return path


def test_two_products_five_vars_from_the_stage_alone(tmp_path, stage_path):
    r = furrow("render", stage_path.name, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "load" in r.stderr and "render" in r.stderr
    main = _core.read_image(str(tmp_path / "main.exr"))
    grooves = _core.read_image(str(tmp_path / "grooves.exr"))
    # (OpenEXR stores channels by name; readers choose their order.)
    assert sorted(main["channels"]) == sorted(["R", "G", "B", "A", "depth"])
    assert sorted(grooves["channels"]) == sorted(["N.X", "N.Y", "N.Z", "coverage"])
    assert main["pixels"].shape == (32, 32, 5) and grooves["pixels"].shape == (48, 48, 4)

    # Depth of the plane z = 0 seen from the camera at z = 5, background inf.
    alpha, depth = channel(main, "A"), channel(main, "depth")
    assert np.all(depth[alpha == 1] == CAMERA_HEIGHT) and np.all(np.isinf(depth[alpha == 0]))
    # Normals of the plane face the camera.
    covered = channel(grooves, "N.Z") != 0
    assert covered.sum() > 0.4 * covered.size
    assert np.all(channel(grooves, "N.X")[covered] == 0) and np.all(
        channel(grooves, "N.Z")[covered] == 1)
    # Groove coverage of each pixel: the exact overlap of its u interval
    # with the groove [0.45, 0.55], in rows well inside the plane.
    cov = channel(grooves, "coverage")
    rows = slice(16, 32)
    assert np.allclose(cov[rows], expected_groove_coverage(48)[None, :], atol=1e-4)
    assert cov[rows].sum(axis=1) == pytest.approx(np.full(16, 2 * HALF_WIDTH / (1.5 / 48)),
                                                  rel=1e-4)

    # Metadata: the stage, camera matrices, the product, timings, version.
    attrs = main["attributes"]
    assert attrs["furrow:stage"] == str(stage_path)
    assert attrs["furrow:product"] == "/Render/Settings/Main"
    assert attrs["furrow:camera"] == "/World/Cam" and attrs["furrow:renderSeconds"] > 0
    assert len(attrs["worldToCamera"]) == 16 and len(attrs["worldToNDC"]) == 16
    assert attrs["furrow:version"] == __import__("furrow").__version__


def test_aovs_are_the_renderers_own_per_pixel_data(tmp_path, stage_path):
    """The EXR channels are exactly what the core computed for each pixel."""
    from furrow.delegate import SceneDelegate
    from furrow.stage_io import open_stage
    assert furrow("render", stage_path.name, cwd=tmp_path).returncode == 0
    delegate = SceneDelegate(open_stage(stage_path))
    scene = delegate.translate(resolution=(48, 48))
    rgba, stats = _core.render(scene.core, 48, 48, aovs=True)
    grooves = _core.read_image(str(tmp_path / "grooves.exr"))
    assert np.array_equal(channel(grooves, "coverage"), stats["aovs"]["groove:coverage"])
    normal = np.stack([channel(grooves, f"N.{c}") for c in "XYZ"], axis=-1)
    assert np.array_equal(normal, stats["aovs"]["normal"])
    # The beauty is unchanged by the AOV pass.
    assert np.array_equal(rgba, _core.render(scene.core, 48, 48)[0])


def test_settings_option_st_prim_and_groove_ids(tmp_path, stage_path):
    r = furrow("render", stage_path.name, "--settings", "/Render/Ids", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert not (tmp_path / "main.exr").exists()
    ids = _core.read_image(str(tmp_path / "ids.exr"))
    assert sorted(ids["channels"]) == sorted(["st.X", "st.Y", "primId", "facet", "groove"])
    prim = channel(ids, "primId")
    assert json.loads(ids["attributes"]["furrow:primIds"]) == ["/World/Plane"]
    assert set(np.unique(prim)) == {-1.0, 0.0}
    # st at each pixel centre: u = (x + 1) / 2 of the column's centre.
    u0, u1 = pixel_u_ranges(32)
    on = prim == 0
    assert np.allclose(channel(ids, "st.X")[on], np.broadcast_to((u0 + u1) / 2, (32, 32))[on],
                       atol=1e-5)
    # Groove ids: the one path where the groove covers the pixel, none far
    # from it; the dominant facet is one of the V's two facets, both seen.
    coverage = np.broadcast_to(expected_groove_coverage(32), (32, 32))
    inside = on & (coverage > 0)
    far = on & (np.abs((u0 + u1) / 2 - GROOVE_U) > 0.25)[None, :]
    assert np.all(channel(ids, "groove")[inside] == 0)
    assert np.all(channel(ids, "groove")[far] == -1)
    assert set(np.unique(channel(ids, "facet")[inside])) == {0.0, 1.0}
    assert np.all(channel(ids, "facet")[far] == -1)


def test_several_settings_need_a_choice(tmp_path):
    path = tmp_path / "two.usda"
    stage = grooved_plane(str(path))
    add_render_settings(stage, "/Render/A", FIVE_VARS)
    add_render_settings(stage, "/Render/B", IDS)
    stage.Save()
    r = furrow("render", path.name, cwd=tmp_path)
    assert r.returncode == 1 and "--settings" in r.stderr and "Traceback" not in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1
    r = furrow("render", path.name, "--settings", "/World/Plane", cwd=tmp_path)
    assert r.returncode == 1 and "/World/Plane" in r.stderr


def test_bad_render_var_is_one_line(tmp_path):
    path = tmp_path / "bad.usda"
    stage = grooved_plane(str(path))
    add_render_settings(stage, "/Render/S", [("P", "p.exr", None,
                                              [("x", "Ci", "color3f", None)])])
    stage.Save()
    r = furrow("render", path.name, cwd=tmp_path)
    assert r.returncode == 1 and "sourceName 'Ci'" in r.stderr and "Traceback" not in r.stderr


def test_data_window_crops_the_display_window(tmp_path, stage_path):
    from pxr import Usd, UsdRender
    stage = Usd.Stage.Open(str(stage_path))
    main = UsdRender.Product(stage.GetPrimAtPath("/Render/Settings/Main"))
    main.CreateDataWindowNDCAttr(Gf.Vec4f(0.1, 0.25, 0.75, 0.5))
    main.CreateProductNameAttr("crop.exr")
    stage.Save()
    assert furrow("render", stage_path.name, cwd=tmp_path).returncode == 0
    crop = _core.read_image(str(tmp_path / "crop.exr"))
    # x 3..24 (centres inside [0.1, 0.75] * 32, across the plane's edge),
    # rows from the top 16..24.
    assert crop["origin"] == (3, 16) and crop["display"] == (32, 32)
    assert crop["pixels"].shape == (8, 21, 5)
    main.GetDataWindowNDCAttr().Clear()
    main.CreateProductNameAttr("full.exr")
    stage.Save()
    assert furrow("render", stage_path.name, cwd=tmp_path).returncode == 0
    whole = _core.read_image(str(tmp_path / "full.exr"))["pixels"]
    assert np.array_equal(crop["pixels"], whole[16:24, 3:24])  # the region is exact


@pytest.mark.parametrize("spp", [1, 4])
def test_regions_are_bit_identical_to_the_whole_image(stage_path, spp):
    """Any pixel rectangle, across silhouettes and the groove, renders the
    whole image's pixels and AOVs exactly (edges see their neighbours)."""
    from furrow.delegate import SceneDelegate
    from furrow.stage_io import open_stage
    scene = SceneDelegate(open_stage(stage_path)).translate(resolution=(40, 30))
    whole, stats = _core.render(scene.core, 40, 30, spp=spp, aovs=True)
    for x0, y0, x1, y1 in [(0, 0, 40, 30), (3, 2, 17, 29), (16, 0, 40, 7), (5, 5, 6, 6)]:
        part, pst = _core.render(scene.core, 40, 30, spp=spp, aovs=True, region=(x0, y0, x1, y1))
        assert np.array_equal(part, whole[y0:y1, x0:x1])
        for name, aov in stats["aovs"].items():
            assert np.array_equal(pst["aovs"][name], aov[y0:y1, x0:x1]), name
    with pytest.raises(ValueError):
        _core.render(scene.core, 40, 30, region=(0, 0, 41, 30))


@pytest.mark.parametrize("policy", CONFORM_POLICIES)
def test_aspect_ratio_conform_policies(policy):
    """A 2:1 aperture into a 1:1 image, as UsdRenderSettingsBase says."""
    window = Gf.Range2d(Gf.Vec2d(-2, -1), Gf.Vec2d(2, 1))
    got = conform_window(window, 1.0, policy)
    size = {"expandAperture": (4, 4), "cropAperture": (2, 2), "adjustApertureWidth": (2, 2),
            "adjustApertureHeight": (4, 4), "adjustPixelAspectRatio": (4, 2)}[policy]
    assert tuple(got.GetSize()) == size and tuple(got.GetMidpoint()) == (0, 0)


def test_pixel_aspect_ratio_widens_the_image(tmp_path, stage_path):
    """pixelAspectRatio 2 at 32x16: square window, each pixel twice as wide."""
    from pxr import Usd, UsdRender
    stage = Usd.Stage.Open(str(stage_path))
    main = UsdRender.Product(stage.GetPrimAtPath("/Render/Settings/Main"))
    main.CreatePixelAspectRatioAttr(2.0)
    main.CreateResolutionAttr(Gf.Vec2i(16, 32))
    stage.Save()
    assert furrow("render", stage_path.name, cwd=tmp_path).returncode == 0
    img = _core.read_image(str(tmp_path / "main.exr"))
    assert img["pixels"].shape == (32, 16, 5)
    assert img["attributes"]["PixelAspectRatio"] == 2.0
    # The same 3 x 3 world window: the plane covers the same 2/3 of both axes.
    alpha = channel(img, "A")
    assert alpha[16].sum() == pytest.approx(16 * 2 / 3, abs=0.3)  # edge strata: 1/4 steps
    assert alpha[:, 8].sum() == pytest.approx(32 * 2 / 3, abs=0.3)
