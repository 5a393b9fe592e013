"""Bezier paths become polylines within the chordal tolerance (the geometry
method's one approximation), with the grooves method's scale interpolation."""
import numpy as np
import pytest

from furrow import _core, patterns
from furrow.geometry import groove_arrays
from surfaces import grooves


def bezier_polyline(control, scales, tol):
    return _core.geometry_bezier_polyline(np.asarray(control, float), np.asarray(scales, float),
                                          tol)


def straight_pieces(gdata, tol):
    return _core.geometry_straight_pieces(*groove_arrays(gdata), tol)


def bernstein(s, t):
    u = 1.0 - t
    return s[0] * u ** 3 + s[1] * 3 * u * u * t + s[2] * 3 * u * t * t + s[3] * t ** 3


def _curve(c, t):
    u = 1 - t
    return (c[0] * (u ** 3)[:, None] + c[1] * (3 * u * u * t)[:, None]
            + c[2] * (3 * u * t * t)[:, None] + c[3] * (t ** 3)[:, None])


def _distance_to_polyline(p, poly):
    a, b = poly[:-1], poly[1:]
    d = b - a
    t = np.clip(np.einsum("mij,ij->mi", p[:, None, :] - a, d) / np.einsum("ij,ij->i", d, d), 0, 1)
    q = a + t[..., None] * d
    return np.linalg.norm(p[:, None, :] - q, axis=2).min(axis=1)


@pytest.mark.parametrize("tol", [1e-2, 1e-3, 1e-4])
def test_polyline_within_tolerance(tol):
    c = np.array([[0.0, 0.0], [0.3, 0.9], [0.8, -0.6], [1.0, 0.4]])
    pts, sc = bezier_polyline(c, [1.0, 2.0, 0.5, 1.0], tol)
    dense = _curve(c, np.linspace(0, 1, 4001))
    assert _distance_to_polyline(dense, pts).max() <= tol
    assert np.allclose(pts[[0, -1]], c[[0, 3]])
    assert sc[0] == 1.0 and sc[-1] == 1.0
    # the scales are the Bernstein interpolation at each point's parameter
    t = np.linspace(0, 1, 4001)
    dense_s = bernstein([1.0, 2.0, 0.5, 1.0], t)
    nearest = np.linalg.norm(dense[:, None, :] - pts[None, :, :], axis=2).argmin(axis=0)
    assert np.abs(dense_s[nearest] - sc).max() < 2e-3


def test_tighter_tolerance_more_pieces_and_periodic_closing():
    circles = patterns.circles(2, 0.2, 0.3)
    g = grooves(circles.paths, [patterns.v_profile(0.01, 0.005)], cubic=True, periodic=True)
    coarse, fine = straight_pieces(g, 1e-2), straight_pieces(g, 1e-4)
    assert len(fine["p0"]) > 4 * len(coarse["p0"])
    for pieces in (coarse, fine):  # each closed loop ends where it starts
        for path in (0, 1):
            mine = pieces["path"] == path
            assert np.allclose(pieces["p1"][mine][-1], pieces["p0"][mine][0])
            assert np.allclose(pieces["p1"][mine][:-1], pieces["p0"][mine][1:])


def test_bezier_circle_geometry_follows_the_curve_within_the_tolerance():
    from furrow.geometry import build_groove_geometry
    from surfaces import plane_mesh, ray_heights, to_uvh
    r, tol = 0.3, 1e-3
    profile = patterns.v_profile(0.04, 0.01)  # slope 0.5
    g = grooves(patterns.circles(1, r, r).paths, [profile], cubic=True, periodic=True)
    mesh = plane_mesh()
    geo = build_groove_geometry(mesh, g, tol)
    assert geo.info["wall_triangles"] == 0, "mitred joints leave no notches"
    rng = np.random.default_rng(3)
    ang = rng.uniform(0, 2 * np.pi, 3000)
    rad = r + rng.uniform(-0.03, 0.03, 3000)
    pts = 0.5 + rad[:, None] * np.stack([np.cos(ang), np.sin(ang)], -1)
    h, count, _ = ray_heights(to_uvh(mesh, geo), pts)
    assert (count <= 1).all() and not np.isnan(h).any()
    b = r - rad  # counter-clockwise: B points to the centre
    exact = np.interp(b, profile[:, 0], profile[:, 1])
    bezier_error = 2.7e-4 * r  # the 4-arc Bezier's distance from the circle
    assert np.abs(h - exact).max() <= 0.5 * (tol + bezier_error) + 1e-6
