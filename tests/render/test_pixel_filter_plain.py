"""Pixel filters on plain surfaces (render/sampler.h): samples drawn from
the filter (equal-mass strata), so a constant image stays constant and a
coverage edge gives the filter's integrated step response."""
import numpy as np
import pytest
from pxr import UsdGeom

from furrow import _core
from furrow.delegate import SceneDelegate
from furrow.stage_io import open_stage
from stagekit import bind, distant_light, new_stage, ortho_camera, plane, preview_material

NAMES = ("box", "tent", "gaussian", "blackman-harris")
RES = 16


def _scene(tmp_path, shift):
    path = tmp_path / "s.usda"
    stage = new_stage(path)
    m = plane(stage, size=1.0)
    UsdGeom.XformCommonAPI(m).SetTranslate((shift, 0.0, 0.0))
    bind(m, preview_material(stage, "/World/Mat", diffuseColor=(0.6, 0.5, 0.4), roughness=0.5))
    ortho_camera(stage, aperture=8.0, height=5.0)
    distant_light(stage, elevation_deg=60.0, azimuth_deg=90.0, intensity=3.0, specular=1.0)
    stage.Save()
    return SceneDelegate(open_stage(path)).translate(resolution=(RES, RES))


def _render(sc, name, spp, **kw):
    return _core.render(sc.core, RES, RES, spp=spp, threads=2, filter=name, **kw)[0]


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("spp", [1, 9])
def test_constant_image_stays_constant(tmp_path, name, spp):
    sc = _scene(tmp_path, 0.0)  # the plane fills the view
    img = _render(sc, name, spp)
    assert np.allclose(img, img[RES // 2, RES // 2], rtol=1e-6, atol=0)


@pytest.mark.parametrize("name", ("tent", "gaussian", "blackman-harris"))
def test_coverage_edge_gives_the_step_response(tmp_path, name):
    """A plane edge along a pixel column: each pixel's coverage (alpha) is
    the filter's mass on the plane's side, 1 - G((e - c) / r) for the edge e
    and pixel centre c, to within one of the 16 equal-mass strata per axis."""
    # The plane [-1, 1]^2 moved to x in [0, 2]: its edge 0.3 px right of the
    # centre line of the 0.8 units wide view.
    sc = _scene(tmp_path, 1.0 + 0.3 * 0.8 / RES)
    box = _render(sc, "box", 256)[RES // 2, :, 3]
    edge = RES - np.sum(box)  # x of the edge in pixels: everything left of it is background
    alpha = _render(sc, name, 256)[RES // 2, :, 3]
    width = {"tent": 2.0, "gaussian": 2.0, "blackman-harris": 3.0}[name]
    centres = np.arange(RES) + 0.5
    _, G = _core.kernel.filter_profile(name, 0, (edge - centres) / (width / 2))
    assert np.abs(alpha - (1 - G)).max() <= 1 / 16 + 1e-6, np.abs(alpha - G).max()
    assert edge == pytest.approx(RES / 2 + 0.3, abs=1 / 16)  # the box's 16 strata
