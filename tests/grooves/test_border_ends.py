"""Path ends on the base mesh's UV border are no ends (groove_borders.py,
docs/grooves.md "Ends on the surface's border"): a groove drawn from edge
to edge renders as one that runs on past the edges, in both methods, and
calls for no end work (section 5 only where the surface's UV border clips
its footprints: test_uv_border.py)."""
import os
import sys

import numpy as np

from furrow import patterns
from furrow.bench import errors
from furrow.delegate.groove_borders import border_edges, open_path_ends
from furrow.render import RenderRequest, render
from grooves.scenes import border_stage

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "geometry"))
from surfaces import grooves, plane_mesh  # noqa: E402

V = patterns.v_profile(0.02, 0.01)


def _flags(paths, n=1, uv_size=(1, 1), **kw):
    return open_path_ends(grooves(paths, [V], **kw), plane_mesh(n=n, uv_size=uv_size).uvs).tolist()


def test_border_edges_of_a_grid_are_its_outline():
    a, b, n = border_edges(plane_mesh(n=3).uvs)
    assert len(a) == 12  # 3 edges a side; the 12 inner edges are shared
    mid = (a + b) / 2 - 0.5
    assert np.all(np.einsum("ij,ij->i", n, mid) > 0)  # normals point out of the square


def test_ends_on_the_border_at_right_angles_are_open():
    assert _flags([[(0.5, 0.0), (0.5, 1.0)]]) == [3]
    assert _flags([[(0.5, 0.0), (0.5, 1.0)]], n=4) == [3]  # across several border edges
    assert _flags([[(0.5, 0.1), (0.5, 1.0)]]) == [2]        # the start is inside
    assert _flags([[(0.0, 0.5), (1.0, 0.5)]]) == [3]
    assert _flags([[(0.5, 0.0), (0.5, 0.5), (0.9, 0.5)]]) == [1]  # a polyline ends inside
    # Duplicate vertices at either end, several paths, one of no length.
    assert _flags([[(0.5, 0.0), (0.5, 0.0), (0.5, 0.4)], [(0.2, 0.3), (0.2, 0.3)],
                   [(0.7, 0.3), (0.7, 1.0), (0.7, 1.0), (0.7, 1.0)],
                   [(0.3, 0.3), (0.3, 0.6), (0.3, 1.0)]]) == [1, 0, 2, 2]


def test_ends_that_would_put_end_facets_on_the_surface_are_kept():
    assert _flags([[(0.4, 0.0), (0.6, 1.0)]]) == [0]          # oblique: the cap reaches in
    assert _flags([[(0.005, 0.0), (0.005, 1.0)]]) == [0]      # the border turns within w
    assert _flags([[(0.5, 0.0), (0.5, 1.0)]], periodic=True) == [0]
    assert _flags([[(0.5, 0.0), (0.5, 1.0)]], repeat=True) == [0]  # the pattern tiles
    assert _flags([[(0.5, 0.0), (0.5, 1.0)]], uv_size=(1, 2)) == [1]  # v = 1 is inside


def test_an_array_is_open_where_every_copy_is():
    def flags(count, pitch):
        data = grooves([[(0.9, 0.0), (0.9, 1.0)]], [V])
        data.array_templates = np.array([0], np.int32)
        data.array_counts = np.array([count], np.int32)
        data.array_directions = np.array([(-1.0, 0.0)])
        data.array_pitches = np.array([pitch])
        data.array_phases = np.array([0.0])
        data.copy_scales = np.ones(count)
        data.copy_profiles = np.zeros(count, np.int32)
        return open_path_ends(data, plane_mesh().uvs).tolist()
    assert flags(80, 0.01) == [3]   # copies from u = 0.9 to 0.11
    assert flags(100, 0.01) == [0]  # the last copies leave the square


def _stage(path, v0, v1, crossing):
    """Three V grooves along v seen from a low camera at the far border
    (v = 1), and optionally one across them near it."""
    return border_stage(path, near=False, crossing=crossing, v=(v0, v1))


def _render(path, method, spp=1):
    out = render(RenderRequest(stage=path, outputs=[], resolution=(64, 64), method=method,
                               spp=spp, camera="/World/Cam"))
    return out.image, out.stats


def test_edge_to_edge_grooves_render_as_grooves_running_off_the_surface(tmp_path):
    at = _stage(tmp_path / "at.usda", 0.0, 1.0, crossing=False)
    beyond = _stage(tmp_path / "beyond.usda", -0.1, 1.1, crossing=False)
    (g_at, s_at), (g_beyond, _) = _render(at, "grooves"), _render(beyond, "grooves")
    np.testing.assert_array_equal(g_at, g_beyond)
    # Section 5 only for the border (its footprints clipped to it), none for an end.
    assert s_at["counters"]["section5_footprints"] == s_at["counters"]["border_footprints"]
    assert s_at["counters"]["isolated_ends"] == 0
    ends = s_at["effects"]["ends"]
    assert not ends["enabled"] and "border" in ends["reason"]
    # The geometry method's triangles are the same surface both ways.
    r_at, _ = _render(at, "geometry", spp=16)
    r_beyond, _ = _render(beyond, "geometry", spp=16)
    np.testing.assert_array_equal(r_at, r_beyond)


def test_a_crossing_at_the_border_runs_the_grooves_off_it(tmp_path):
    """Section 5 (the crossing) with the grooves' ends on the border: the
    strips run on past it (no end facets), nearer the triangles than the
    end walls at the border were: 5.67% before, 4.23% now (this view,
    against 64 spp)."""
    at = _stage(tmp_path / "at.usda", 0.0, 1.0, crossing=True)
    g, s = _render(at, "grooves")
    r, _ = _render(at, "geometry", spp=64)
    assert s["counters"]["section5_footprints"] > 0 and s["counters"]["isolated_ends"] == 0
    assert np.all(np.isfinite(g))
    assert errors(g, r)[0] < 0.045
