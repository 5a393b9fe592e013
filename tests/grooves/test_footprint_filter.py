"""Footprint filters (4.2): the projected box filter of the pixel footprint
(parallelogram, the default) against the converged image of many small
footprints, for grooves oblique to the pixel grid; and the paper's
largest-axis segment, exact when grooves follow the pixel grid."""
import numpy as np
import pytest

from furrow import _core, patterns
from furrow.delegate import SceneDelegate
from furrow.stage_io import open_stage
from grooves.scenes import grooved_plane


def _rel_rmse(a, b):
    return np.sqrt(np.mean((a - b) ** 2)) / np.sqrt(np.mean(b ** 2))


def _scene(tmp_path, angle):
    paths = [np.array(p) for p in patterns.parallel(60, angle_deg=angle).paths]
    grooved_plane(tmp_path / "s.usda", patterns.v_profile(0.006, 0.004), paths=paths,
                  view_tilt_deg=20.0, light_elev=35.0)
    return SceneDelegate(open_stage(tmp_path / "s.usda")).translate(resolution=(64, 64))


def _render(sc, spp, filt):
    _core.set_groove_settings(sc.core, footprint_filter=filt)
    return _core.render(sc.core, 64, 64, spp=spp, threads=2)[0][..., :3]


def test_parallelogram_filter_converges_for_oblique_grooves(tmp_path):
    sc = _scene(tmp_path, 57.0)
    ref = _render(sc, 400, "parallelogram")
    par = _rel_rmse(_render(sc, 1, "parallelogram"), ref)
    big = _rel_rmse(_render(sc, 1, "largestAxis"), ref)
    assert par < 0.02, par
    assert par < big, (par, big)


def test_filters_agree_when_grooves_follow_the_pixel_grid(tmp_path):
    sc = _scene(tmp_path, 90.0)
    assert np.allclose(_render(sc, 1, "parallelogram"), _render(sc, 1, "largestAxis"),
                       rtol=1e-5, atol=1e-7)


def test_unknown_filter_is_refused():
    with pytest.raises(ValueError, match="footprint filter"):
        _core.set_groove_settings(_core.Scene(), footprint_filter="gauss")
