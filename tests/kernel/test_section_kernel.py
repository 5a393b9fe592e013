"""The per-footprint groove kernel (cpp/src/grooves/section_kernel.h) against
independent dense-sampling references (brute_force.py): unified cross-section
(paper 4.2 + the heightfield rule), masking and shadowing (4.3, eq. 4),
footprint clipping (eq. 3) and the ratios r_i (4.4).
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from kernel import brute_force as bf
from kernel import profiles as pf

kernel = pytest.importorskip("furrow._core").kernel

TOL = 1e-4          # |r_kernel - r_brute| per facet (200,000 samples)
N_SAMPLES = 200_000
MAX_SEEN = {"ratio": 0.0}  # largest difference seen, reported by the last test


def _unify(placed, flags, margin=1.0):
    lo = min(q[0, 0] for q in placed) - margin
    hi = max(q[-1, 0] for q in placed) + margin
    return kernel.unify_section(placed, flags, lo, hi)


def _random_case(rng):
    """A unified section, a view direction, lights, B and a footprint."""
    count = int(rng.integers(1, 6))
    placed, _, flags = pf.placed_row(rng, count, gap=(0.0, 0.8), overlap=rng.random() < 0.3)
    points, _ = _unify(placed, flags, margin=float(rng.uniform(0.05, 2.0)))
    ang = rng.uniform(0, 2 * math.pi)
    B = np.array([math.cos(ang), math.sin(ang)])
    # Polar angles: mostly moderate, some steep (near the normal) and grazing.
    def theta():
        u = rng.random()
        if u < 0.15:
            return float(rng.uniform(85.0, 89.0))
        if u < 0.25:
            return float(rng.uniform(0.0, 3.0))
        return float(rng.uniform(0.0, 80.0))
    view = pf.direction(theta(), rng.uniform(0, 360))
    lights = np.array([pf.direction(theta(), rng.uniform(0, 360))
                       for _ in range(int(rng.integers(0, 4)))]).reshape(-1, 3)
    # Footprint: from much smaller than a facet to the whole section.
    b0, b1 = points[0, 0], points[-1, 0]
    half = (b1 - b0) / 2 * 10 ** rng.uniform(-5, 0)
    c = rng.uniform(b0 + half, b1 - half)
    return points, view, B, lights, c - half, c + half


def _compare(points, view, B, lights, s0, s1):
    r_view, r_lit = kernel.facet_ratios(points, view, B, lights, s0, s1)
    v = bf.plane_direction(B, view)
    ls = [bf.plane_direction(B, l) for l in lights]
    b_view, b_lit = bf.facet_ratios(points, v, ls, s0, s1, n=N_SAMPLES)
    assert np.all(np.isfinite(r_view)) and np.all(np.isfinite(r_lit))
    err = np.abs(r_view - b_view).max(initial=0.0)
    if len(ls):
        err = max(err, np.abs(r_lit - b_lit).max())
    MAX_SEEN["ratio"] = max(MAX_SEEN["ratio"], err)
    np.testing.assert_allclose(r_view, b_view, atol=TOL, rtol=0)
    np.testing.assert_allclose(r_lit, b_lit.reshape(r_lit.shape), atol=TOL, rtol=0)
    return r_view, r_lit


@pytest.mark.parametrize("seed", range(40))
def test_ratios_match_brute_force(seed):
    rng = np.random.default_rng(1000 + seed)
    points, view, B, lights, s0, s1 = _random_case(rng)
    r_view, r_lit = _compare(points, view, B, lights, s0, s1)
    assert r_view.sum() == pytest.approx(1.0, abs=1e-12)  # S inside the section
    assert np.all(r_lit <= r_view + 1e-15)


@pytest.mark.parametrize("theta", [89.0, 89.5, 60.0, 30.0, 5.0])
@pytest.mark.parametrize("kind", ["rect", "stepped", "ridge", "random"])
def test_walls_ridges_and_angles(theta, kind):
    rng = np.random.default_rng([int(theta * 10), len(kind)])
    gen = {"rect": pf.rect_groove, "stepped": pf.stepped_groove, "ridge": pf.ridge_groove,
           "random": pf.random_polyline}[kind]
    placed = []
    x = -2.0
    for _ in range(3):
        q = gen(rng, 1.0, float(rng.uniform(0.3, 2.0)))
        q[:, 0] += x - q[0, 0]
        x = q[-1, 0] + 0.3
        placed.append(q)
    points, _ = kernel.unify_section(placed, [], -3.0, 3.0)
    for phi in (0.0, 180.0):  # viewer on the +b and on the -b side
        view = pf.direction(theta, phi)
        lights = np.array([pf.direction(70.0, 180.0 - phi), pf.direction(40.0, phi)])
        _compare(points, view, np.array([1.0, 0.0]), lights, -2.5, 2.0)


def test_footprint_much_smaller_than_a_facet():
    rng = np.random.default_rng(7)
    for _ in range(5):
        p = pf.u_groove(rng, 1.0, 0.7, n=9)
        points, _ = kernel.unify_section([p], [], -1.0, 1.0)
        c = rng.uniform(-0.45, 0.45)
        h = 10 ** rng.uniform(-7, -5)
        view = pf.direction(rng.uniform(0, 70), rng.uniform(0, 360))
        light = pf.direction(rng.uniform(0, 70), rng.uniform(0, 360))[None]
        _compare(points, view, np.array([0.0, 1.0]), light, c - h, c + h)


def test_paper_figure_6_like_masking():
    """Partially masked, completely masked and self-masked facets at once."""
    points = np.array([[-3, 0], [-2, 0], [-1.5, 0.4], [-1.2, -1.0], [-0.9, -0.4], [-0.6, -2.0],
                       [0.0, -0.2], [0.5, -1.5], [1.0, 0.0], [3, 0]], float)
    for t in (-1.2, -0.4, 0.4, 1.2):
        view = np.array([t, 0.0, 1.0]) / math.hypot(t, 1.0)
        _compare(points, view, np.array([1.0, 0.0]), np.empty((0, 3)), -2.5, 2.5)
    iv = kernel.visible_intervals(points, -1.2)
    assert iv[3, 0] >= iv[3, 1]  # (-1.2,-1.0) -> (-0.9,-0.4) hidden behind the peak


def test_vertical_wall_exact():
    """A rectangular groove: the wall facing the viewer projects to depth * |t|."""
    points = np.array([[-2, 0], [-1, 0], [-1, -1], [1, -1], [1, 0], [2, 0]], float)
    t = 0.5
    r, _ = kernel.facet_ratios_slopes(points, t, [], -2.0, 2.0)
    # t > 0: viewer on +b; the left wall (going down) faces +b and is visible.
    assert r[1] == pytest.approx(1.0 * t / 4.0, abs=1e-15)
    assert r[3] == 0.0  # right wall faces away
    assert r[2] == pytest.approx((2.0 - t) / 4.0, abs=1e-15)  # floor partly hidden
    assert r.sum() == pytest.approx(1.0, abs=1e-15)
    r0, _ = kernel.facet_ratios_slopes(points, 0.0, [], -2.0, 2.0)
    assert r0[1] == 0.0 and r0[3] == 0.0 and r0.sum() == pytest.approx(1.0, abs=1e-15)


def test_shadowing_interval():
    """V groove, light from the -b side: the shadow edge on the right facet is
    where the light ray grazing the left rim meets it."""
    points = np.array([[-2, 0], [-1, 0], [0, -1], [1, 0], [2, 0]], float)
    tl = -0.5
    iv = kernel.visible_intervals(points, tl)
    assert tuple(iv[1]) == (0.0, 1.0)  # the left facet faces the light
    # Right facet (u, u - 1), u in [0, 1]: x = u - (u - 1) tl; the rim (-1, 0)
    # projects to x = -1, so the lit part starts at u = (-1 - tl) / (1 - tl)
    # when that is > 0, else the whole facet is lit.
    u = max(0.0, (-1 - tl) / (1 - tl))
    assert iv[2, 0] == pytest.approx(u, abs=1e-15) and iv[2, 1] == 1.0
    tl = -2.0
    iv = kernel.visible_intervals(points, tl)
    assert iv[2, 0] == pytest.approx((-1 - tl) / (1 - tl), abs=1e-15) and iv[2, 1] == 1.0
    _compare(points, np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0]),
             np.array([[tl, 0.0, 1.0]]) / math.hypot(tl, 1), -2.0, 2.0)


def test_projection_slope():
    B = np.array([0.6, 0.8])
    d = np.array([0.3, 0.4, math.sqrt(0.75)])
    assert kernel.projection_slope(B, d) == pytest.approx((0.18 + 0.32) / math.sqrt(0.75))
    assert kernel.projection_slope(B, np.array([0.8, -0.6, 0.0])) == 0.0  # along the groove
    assert kernel.projection_slope(B, np.array([0.0, 0.0, 1.0])) == 0.0   # along the normal
    assert kernel.projection_slope(B, np.array([0.6, 0.8, 0.0])) == kernel.MAX_SLOPE
    assert kernel.projection_slope(B, np.array([-0.6, -0.8, 1e-300])) == -kernel.MAX_SLOPE
    assert kernel.projection_slope(B, np.array([np.nan, 0.0, 1.0])) == 0.0


@pytest.mark.parametrize("seed", range(20))
def test_can_occlude(seed):
    rng = np.random.default_rng(seed)
    p = pf.random_polyline(rng, 2.0, 1.0)
    for t in (-3.0, -0.3, 0.0, 0.3, 3.0):
        x = p[:, 0] - p[:, 1] * t
        expect = bool(np.any(np.diff(x) < 0))
        assert kernel.can_occlude(p, t) == expect
        iv = kernel.visible_intervals(p, t)
        if not expect:  # identity
            assert np.all((iv[:, 0] == 0) & (iv[:, 1] == 1))


# ---------------------------------------------------------------- unifySection


def _check_unified(placed, originals, flags, points, sources, n_grid=20_001):
    b = points[:, 0]
    assert np.all(np.isfinite(points)) and np.all(np.diff(b) >= 0)
    assert points[0, 1] == 0.0 and points[-1, 1] == 0.0
    assert sources.shape == (len(points) - 1, 2)
    # Grid avoiding jumps (equal consecutive b) and input vertices.
    grid = np.linspace(b[0], b[-1], n_grid)[1:-1]
    special = np.concatenate([b] + [q[:, 0] for q in placed])
    span = b[-1] - b[0]
    dist = np.min(np.abs(grid[:, None] - special[None, :]), axis=1)
    grid = grid[dist > 1e-7 * span]
    H, who, hs = bf.heightfield(placed, grid)
    # The output polyline at the grid points (no jump at any grid point).
    seg = np.searchsorted(b, grid, side="right") - 1
    p0, p1 = points[seg], points[seg + 1]
    got = p0[:, 1] + (grid - p0[:, 0]) / (p1[:, 0] - p0[:, 0]) * (p1[:, 1] - p0[:, 1])
    scale = max(1.0, np.abs(points[:, 1]).max())
    np.testing.assert_allclose(got, H, atol=1e-9 * scale, rtol=0)
    # Sources: ground exactly outside the profiles; otherwise a groove that
    # realises H there and the original-profile facet containing b.
    src = sources[seg]
    assert np.all((src[:, 0] == -1) == (who == -1))
    k = np.nonzero(who >= 0)[0]
    g, f = src[k, 0], src[k, 1]
    assert np.all(np.abs(hs[g, k] - H[k]) <= 1e-9 * scale)
    for gi in np.unique(g):
        sel = g == gi
        q, o = placed[gi], originals[gi]
        ff = f[sel]
        kk = len(q) - 2 - ff if flags[gi] else ff  # placed facet of original facet f
        assert np.all((q[kk, 0] <= grid[k[sel]]) & (grid[k[sel]] <= q[kk + 1, 0]))
        # the placed facet is original facet f (mirrored: reversed end points)
        a, c = (q[kk + 1], q[kk]) if flags[gi] else (q[kk], q[kk + 1])
        np.testing.assert_array_equal(a[:, 1], o[ff, 1])
        np.testing.assert_array_equal(c[:, 1], o[ff + 1, 1])


@pytest.mark.parametrize("seed", range(30))
def test_unify_overlapping_matches_heightfield(seed):
    rng = np.random.default_rng(500 + seed)
    placed, originals, flags = pf.placed_row(rng, int(rng.integers(2, 6)), overlap=True)
    # Some extra overlaps at random places (3 or more grooves at one b).
    for _ in range(int(rng.integers(0, 3))):
        p = pf.random_profile(rng)
        m = bool(rng.random() < 0.5)
        q = pf.mirror(p) if m else p.copy()
        q[:, 0] += rng.uniform(placed[0][0, 0], placed[-1][-1, 0]) - q[0, 0]
        placed.append(q)
        originals.append(p)
        flags.append(m)
    order = rng.permutation(len(placed))  # the kernel must not rely on the input order
    placed = [placed[i] for i in order]
    originals = [originals[i] for i in order]
    flags = [flags[i] for i in order]
    points, sources = _unify(placed, flags)
    _check_unified(placed, originals, flags, points, sources)


@pytest.mark.parametrize("seed", range(10))
def test_unify_disjoint_is_concatenation(seed):
    rng = np.random.default_rng(900 + seed)
    placed, originals, flags = pf.placed_row(rng, 4, gap=(0.0, 0.5))
    points, sources = _unify(placed, flags, margin=0.5)
    _check_unified(placed, originals, flags, points, sources)
    # Fast path: every input point appears unchanged, in order.
    for g, q in enumerate(placed):
        qq = q[np.r_[True, np.any(np.diff(q, axis=0) != 0, axis=1)]]  # drop repeated points
        i = np.nonzero((points[:, 0] == qq[0, 0]) & (points[:, 1] == qq[0, 1]))[0][-1]
        np.testing.assert_array_equal(points[i:i + len(qq)], qq)
        f = np.arange(len(q) - 1)
        f = f[np.any(np.diff(q, axis=0) != 0, axis=1)]
        expect = (len(q) - 2 - f) if flags[g] else f
        np.testing.assert_array_equal(sources[i:i + len(qq) - 1, 0], g)
        np.testing.assert_array_equal(sources[i:i + len(qq) - 1, 1], expect)


def test_unify_groove_cuts_peak():
    """A groove crossing a protrusion: H jumps at the groove's zero crossing
    (heightfield rule) and the cut wall belongs to the peak."""
    peak = np.array([[-1.0, 0.0], [0.0, 1.0], [1.0, 0.0]])
    groove = np.array([[-0.5, 0.0], [0.0, -1.0], [0.5, 0.0]])
    points, sources = kernel.unify_section([peak, groove], [], -2.0, 2.0)
    expect = np.array([[-2, 0], [-1, 0], [-0.5, 0.5], [-0.5, 0], [0, -1], [0.5, 0],
                       [0.5, 0.5], [1, 0], [2, 0]], float)
    np.testing.assert_allclose(points, expect, atol=1e-15)
    np.testing.assert_array_equal(sources, [[-1, -1], [0, 0], [0, 0], [1, 0], [1, 1], [0, 1],
                                            [0, 1], [-1, -1]])


def test_unify_walls_take_profile_source():
    rect = np.array([[-1.0, 0.0], [-1.0, -1.0], [1.0, -1.0], [1.0, 0.0]])
    v = np.array([[0.5, 0.0], [1.75, -2.0], [3.0, 0.0]])
    points, sources = kernel.unify_section([rect, v], [False, False], -2.0, 4.0)
    i = np.nonzero((points[:-1, 0] == 1.0) & (points[1:, 0] == 1.0))[0]
    assert len(i) == 1
    assert tuple(sources[i[0]]) == (0, 2)  # part of the rectangle's right wall
    j = np.nonzero((points[:-1, 0] == -1.0) & (points[1:, 0] == -1.0))[0]
    assert tuple(sources[j[0]]) == (0, 0)
    _check_unified([rect, v], [rect, v], [False, False], points, sources)


def test_unify_extends_and_degenerate():
    p = np.array([[-1.0, 0.0], [-1.0, 0.0], [0.0, -1.0], [0.0, -1.0], [1.0, 0.0]])
    points, sources = kernel.unify_section([p], [], 0.0, 0.5)  # range too small: extended
    np.testing.assert_array_equal(points, [[-1, 0], [0, -1], [1, 0]])
    np.testing.assert_array_equal(sources, [[0, 1], [0, 3]])
    points, sources = kernel.unify_section([], [], -1.0, 1.0)
    np.testing.assert_array_equal(points, [[-1, 0], [1, 0]])
    np.testing.assert_array_equal(sources, [[-1, -1]])
    # Touching profiles are concatenated without a ground facet between.
    a = np.array([[-1.0, 0.0], [-0.5, -1.0], [0.0, 0.0]])
    b = np.array([[0.0, 0.0], [0.5, -1.0], [1.0, 0.0]])
    points, sources = kernel.unify_section([b, a], [], -2.0, 2.0)
    np.testing.assert_array_equal(points, [[-2, 0], [-1, 0], [-0.5, -1], [0, 0], [0.5, -1],
                                           [1, 0], [2, 0]])
    np.testing.assert_array_equal(sources[:, 0], [-1, 1, 1, 0, 0, -1])


@pytest.mark.parametrize("seed", range(10))
def test_unified_overlaps_then_ratios(seed):
    """End to end: overlapping grooves unified, then ratios vs brute force."""
    rng = np.random.default_rng(3000 + seed)
    placed, _, flags = pf.placed_row(rng, 3, overlap=True)
    points, _ = _unify(placed, flags)
    view = pf.direction(rng.uniform(0, 85), rng.uniform(0, 360))
    lights = np.array([pf.direction(rng.uniform(0, 85), rng.uniform(0, 360))])
    b0, b1 = points[0, 0], points[-1, 0]
    _compare(points, view, np.array([1.0, 0.0]), lights, b0 + 0.1, b1 - 0.1)


def test_zz_report_max_difference():
    print(f"\nmax |r_kernel - r_brute| = {MAX_SEEN['ratio']:.3e}")
    assert MAX_SEEN["ratio"] <= TOL
