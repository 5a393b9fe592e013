"""The surface's UV border in the grooves method (docs/grooves.md, "The
surface's UV border"): footprints reaching it take the polygon path with
every face clipped to the base mesh's UV domain, and what sees no facet
goes on to the scene behind, as the geometry method's triangles, which stop
at the border, show it. Grooves run off a plane's border (open notches)
and are seen at grazing angles from both sides, with and without a light
grazing the border, against the geometry method."""
import os
import sys

import numpy as np
import pytest

from furrow.bench import errors
from furrow.bench_reference import interior_error
from furrow.render import RenderRequest, render
from grooves.scenes import border_stage
from stagekit import perspective_camera

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "geometry"))
from surfaces import plane_mesh  # noqa: E402


def _render(path, method, spp=1, threads=0):
    out = render(RenderRequest(stage=path, outputs=[], resolution=(64, 64), method=method,
                               spp=spp, camera="/World/Cam", threads=threads))
    return out.image, out.stats


def test_the_border_is_handed_with_the_surface_on_its_left():
    from furrow.delegate.groove_borders import uv_border
    rows = uv_border(plane_mesh(n=3).uvs)
    assert rows.shape == (12, 4)
    a, b = rows[:, :2], rows[:, 2:]
    d = b - a
    inward = 0.5 - (a + b) / 2  # towards the square's centre
    assert np.all(d[:, 0] * inward[:, 1] - d[:, 1] * inward[:, 0] > 0)


# Relative RMSE per pixel against the geometry method at 256 spp (64x64),
# whole image and interior (bench_reference.interior_error: the outline
# left out), measured 2026-12-25: on main (faces over the unbounded UV
# plane, end walls at the border) and now. Seen from outside the near
# border, most of the whole-image error is the silhouette's: rays that
# pass below the plane's edge and meet the notches' walls, which the
# grooves method does not shade (docs/grooves.md, known limitations).
CASES = {
    # name: (stage arguments, (main whole, interior), (now whole, interior))
    "far border": (dict(near=False), (0.0580, 0.0048), (0.0048, 0.0048)),
    "near border": (dict(near=True), (0.0916, 0.0048), (0.0899, 0.0048)),
    "far border, light 8 degrees": (dict(near=False, light_deg=8.0), (0.1518, 0.0104),
                                    (0.0103, 0.0104)),
    "near border, light 8 degrees": (dict(near=True, light_deg=8.0), (0.1603, 0.0118),
                                     (0.1462, 0.0118)),
    "far border, crossing": (dict(near=False, crossing=True), (0.0568, 0.0051),
                             (0.0052, 0.0051)),
    "far border, wall behind": (dict(near=False, wall=True), (0.0341, 0.0353),
                                (0.0036, 0.0037)),
}


@pytest.mark.parametrize("name", list(CASES))
def test_grooves_running_off_the_border_match_the_triangles(tmp_path, name):
    kw, _, now = CASES[name]
    path = border_stage(tmp_path / "s.usda", **kw)
    g, s = _render(path, "grooves")
    r, _ = _render(path, "geometry", spp=256)
    assert np.all(np.isfinite(g))
    c = s["counters"]
    assert c["border_footprints"] > 0 and c["isolated_ends"] == 0 and c["off_surface_rays"] > 0
    whole, inner = errors(g, r)[0], interior_error(g, r)
    assert whole < now[0] * 1.1 + 0.001 and inner < now[1] * 1.1 + 0.001, (whole, inner)


def test_the_part_off_the_surface_sees_the_scene_behind(tmp_path):
    """Over the far border the notches and the footprints' part past the
    edge show the emissive wall behind (blue), as the triangles do: the
    off-surface share goes on to the scene, it is neither the ground nor
    black."""
    path = border_stage(tmp_path / "s.usda", near=False, wall=True)
    g, _ = _render(path, "grooves")
    r, _ = _render(path, "geometry", spp=256)
    blue = lambda im: im[..., 2] - im[..., 0]  # noqa: E731  (the wall's excess of blue)
    np.testing.assert_allclose(blue(g).sum(), blue(r).sum(), rtol=0.03)


def test_thread_counts_render_the_border_alike(tmp_path):
    path = border_stage(tmp_path / "s.usda", near=False, light_deg=8.0, crossing=True)
    one, _ = _render(path, "grooves", threads=1)
    two, _ = _render(path, "grooves", threads=2)
    np.testing.assert_array_equal(one, two)


def test_grooves_past_the_border_and_to_it_render_alike(tmp_path):
    """Clipped to the border, a groove drawn past it and one drawn edge to
    edge (an open end) are the same surface, as the triangles show it."""
    at, _ = _render(border_stage(tmp_path / "at.usda", near=False), "grooves")
    beyond, _ = _render(border_stage(tmp_path / "beyond.usda", near=False, v=(-0.1, 1.1)), "grooves")
    np.testing.assert_allclose(at, beyond, atol=1e-5)


def test_footprints_away_from_the_border_keep_their_path(tmp_path):
    """A view of the middle of the plane from above: no footprint reaches
    the border, none is sent to the polygon path for it."""
    path = border_stage(tmp_path / "s.usda", near=False)
    from pxr import Usd
    st = Usd.Stage.Open(path)
    st.RemovePrim("/World/Cam")
    perspective_camera(st, "/World/Cam", eye=(0.0, -0.2, 0.5), target=(0.0, 0.0, 0.0), aspect=1.0)
    st.Save()
    g, s = _render(path, "grooves")
    assert s["counters"]["border_footprints"] == 0
    assert s["counters"]["off_surface_rays"] == 0
    assert s["counters"]["footprints_with_grooves"] > 0
    assert np.all(np.isfinite(g))
