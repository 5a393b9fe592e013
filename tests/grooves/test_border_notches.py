"""Camera rays that pass below a grooved mesh's edge (render/notch_hit.h,
scene/border_skirts.h): seen from outside a UV border at a grazing angle,
a groove that runs off the surface is an open notch, and the rays that
pass just below the edge meet its walls. The grooves method shades them
through the footprint where each ray crossed the surface's plane, its
faces clipped to the UV border; the geometry method's triangles are the
reference (256 spp), as in test_uv_border.py."""
import numpy as np
import pytest

from furrow.bench import errors
from furrow.render import RenderRequest, render
from grooves.scenes import border_stage as _stage


def _render(path, method, spp=1, threads=0):
    out = render(RenderRequest(stage=path, outputs=[], resolution=(64, 64), method=method,
                               spp=spp, camera="/World/Cam", threads=threads))
    return out.image, out.stats


# Relative RMSE per pixel, whole image, 64x64, measured 2026-12-25: with the
# UV border clipped but no ray below the edge shaded, 8.99% and 15.93%;
# with the notches, 1.02% and 1.65%.
@pytest.mark.parametrize("light_deg, bound", [(40.0, 0.015), (8.0, 0.025)])
def test_the_notches_below_the_near_border_match_the_triangles(tmp_path, light_deg, bound):
    path = _stage(tmp_path / "s.usda", near=True, light_deg=light_deg)
    g, s = _render(path, "grooves")
    r, _ = _render(path, "geometry", spp=256)
    assert np.all(np.isfinite(g))
    assert s["counters"]["notch_hits"] > 0
    assert errors(g, r)[0] < bound
    # The coverage too: the notches cover what the triangles' do (measured
    # 0.77% and 0.16% more; a few pixels on the edge, dark either way, are
    # covered where the triangles leave them open).
    assert abs(g[..., 3].sum() / r[..., 3].sum() - 1) < 0.02


def test_no_ray_passes_below_a_border_seen_from_over_the_surface(tmp_path):
    _, s = _render(_stage(tmp_path / "s.usda", near=False), "grooves")
    assert s["counters"]["notch_hits"] == 0


def test_thread_counts_render_the_notches_alike(tmp_path):
    path = _stage(tmp_path / "s.usda", near=True, light_deg=8.0)
    one, _ = _render(path, "grooves", threads=1)
    two, _ = _render(path, "grooves", threads=2)
    np.testing.assert_array_equal(one, two)
