"""Property tests of the groove section kernel (cpp/src/grooves/section_kernel.h)
on extreme inputs: grazing and exactly vertical/along-the-groove directions,
vertical, zero-length and collinear facets, flat profiles, widths 1e-7 and
1e3, offsets of 1e4 with facets of 1e-3, deep narrow grooves.

Precision (what the assertions below establish):
- Without a light, with S inside the section, sum r_i = 1 to within
  ~(facets) * eps, independently of the magnitude of the coordinates and of
  the slope (visible ranges tile the base line with shared end points).
- Everything else that depends on absolute positions (light boundaries,
  partial-visibility parameters, the unified section's crossings) is exact to
  a few ulps of max|x| = max|b - w t|, i.e. r_i to ~eps max|x| / (s1 - s0).
  With b ~ 1e4 and S ~ 1e-3 that is ~1e-9 in r; coordinates relative to the
  footprint centre (PlacedProfile) keep max|x| of the order of the footprint
  and the projected depth.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings, strategies as st

kernel = pytest.importorskip("furrow._core").kernel

from kernel import brute_force as bf  # tests/ is on sys.path (tests/conftest.py)

EPS = np.finfo(float).eps
SETTINGS = settings(max_examples=200, deadline=None, derandomize=True, database=None,
                    suppress_health_check=[HealthCheck.too_slow])

GRAZING = [math.tan(math.radians(a)) for a in (89.0, 89.9, 89.99, 89.999)]
EXTREME_SLOPES = [0.0, -0.0, 1e-300, kernel.MAX_SLOPE, 1e300, math.inf] + GRAZING
slopes = st.one_of(
    st.floats(-20.0, 20.0, allow_nan=False),
    st.sampled_from(EXTREME_SLOPES).flatmap(lambda t: st.sampled_from([t, -t])),
)
moderate_slopes = st.one_of(st.floats(-20.0, 20.0), st.sampled_from(GRAZING + [0.0])
                            .flatmap(lambda t: st.sampled_from([t, -t])))


@st.composite
def inner_points(draw, depth, subnormal=True):
    """Heightfield points inside b in [-1, 1]: vertical walls (repeated b),
    zero-length facets (repeated points), collinear runs, peaks (w > 0)."""
    heights = st.floats(-1.0, 0.5, allow_subnormal=subnormal)
    n = draw(st.integers(0, 10))
    pts = []
    for _ in range(n):
        b = draw(st.floats(-1.0, 1.0))
        w = draw(heights) * depth
        pts.append([b, w])
    pts.sort(key=lambda p: p[0])
    out = []
    for p in pts:
        kind = draw(st.sampled_from(["plain", "plain", "wall", "repeat", "collinear"]))
        if kind == "wall":
            out += [p, [p[0], draw(heights) * depth]]
        elif kind == "repeat":
            out += [p, list(p)]
        elif kind == "collinear" and out:
            q = out[-1]
            out += [[0.5 * (q[0] + p[0]), 0.5 * (q[1] + p[1])], p]
        else:
            out.append(p)
    return out


@st.composite
def sections(draw, flat=None):
    """A unified-section-like polyline on [-2, 2] (ground at both ends),
    scaled and offset: (points, scale, offset)."""
    depth = draw(st.sampled_from([1e-3, 0.1, 1.0, 10.0, 1000.0]))  # 1000: deep and narrow
    if flat if flat is not None else draw(st.booleans()) and draw(st.booleans()):
        inner = []
    else:
        inner = draw(inner_points(depth))
    pts = np.array([[-2.0, 0.0], [-1.0, 0.0]] + inner + [[1.0, 0.0], [2.0, 0.0]])
    scale = draw(st.sampled_from([1.0, 1.0, 1e-7, 1e-3, 1e3]))
    return pts * scale, scale


def footprint(draw, lo, hi):
    f0 = draw(st.floats(0.0, 1.0))
    width = draw(st.sampled_from([1e-6, 1e-3, 0.1, 0.5, 1.0])) * (hi - lo)
    s0 = lo + f0 * (hi - lo - width)
    s1 = s0 + width
    assume(s1 > s0 and s0 >= lo and s1 <= hi)
    return s0, s1


def irradiance_weighted(points, rl, tls):
    """r_lit[k, i] times the cosine factor of facet i under light k (up to the
    constant l_w): its light-projected length over its length. The shadow
    boundary on a facet nearly parallel to a light is ill-conditioned in u
    (u = dx / light-projected length), but such a facet gets no light, so
    the product is what is accurate to ~eps max|x| / |S|."""
    d = np.diff(points, axis=0)
    length = np.hypot(d[:, 0], d[:, 1])
    out = np.zeros_like(rl)
    for k, t in enumerate(tls):
        t = 0.0 if math.isnan(t) else max(min(t, kernel.MAX_SLOPE), -kernel.MAX_SLOPE)
        dxl = np.clip(d[:, 0] - d[:, 1] * t, 0, None) / max(1.0, abs(t))
        with np.errstate(invalid="ignore", divide="ignore"):
            out[k] = np.where(length > 0, rl[k] * dxl / length, 0.0)
    return out


def max_x(points, ts):
    return max(np.abs(points[:, 0] - points[:, 1] * max(min(t, 1e12), -1e12)).max() for t in ts)


@SETTINGS
@given(sec=sections(), tv=slopes, tls=st.lists(slopes, max_size=3), data=st.data())
def test_ratios_finite_bounded_and_conserving(sec, tv, tls, data):
    points, _ = sec
    s0, s1 = footprint(data.draw, points[0, 0], points[-1, 0])
    r, rl = kernel.facet_ratios_slopes(points, tv, tls, s0, s1)
    assert np.all(np.isfinite(r)) and np.all(np.isfinite(rl))
    assert np.all(r >= 0) and np.all(rl >= 0)
    n = len(r)
    assert abs(r.sum() - 1.0) <= 4 * n * EPS + 1e-15  # S inside the section, no light
    assert np.all(rl <= r)                            # lit parts are parts of the visible ones
    assert np.all(rl.sum(axis=1) <= 1.0 + 1e-9)
    for t in [tv] + tls:
        iv = kernel.visible_intervals(points, t)
        assert np.all(np.isfinite(iv)) and np.all((iv >= 0) & (iv <= 1))


@SETTINGS
@given(sec=sections(), tv=slopes, tls=st.lists(slopes, max_size=2), data=st.data())
def test_mirror_symmetry(sec, tv, tls, data):
    """b -> -b (order reversed) with t -> -t and S -> -S mirrors the ratios."""
    points, _ = sec
    s0, s1 = footprint(data.draw, points[0, 0], points[-1, 0])
    m = points[::-1].copy()
    m[:, 0] = -m[:, 0]
    r, rl = kernel.facet_ratios_slopes(points, tv, tls, s0, s1)
    mr, mrl = kernel.facet_ratios_slopes(m, -tv, [-t for t in tls], -s1, -s0)
    np.testing.assert_array_equal(mr[::-1], r)  # masking alone: bit for bit
    tol = 16 * EPS * max_x(points, [tv] + tls) / (s1 - s0) + 1e-12
    np.testing.assert_allclose(mrl[:, ::-1], rl, atol=tol, rtol=0)


@SETTINGS
@given(sec=sections(), tv=moderate_slopes, tls=st.lists(moderate_slopes, max_size=2),
       data=st.data(), factor=st.sampled_from([1e-7, 1e3]))
def test_scale_invariance(sec, tv, tls, data, factor):
    """Widths 1e-7 and 1e3: the same shape gives the same ratios."""
    points, _ = sec
    s0, s1 = footprint(data.draw, points[0, 0], points[-1, 0])
    assume(s1 - s0 >= 1e-3 * (points[-1, 0] - points[0, 0]))
    r, rl = kernel.facet_ratios_slopes(points, tv, tls, s0, s1)
    sr, srl = kernel.facet_ratios_slopes(points * factor, tv, tls, s0 * factor, s1 * factor)
    tol = 64 * EPS * max_x(points, [tv] + tls) * (1 + abs(tv)) / (s1 - s0) + 1e-12
    np.testing.assert_allclose(sr, r, atol=tol, rtol=0)
    np.testing.assert_allclose(irradiance_weighted(points * factor, srl, tls),
                               irradiance_weighted(points, rl, tls), atol=tol, rtol=0)


@SETTINGS
@given(tv=moderate_slopes, tls=st.lists(moderate_slopes, max_size=2), data=st.data())
def test_offset_1e4_with_millimetre_facets(tv, tls, data):
    """b ~ 1e4 with facets ~ 1e-3: conservation stays exact, the rest carries
    the documented ~eps max|x| / |S| error."""
    inner = data.draw(inner_points(1.0))
    pts = np.array([[-2.0, 0.0], [-1.0, 0.0]] + inner + [[1.0, 0.0], [2.0, 0.0]]) * 1e-3
    s0, s1 = footprint(data.draw, pts[0, 0], pts[-1, 0])
    assume(s1 - s0 >= 1e-4)
    off = np.array([1e4, 0.0])
    r, rl = kernel.facet_ratios_slopes(pts, tv, tls, s0, s1)
    o, ol = kernel.facet_ratios_slopes(pts + off, tv, tls, s0 + 1e4, s1 + 1e4)
    assert np.all(np.isfinite(o)) and np.all(np.isfinite(ol))
    assert abs(o.sum() - 1.0) <= 4 * len(o) * EPS + 1e-15
    tol = 64 * EPS * max_x(pts + off, [tv] + tls) * (1 + abs(tv)) / (s1 - s0)
    np.testing.assert_allclose(o, r, atol=tol, rtol=0)
    np.testing.assert_allclose(irradiance_weighted(pts + off, ol, tls),
                               irradiance_weighted(pts, rl, tls), atol=tol, rtol=0)


@SETTINGS
@given(sec=sections(), data=st.data())
def test_zero_slope_is_plain_clipping(sec, data):
    """t = 0 (direction along the normal or along the groove): nothing is
    masked or shadowed, r_i = |[b_i, b_i+1] n S| / |S| (equation 3)."""
    points, _ = sec
    s0, s1 = footprint(data.draw, points[0, 0], points[-1, 0])
    r, rl = kernel.facet_ratios_slopes(points, 0.0, [0.0, -0.0], s0, s1)
    b = points[:, 0]
    expect = np.clip(np.minimum(b[1:], s1) - np.maximum(b[:-1], s0), 0, None) / (s1 - s0)
    np.testing.assert_allclose(r, expect, atol=4 * EPS, rtol=0)
    np.testing.assert_array_equal(rl[0], r)
    np.testing.assert_array_equal(kernel.visible_intervals(points, 0.0),
                                  np.tile([0.0, 1.0], (len(points) - 1, 1)))
    assert not kernel.can_occlude(points, 0.0)


@SETTINGS
@given(sec=sections(), t=slopes)
def test_can_occlude_is_exact(sec, t):
    points, _ = sec
    tc = 0.0 if math.isnan(t) else max(min(t, kernel.MAX_SLOPE), -kernel.MAX_SLOPE)
    x = points[:, 0] - points[:, 1] * tc
    occ = kernel.can_occlude(points, t)
    assert occ == bool(np.any(np.diff(x) < 0))
    iv = kernel.visible_intervals(points, t)
    full = (iv[:, 0] == 0) & (iv[:, 1] == 1)
    if not occ:  # monotone projection: visibleIntervals is the identity
        assert np.all(full)
    else:
        assert np.any(~full & (np.diff(x) != 0))


@SETTINGS
@given(ang=st.floats(0, 2 * math.pi), theta=st.sampled_from([0.0, 45.0, 89.9, 90.0]))
def test_directions_along_groove_and_normal(ang, theta):
    B = np.array([math.cos(ang), math.sin(ang)])
    st_, ct = math.sin(math.radians(theta)), math.cos(math.radians(theta))
    along = np.array([-B[1] * st_, B[0] * st_, ct])  # in the groove direction
    t = kernel.projection_slope(B, along)
    assert math.isfinite(t) and abs(t) <= 1e-15 * (1 + st_ / max(ct, 1e-300))
    assert kernel.projection_slope(B, np.array([0.0, 0.0, 1.0])) == 0.0
    across = np.array([B[0] * st_, B[1] * st_, ct])
    ta = kernel.projection_slope(B, across)
    assert math.isfinite(ta) and 0 <= ta <= kernel.MAX_SLOPE


@st.composite
def placed_profiles(draw):
    scale = draw(st.sampled_from([1.0, 1e-7, 1e3]))
    count = draw(st.integers(0, 5))
    profs, flags = [], []
    for _ in range(count):
        depth = draw(st.sampled_from([0.01, 1.0, 1000.0]))
        # No subnormal heights here: the heightfield rule is discontinuous at
        # h = 0 under a peak, and a groove only 5e-324 deep is negative or
        # zero depending on how its interpolation rounds (kernel vs numpy).
        inner = draw(inner_points(depth, subnormal=False))
        p = np.array([[-1.0, 0.0]] + inner + [[1.0, 0.0]])
        width = draw(st.floats(0.05, 1.0))
        p[:, 0] *= width
        if draw(st.booleans()):
            p = p[::-1].copy()
            p[:, 0] = -p[:, 0]
            flags.append(True)
        else:
            flags.append(False)
        p[:, 0] += draw(st.floats(-2.0, 2.0))
        profs.append(p * scale)
    return profs, flags, scale


@SETTINGS
@given(pp=placed_profiles())
def test_unify_properties(pp):
    profs, flags, scale = pp
    lo, hi = -3.0 * scale, 3.0 * scale
    points, sources = kernel.unify_section(profs, flags, lo, hi)
    assert np.all(np.isfinite(points))
    b = points[:, 0]
    assert np.all(np.diff(b) >= 0)
    assert points[0].tolist() == [lo, 0.0] and points[-1].tolist() == [hi, 0.0]
    assert len(sources) == len(points) - 1
    assert np.all(np.any(np.diff(points, axis=0) != 0, axis=1))  # no repeated points
    for g, f in sources:
        assert (g == -1 and f == -1) or (0 <= g < len(profs) and 0 <= f <= len(profs[g]) - 2)
    # H against the brute-force heightfield away from vertices and jumps.
    grid = np.linspace(lo, hi, 2001)[1:-1]
    special = np.concatenate([b] + [p[:, 0] for p in profs])
    grid = grid[np.min(np.abs(grid[:, None] - special[None, :]), axis=1) > 1e-6 * scale]
    H, who, hs = bf.heightfield(profs, grid)
    seg = np.searchsorted(b, grid, side="right") - 1
    p0, p1 = points[seg], points[seg + 1]
    got = p0[:, 1] + (grid - p0[:, 0]) / (p1[:, 0] - p0[:, 0]) * (p1[:, 1] - p0[:, 1])
    hscale = max(scale, np.abs(points[:, 1]).max())
    np.testing.assert_allclose(got, H, atol=1e-9 * hscale, rtol=0)
    assert np.all((sources[seg, 0] == -1) == (who == -1))
    # Ratios on the unified section stay conserving.
    for t in (-GRAZING[1], -0.7, 0.0, 0.7, GRAZING[1]):
        r, _ = kernel.facet_ratios_slopes(points, t, [], lo, hi)
        assert np.all(np.isfinite(r)) and abs(r.sum() - 1) <= 4 * len(r) * EPS + 1e-15
