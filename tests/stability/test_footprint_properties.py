"""Property tests of the per-footprint kernel through the bindings
(`furrow._core.evaluate_footprint`, cpp/src/grooves/footprint_kernel.cpp):
random small groove surfaces, degenerate data included, under random
footprints and directions, grazing and exact ones included.

Checked on every footprint (tests/stability/kit.py `check_footprint`):
finite outputs, r_view, r_lit >= 0, sum r_view <= 1 + 1e-6, lit parts
inside visible parts, unit upward normals; where one group of parallel
grooves is seen, sum r_view = 1 (the ratios tile the footprint segment).
Then continuity in the view and light directions, and the invariances:
rotating the UV layout together with the directions, translating UV, and
mirroring a symmetric profile.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings, strategies as st

from stability import kit

SETTINGS = settings(max_examples=kit.examples(150), deadline=None,
                    derandomize=kit.derandomize(), database=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
FEW = settings(SETTINGS, max_examples=kit.examples(60))

WIDTHS = [1e-7, 1e-3, 0.02, 0.3, 1e3]
ANGLES = [0.0, 30.0, 60.0, 89.9, 89.99, 89.999, 90.0]


@st.composite
def profiles(draw, width=None, symmetric=False):
    """Heightfield profiles (b non-decreasing, ends on the ground) with vertical
    walls, zero-length facets, collinear points, flat parts and peaks, deep and
    narrow ones included."""
    width = width if width is not None else draw(st.sampled_from(WIDTHS))
    depth = width * draw(st.sampled_from([0.0, 0.1, 0.5, 2.0, 1000.0]))
    n = draw(st.integers(0, 6))
    b = sorted(draw(st.lists(st.floats(-0.5, 0.0 if symmetric else 0.5), min_size=n, max_size=n)))
    pts = [(-0.5, 0.0)]
    for x in b:
        kind = draw(st.sampled_from(["plain", "plain", "wall", "repeat", "collinear", "peak"]))
        w = draw(st.floats(-1.0, 0.0))
        if kind == "peak":
            w = draw(st.floats(0.0, 0.3))
        if kind == "wall":
            pts += [(x, w), (x, draw(st.floats(-1.0, 0.2)))]
        elif kind == "repeat":
            pts += [(x, w), (x, w)]
        elif kind == "collinear":
            q = pts[-1]
            pts += [(0.5 * (q[0] + x), 0.5 * (q[1] + w)), (x, w)]
        else:
            pts.append((x, w))
    if symmetric:
        pts = pts + [(-x, w) for x, w in reversed(pts)]
    else:
        pts.append((0.5, 0.0))
    p = np.array(pts) * [width, depth]
    p[0, 1] = p[-1, 1] = 0.0
    return p


@st.composite
def surfaces(draw, offset=None):
    """1-4 paths near the unit square (straight, polylines with duplicate
    vertices and zero-length segments, or cubic Beziers), one or two
    profiles, scales including 0 and varying ones."""
    width = draw(st.sampled_from(WIDTHS[:4]))
    profs = [draw(profiles(width=width)) for _ in range(draw(st.integers(1, 2)))]
    cubic = draw(st.booleans()) and draw(st.booleans())
    npaths = draw(st.integers(1, 4))
    off = np.array(offset if offset is not None else
                   draw(st.sampled_from([(0.0, 0.0), (0.0, 0.0), (1e4, -1e4), (1e6, 3e5)])))
    angle = draw(st.sampled_from([0.0, 90.0, 37.0, 180.0]))
    paths, scales = [], []
    for k in range(npaths):
        a = math.radians(angle + draw(st.sampled_from([0.0, 0.0, 180.0, 1e-7, 20.0])))
        T = np.array([math.cos(a), math.sin(a)])
        B = np.array([-T[1], T[0]])
        c = np.array([0.5, 0.5]) + B * draw(st.floats(-2.0, 2.0)) * width
        if cubic:
            bend = draw(st.floats(-0.3, 0.3))
            ctrl = [c - T, c - T / 3 + B * bend, c + T / 3 - B * bend, c + T]
            if draw(st.booleans()):
                ctrl[1] = ctrl[0]  # a degenerate control polygon
            path = np.array(ctrl)
        else:
            m = draw(st.integers(2, 5))
            ts = np.linspace(-1, 1, m)
            path = np.array([c + T * t for t in ts])
            if draw(st.booleans()):  # duplicate vertices: zero-length segments
                j = draw(st.integers(0, m - 1))
                path = np.insert(path, j, path[j], axis=0)
            if draw(st.booleans()) and m > 2:  # a bend
                path[-1] += B * draw(st.floats(-0.5, 0.5))
        paths.append(path + off)
        kind = draw(st.sampled_from(["one", "one", "zero", "vary"]))
        scales.append(1.0 if kind == "one" else 0.0 if kind == "zero" else
                      np.array(draw(st.lists(st.floats(0.0, 3.0), min_size=len(path),
                                             max_size=len(path)))))
    surf = kit.Surface(profs, paths, scales=scales, cubic=cubic,
                       path_profiles=[draw(st.integers(0, len(profs) - 1)) for _ in paths])
    return surf, off, width


def directions(allow_below=False):
    theta = st.one_of(st.sampled_from(ANGLES + ([90.001, 95.0, 180.0] if allow_below else [])),
                      st.floats(0.0, 90.0))
    phi = st.one_of(st.sampled_from([0.0, 90.0, 180.0, 270.0, 45.0]), st.floats(0.0, 360.0))
    return st.tuples(theta, phi).map(lambda tp: kit.direction(*tp))


@st.composite
def queries(draw, off, width):
    F = off + np.array([0.5, 0.5]) + np.array(
        draw(st.tuples(st.floats(-3, 3), st.floats(-3, 3)))) * width
    size = draw(st.sampled_from([1e-14, 1e-9, 1e-6, 1e-3, 0.05, 1.0, 30.0]))
    kind = draw(st.sampled_from(["square", "skew", "line", "zero"]))
    if kind == "square":
        A1, A2 = [size, 0.0], [0.0, size]
    elif kind == "skew":
        a = draw(st.floats(0, math.pi))
        A1 = [size * math.cos(a), size * math.sin(a)]
        A2 = [size * 0.3 * -math.sin(a + 0.4), size * 2 * math.cos(a + 0.4)]
    elif kind == "line":  # a degenerate (grazing) footprint: both axes parallel
        A1, A2 = [size, 0.0], [2 * size, 0.0]
    else:
        A1, A2 = [0.0, 0.0], [0.0, 0.0]
    E = draw(directions())
    lights = draw(st.lists(directions(allow_below=True), max_size=3))
    return F, A1, A2, E, lights


@SETTINGS
@given(data=st.data())
def test_every_footprint_is_finite_and_bounded(data):
    surf, off, width = data.draw(surfaces())
    try:
        scene, idx = surf.build()
    except ValueError:
        return  # refused with a message: degenerate-but-legal data may be
    F, A1, A2, E, lights = data.draw(queries(off, width))
    res = kit.evaluate(scene, idx, F, A1, A2, E, lights)
    kit.check_footprint(res, len(lights), what=(F, A1, A2, E, lights))


@SETTINGS
@given(prof=profiles(), n=st.integers(1, 8), data=st.data())
def test_parallel_grooves_tile_the_footprint(prof, n, data):
    """Straight parallel grooves (no end in reach): sum r_view = 1."""
    width = float(prof[-1, 0] - prof[0, 0])
    spacing = width * data.draw(st.sampled_from([0.5, 1.0, 1.5, 3.0]))
    paths = [np.array([(0.5 + k * spacing, -1e3 * width - 10), (0.5 + k * spacing, 1e3 * width + 10)])
             for k in range(n)]
    scene, idx = kit.Surface([prof], paths).build()
    F = [0.5 + data.draw(st.floats(-1, n)) * spacing, 0.5]
    size = width * data.draw(st.sampled_from([1e-9, 1e-3, 0.3, 2.0]))
    E = data.draw(directions())
    lights = data.draw(st.lists(directions(allow_below=True), max_size=2))
    res = kit.evaluate(scene, idx, F, [size, 0], [0, size], E, lights)
    kit.check_footprint(res, len(lights), conserving=True, what=(F, size, E, lights))


def _radiance_like(res, lights):
    """A smooth function of the facets: sum_i r_lit * max(0, n.l), the
    Lambert part of the shading (what continuity must hold for)."""
    if res is None:
        return np.array([max(0.0, l[2]) for l in lights] + [1.0])
    n = res["normal"]
    out = [float(np.sum(res["r_lit"][:, k] * np.clip(n @ np.asarray(l), 0, None)))
           for k, l in enumerate(lights)]
    return np.array(out + [float(res["r_view"].sum())])


@FEW
@given(prof=profiles(width=0.02), theta=st.floats(5.0, 85.0), phi=st.floats(0.0, 360.0),
       ltheta=st.floats(5.0, 85.0), lphi=st.floats(0.0, 360.0), data=st.data())
def test_continuity_in_view_and_light_directions(prof, theta, phi, ltheta, lphi, data):
    """Away from the documented discontinuity (a light crossing the horizon
    stops lighting at once, docs/conventions.md) the ratios are continuous,
    piecewise linear functions of the slopes t = tan(theta'): turning the view
    or the light by delta moves each slope by <= delta / cos^2(theta), each
    projected point x = b - w t by <= depth * that, so each facet's ratio by
    <= 3 depth dt / |S|, and n.l by <= delta. The Lambert-weighted sum is
    checked against that bound."""
    paths = kit.parallel_paths(10, 0.4, 0.6)
    scene, idx = kit.Surface([prof], paths).build()
    F = [0.5 + data.draw(st.floats(-0.05, 0.05)), 0.5]
    A = 0.01
    d = 1e-4  # degrees
    E0, L0 = kit.direction(theta, phi), [kit.direction(ltheta, lphi)]
    r0 = kit.evaluate(scene, idx, F, [A, 0], [0, A], E0, L0)
    base = _radiance_like(r0, L0)
    depth = float(np.abs(prof[:, 1]).max())
    facets = 10 * len(prof) + 11
    for dt, dp, lt, lp in [(d, 0, 0, 0), (0, d, 0, 0), (0, 0, d, 0), (0, 0, 0, d)]:
        L = [kit.direction(ltheta + lt, lphi + lp)]
        moved = _radiance_like(kit.evaluate(scene, idx, F, [A, 0], [0, A],
                                            kit.direction(theta + dt, phi + dp), L), L)
        slope = math.radians(d) / math.cos(math.radians(max(theta, ltheta) + d)) ** 2
        tol = 3 * facets * depth * slope / (2 * A) + 2 * math.radians(d) + 1e-12
        np.testing.assert_allclose(moved, base, atol=tol, rtol=0)


def _rotate(v, a):
    c, s = math.cos(a), math.sin(a)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]] + list(v[2:]))


@SETTINGS
@given(prof=profiles(width=0.02), angle=st.sampled_from([90.0, 180.0, 270.0, 33.0, 1e-3]),
       theta=st.floats(0.0, 89.0), phi=st.floats(0.0, 360.0), data=st.data())
def test_rotating_uv_layout_with_the_view(prof, angle, theta, phi, data):
    """The same grooves rotated in UV about the footprint centre, seen from
    directions rotated likewise, give the same facets (normals rotated).
    Quarter turns of the float32 paths are exact; other angles round the
    rotated vertices to float32 (half an ulp, 2^-25 at UV < 1), which moves
    the grooves by that much relative to the 0.002 footprint."""
    a = math.radians(angle)
    centre = np.array([0.5, 0.5])
    # Apart (rotated float32 vertices of grooves laid edge to edge would be
    # apart or overlap by their rounding); dyadic, so quarter turns are exact.
    paths = [np.array([(x, 0.0), (x, 1.0)]) for x in 0.5 + (np.arange(6) - 2.5) * 3 / 128]
    rpaths = [np.array([centre + _rotate(p - centre, a) for p in path]) for path in paths]
    if angle % 90 == 0:  # exactly a quarter turn: no rounding at all
        rpaths = [np.round(p * 1024) / 1024 for p in rpaths]
    s0, i0 = kit.Surface([prof], paths).build()
    s1, i1 = kit.Surface([prof], rpaths).build()
    F = np.array([0.5 + data.draw(st.floats(-0.04, 0.04)), 0.5 + data.draw(st.floats(-0.1, 0.1))])
    A1, A2 = np.array([0.004, 0.001]), np.array([-0.002, 0.006])
    E = np.array(kit.direction(theta, phi))
    L = [np.array(kit.direction(data.draw(st.floats(0.0, 95.0)), data.draw(st.floats(0, 360))))]
    r0 = kit.evaluate(s0, i0, F, A1, A2, E, L)
    r1 = kit.evaluate(s1, i1, centre + _rotate(F - centre, a), _rotate(A1, a), _rotate(A2, a),
                      _rotate(E, a), [_rotate(l, a) for l in L])
    kit.check_footprint(r0, 1)
    kit.check_footprint(r1, 1)
    assert (r0 is None) == (r1 is None)
    if r0 is None:
        return
    back = lambda n: _rotate(n, -a)  # noqa: E731
    moved = max(np.abs(kit.as_stored(p) - p).max() for p in rpaths)
    np.testing.assert_allclose(kit.moments(r1, back), kit.moments(r0),
                               atol=1e-9 + 16 * moved / 0.002, rtol=0)


@SETTINGS
@given(prof=profiles(width=0.02), shift=st.sampled_from([(1e4, 0.0), (0.0, -1e4), (3e4, 7e4),
                                                         (1e6, 1e6), (0.25, -0.125)]),
       theta=st.floats(0.0, 89.9), phi=st.floats(0.0, 360.0), data=st.data())
def test_uv_translation(prof, shift, theta, phi, data):
    """Translating the grooves and the footprint in UV (by up to 1e6) changes
    the ratios by no more than the rounding of the footprint centre: ~eps
    |offset| relative to the footprint. The grooves lie on the float32 grid
    at the offset (spacing 3/128, or 1/16 at 1e6) so they move exactly."""
    sh = np.array(shift)
    step = 1 / 16 if np.abs(sh).max() >= 2 ** 17 else 3 / 128
    paths = [np.array([(x, 0.0), (x, 1.0)]) for x in 0.5 + (np.arange(5) - 2) * step]
    s0, i0 = kit.Surface([prof], paths).build()
    s1, i1 = kit.Surface([prof], [p + sh for p in paths]).build()
    F = np.array([0.5 + data.draw(st.floats(-0.03, 0.03)), 0.5])
    A1, A2 = np.array([0.003, 0.0]), np.array([0.0, 0.003])
    E = kit.direction(theta, phi)
    L = [kit.direction(data.draw(st.floats(0.0, 89.0)), data.draw(st.floats(0, 360)))]
    r0 = kit.evaluate(s0, i0, F, A1, A2, E, L)
    r1 = kit.evaluate(s1, i1, F + sh, A1, A2, E, L)
    kit.check_footprint(r1, 1, conserving=True)
    assert (r0 is None) == (r1 is None)
    if r0 is None:
        return
    # Path points and F are rounded to ~eps |shift|; the footprint is 6e-3.
    tol = 64 * np.finfo(float).eps * np.abs(sh).max() / 0.003 * (1 + math.tan(math.radians(theta)))
    np.testing.assert_allclose(r1["r_view"].sum(), r0["r_view"].sum(), atol=1e-12)
    np.testing.assert_allclose(kit.moments(r1), kit.moments(r0), atol=tol + 1e-12, rtol=0)


@SETTINGS
@given(prof=profiles(width=0.02, symmetric=True), theta=st.floats(0.0, 89.9),
       phi=st.floats(0.0, 360.0), data=st.data())
def test_mirroring_a_symmetric_profile(prof, theta, phi, data):
    """A symmetric profile looks the same from (theta, phi) as its mirror image
    from the mirrored directions (u -> 1 - u): the same ratios, normals with
    the u component negated. Reversing the paths' direction of travel changes
    nothing at all."""
    paths = kit.parallel_paths(4, 0.4375, 0.5625, 0.0, 1.0)  # dyadic: u -> 1 - u is exact
    scene, idx = kit.Surface([prof], paths).build()
    rscene, ridx = kit.Surface([prof], [p[::-1].copy() for p in paths]).build()
    u = 0.5 + data.draw(st.floats(-0.03, 0.03))
    A1, A2 = [0.002, 0.0005], [0.0, 0.002]
    E = np.array(kit.direction(theta, phi))
    L = [np.array(kit.direction(data.draw(st.floats(0.0, 89.0)), data.draw(st.floats(0, 360))))]
    flip = np.array([-1.0, 1.0, 1.0])
    r0 = kit.evaluate(scene, idx, [u, 0.5], A1, A2, E, L)
    rm = kit.evaluate(scene, idx, [1 - u, 0.5], [-A1[0], A1[1]], [-A2[0], A2[1]], E * flip,
                      [l * flip for l in L])
    rr = kit.evaluate(rscene, ridx, [u, 0.5], A1, A2, E, L)
    assert (r0 is None) == (rm is None) == (rr is None)
    if r0 is None:
        return
    for r in (rm, rr):
        kit.check_footprint(r, 1, conserving=True)
    np.testing.assert_allclose(kit.moments(rm, lambda n: n * flip), kit.moments(r0), atol=1e-9,
                               rtol=0)
    np.testing.assert_allclose(kit.moments(rr), kit.moments(r0), atol=1e-9, rtol=0)
