"""Issue 5, the named hard cases: one test per case, each on the kernel
through the bindings (many footprints and directions) and, where it is a
scene, as a small whole render.

Acceptance checked everywhere (kit.py): every kernel output finite, r >= 0,
sum r_view <= 1 + 1e-6, lit parts inside visible parts; every pixel finite
and within [0, the facets' physical bound] (kit.facet_bound: for a distant
light of irradiance E, no facet of a UsdPreviewSurface sends more than
E * max_n (diffuse + specular)(n, e, l) towards e, and the facets' r_lit sum
to at most 1). Where the answer is known exactly (grooves seen along their
direction or along the normal, a square groove's walls, a flat profile, a
groove wider than the surface) it is checked too.
"""
from __future__ import annotations

import math
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from furrow import patterns
from stability import kit

V = patterns.v_profile(0.02, 0.01)            # facets at 45 degrees
SQUARE = patterns.square_profile(0.02, 0.01)
RIDGE = patterns.ridge_profile(0.02, 0.008)
U = patterns.u_profile(0.02, 0.012, n=6)
ASYM = patterns.asymmetric_profile(0.03, 0.02)
PROFILES = {"v": V, "square": SQUARE, "ridge": RIDGE, "u": U, "asym": ASYM}
EPS = np.finfo(float).eps


def one_groove(profile, u=0.5, **kw):
    """One straight groove along +v at u (T = (0, 1), B = (-1, 0))."""
    return kit.Surface([profile], [np.array([(u, -10.0), (u, 11.0)])], **kw).build()


def many(profile, count=20, **kw):
    return kit.Surface([profile], kit.parallel_paths(count, 0.3, 0.7), **kw).build()


def sweep(scene, idx, Fs, sizes, views, lights, conserving=True):
    """check_footprint over every combination; returns the results."""
    out = []
    for F in Fs:
        for a in sizes:
            for E in views:
                res = kit.evaluate(scene, idx, F, [a, 0.3 * a], [-0.2 * a, a], E, lights)
                kit.check_footprint(res, len(lights), conserving=conserving,
                                    what=(F, a, E, lights))
                out.append(res)
    return out


FOOTPRINTS = [(0.5, 0.5), (0.5 + 0.004, 0.3), (0.51, 0.7), (0.4925, 0.5)]
SIZES = [1e-9, 1e-4, 0.003, 0.05]


def angles_near(deg, phis=(0.0, 90.0, 180.0, 270.0, 33.0)):
    return [kit.direction(t, p) for t in deg for p in phis]


# --- directions ------------------------------------------------------------

GRAZING = [89.9, 89.95, 89.99, 89.999, 89.99999, 90.0]


@pytest.mark.parametrize("name", PROFILES)
def test_view_within_0_1_degree_of_grazing(tmp_path, name):
    scene, idx = many(PROFILES[name])
    views = angles_near(GRAZING) + [[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.6, 0.8, 0.0]]
    sweep(scene, idx, FOOTPRINTS, SIZES, views, [kit.direction(40, 180)])
    # The ratios approach their grazing limit continuously: at 89.999 and
    # 89.99999 degrees across the grooves the view sees the same facets.
    a = kit.evaluate(scene, idx, (0.5, 0.5), [0.01, 0], [0, 0.01], kit.direction(89.999, 0), [])
    b = kit.evaluate(scene, idx, (0.5, 0.5), [0.01, 0], [0, 0.01], kit.direction(89.99999, 0),
                     [])
    np.testing.assert_allclose(kit.moments(a), kit.moments(b), atol=1e-3)
    # Whole render: the camera 0.1 degree above the plane, across and along.
    for phi in (0.0, 90.0, 37.0):
        kit.RenderCase(PROFILES[name], kit.parallel_paths(20, 0.3, 0.7), view=(89.9, phi),
                       frame=0.05, res=(12, 8)).check(tmp_path, f"{name}-{phi}")


@pytest.mark.parametrize("name", PROFILES)
def test_light_within_0_1_degree_of_grazing(tmp_path, name):
    scene, idx = many(PROFILES[name])
    for L in angles_near([89.9, 89.99, 89.9999]):
        sweep(scene, idx, FOOTPRINTS, SIZES, angles_near([0.0, 45.0, 89.9]), [L])
    for phi in (0.0, 90.0, 200.0):
        kit.RenderCase(PROFILES[name], kit.parallel_paths(20, 0.3, 0.7), view=(35, 0),
                       light=(89.9, phi)).check(tmp_path, f"{name}-{phi}")


@pytest.mark.parametrize("name", PROFILES)
def test_light_exactly_on_the_horizon(tmp_path, name):
    """L.z = 0 exactly: the light is below the surface for every facet, as
    documented (docs/conventions.md): r_lit = 0, and a render is black."""
    scene, idx = many(PROFILES[name])
    for L in ([1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.6, 0.8, 0.0], [-0.0, 1.0, -0.0]):
        for res in sweep(scene, idx, FOOTPRINTS, SIZES, angles_near([0.0, 60.0]), [L]):
            if res is not None:
                assert np.all(res["r_lit"] == 0)
    for L in ((1.0, 0.0, 0.0), (0.0, -1.0, 0.0)):
        img, _ = kit.RenderCase(PROFILES[name], kit.parallel_paths(20, 0.3, 0.7), view=(35, 0),
                                light_dir=L).check(tmp_path, f"{name}-{L}")
        assert np.all(img[..., :3] == 0)


@pytest.mark.parametrize("name", PROFILES)
def test_light_below_the_horizon(tmp_path, name):
    scene, idx = many(PROFILES[name])
    below = angles_near([90.0001, 91.0, 135.0, 180.0])
    for res in sweep(scene, idx, FOOTPRINTS, SIZES, angles_near([0.0, 60.0]), below):
        if res is not None:
            assert np.all(res["r_lit"] == 0)
    img, st = kit.RenderCase(PROFILES[name], kit.parallel_paths(20, 0.3, 0.7), view=(35, 0),
                             light=(100.0, 30.0)).check(tmp_path, name)
    assert np.all(img[..., :3] == 0)
    assert st["counters"]["shadow_sweeps"] == 0


@pytest.mark.parametrize("name", PROFILES)
def test_view_exactly_along_the_groove_direction(tmp_path, name):
    """theta'_r = 0: a view in the plane of T and W sees the cross-section
    without parallax, exactly as from overhead (equation 3 alone), whatever
    its angle from the normal, up to exactly grazing along the groove.
    The grooves run far beyond the footprint: at 89.9 degrees a view ray
    travels ~600 depths along the groove, and a groove ending within that
    reach shows its end wall (section 5, tests/grooves/test_section5.py)."""
    scene, idx = kit.Surface([PROFILES[name]], kit.parallel_paths(20, 0.3, 0.7, -40.0, 41.0)).build()
    over = kit.evaluate(scene, idx, (0.5, 0.5), [0.01, 0], [0, 0.01], [0, 0, 1], [])
    for theta in (10.0, 60.0, 89.9, 89.9999, 90.0):
        for sign in (1, -1):
            E = [0.0, sign * math.sin(math.radians(theta)), math.cos(math.radians(theta))]
            if theta == 90.0:
                E = [0.0, float(sign), 0.0]
            res = kit.evaluate(scene, idx, (0.5, 0.5), [0.01, 0], [0, 0.01], E, [])
            kit.check_footprint(res, 0, conserving=True)
            np.testing.assert_allclose(kit.moments(res), kit.moments(over), atol=1e-12)
            assert res["masking_sweeps"] == 0
    sweep(scene, idx, FOOTPRINTS, SIZES, [[0.0, 1.0, 0.0], [0.0, -0.6, 0.8]],
          [kit.direction(40, 180)])
    kit.RenderCase(PROFILES[name], kit.parallel_paths(20, 0.3, 0.7),
                   view=(60.0, 90.0)).check(tmp_path, name)


def test_view_exactly_along_the_normal(tmp_path):
    """E = W: no parallax, r_i = |[b_i, b_i+1] n S| / |S| (equation 3)."""
    scene, idx = one_groove(V)
    res = kit.evaluate(scene, idx, (0.5, 0.5), [0.005, 0], [0, 0.005], [0, 0, 1], [])
    kit.check_footprint(res, 0, conserving=True)
    assert not res["ground"].any() and len(res["r_view"]) == 2
    np.testing.assert_allclose(res["r_view"], [0.5, 0.5], atol=4 * EPS)
    s = 1 / math.sqrt(2)
    np.testing.assert_allclose(np.sort(res["normal"][:, 0]), [-s, s], atol=1e-15)
    for name, prof in PROFILES.items():
        scene, idx = many(prof)
        sweep(scene, idx, FOOTPRINTS, SIZES, [[0, 0, 1]], [[0, 0, 1], kit.direction(60, 0)])
        kit.RenderCase(prof, kit.parallel_paths(20, 0.3, 0.7), view=(0.0, 0.0),
                       light=(0.0, 0.0)).check(tmp_path, name)


# --- profiles --------------------------------------------------------------

def test_vertical_facets(tmp_path):
    """A square groove 0.02 wide, 0.01 deep, seen 30 degrees from the normal
    towards +u (the -b side) and lit 45 degrees from -u: the near wall is
    self-masked, the far wall shows d tan(30) of projected length, the floor
    w - d tan(30); the light's near wall shadows d tan(45) of the floor and
    is itself unlit (paper 4.3, worked by hand)."""
    scene, idx = one_groove(SQUARE)
    E, L = kit.direction(30, 0), kit.direction(45, 180)
    res = kit.evaluate(scene, idx, (0.5, 0.5), [0.05, 0], [0, 0.05], E, [L])
    kit.check_footprint(res, 1, conserving=True)
    d, w, S = 0.01, 0.02, 0.1
    dt = d * math.tan(math.radians(30))
    got = {}
    for n, g, r, rl in zip(res["normal"], res["ground"], res["r_view"], res["r_lit"][:, 0]):
        key = "ground" if g else tuple(np.round(n, 12) + 0.0)
        got[key] = tuple(np.add(got.get(key, (0.0, 0.0)), (r, rl)))
    assert got["ground"] == pytest.approx(((S - w) / S, (S - w) / S), abs=1e-12)
    floor = (w - dt) / S, (w / 2 - dt) / S      # visible; visible and lit
    assert got[(0.0, 0.0, 1.0)] == pytest.approx(floor, abs=1e-12)
    assert got[(1.0, 0.0, 0.0)] == pytest.approx((dt / S, 0.0), abs=1e-12)  # far wall
    assert (-1.0, 0.0, 0.0) not in got                                      # near wall
    # Walls everywhere: nested steps, a wall at each end, a wall in the middle.
    steps = np.array([(-0.01, 0), (-0.01, -0.004), (-0.004, -0.004), (-0.004, -0.01),
                      (0.004, -0.01), (0.004, -0.002), (0.01, -0.002), (0.01, 0)])
    for prof in (SQUARE, steps):
        scene, idx = many(prof)
        sweep(scene, idx, FOOTPRINTS, SIZES, angles_near([0.0, 30.0, 80.0, 89.99]),
              [kit.direction(70, 180), kit.direction(89.9, 0)])
        kit.RenderCase(prof, kit.parallel_paths(20, 0.3, 0.7), view=(50, 0),
                       light=(60, 180)).check(tmp_path, "steps")


def _same_surface(a, b, views, lights, Fs=FOOTPRINTS):
    for F in Fs:
        for E in views:
            ra = kit.evaluate(*a, F, [0.003, 0.001], [0, 0.004], E, lights)
            rb = kit.evaluate(*b, F, [0.003, 0.001], [0, 0.004], E, lights)
            kit.check_footprint(rb, len(lights), conserving=True)
            assert (ra is None) == (rb is None)
            if ra is not None:
                np.testing.assert_allclose(kit.moments(rb), kit.moments(ra), atol=1e-12)


def test_zero_length_facets_and_collinear_profile_points(tmp_path):
    """Repeated points and points in the middle of a facet change nothing."""
    clean = np.array([(-0.01, 0.0), (-0.004, -0.008), (0.006, -0.004), (0.01, 0.0)])
    messy = np.array([(-0.01, 0.0), (-0.01, 0.0), (-0.007, -0.004), (-0.004, -0.008),
                      (-0.004, -0.008), (-0.004, -0.008), (0.001, -0.006), (0.006, -0.004),
                      (0.006, -0.004), (0.008, -0.002), (0.01, 0.0), (0.01, 0.0)])
    views = angles_near([0.0, 40.0, 80.0, 89.99])
    lights = [kit.direction(50, 180), kit.direction(85, 0)]
    _same_surface(many(clean), many(messy), views, lights)
    kit.RenderCase(messy, kit.parallel_paths(20, 0.3, 0.7), view=(50, 0),
                   light=(60, 180)).check(tmp_path, "messy")
    # A profile of zero width (every point at one b) is legal and is no groove.
    fin = np.array([(0.0, 0.0), (0.0, -0.01), (0.0, 0.0)])
    scene, idx = many(fin)
    for res in sweep(scene, idx, FOOTPRINTS, SIZES, views, lights):
        if res is not None:
            assert res["r_view"][~res["ground"]].sum() <= 1e-12
    kit.RenderCase(fin, kit.parallel_paths(20, 0.3, 0.7), view=(50, 0)).check(tmp_path, "fin")


def test_duplicate_path_vertices_and_zero_length_segments(tmp_path):
    """Repeated path vertices change nothing; a path of one repeated point
    (zero length) is no groove at all."""
    u = kit.parallel_paths(6, 0.45, 0.55)
    dup = [np.array([p[0], p[0], (p[0] + p[1]) / 2, (p[0] + p[1]) / 2, (p[0] + p[1]) / 2, p[1],
                     p[1]]) for p in u]
    views = angles_near([0.0, 40.0, 89.9])
    lights = [kit.direction(50, 180)]
    _same_surface(kit.Surface([V], u).build(), kit.Surface([V], dup).build(), views, lights)
    # Periodic and Bezier paths with repeated control points.
    sq = np.array([(0.45, 0.45), (0.55, 0.45), (0.55, 0.55), (0.45, 0.55)])
    sqd = np.array([(0.45, 0.45), (0.45, 0.45), (0.55, 0.45), (0.55, 0.55), (0.55, 0.55),
                    (0.45, 0.55), (0.45, 0.55)])
    _same_surface(kit.Surface([V], [sq], periodic=True).build(),
                  kit.Surface([V], [sqd], periodic=True).build(), views, lights,
                  Fs=[(0.45, 0.5), (0.5, 0.55), (0.549, 0.451)])
    bez = np.array([(0.5, 0.2), (0.5, 0.2), (0.6, 0.8), (0.5, 0.8)])
    scene, idx = kit.Surface([V], [bez], cubic=True).build()
    sweep(scene, idx, [(0.5, 0.2), (0.5, 0.21), (0.55, 0.5)], SIZES, views, lights,
          conserving=False)
    # Zero-length paths: no groove anywhere, linear or Bezier.
    for path, cubic in ((np.array([(0.5, 0.5)] * 2), False), (np.array([(0.5, 0.5)] * 3), False),
                        (np.array([(0.5, 0.5)] * 4), True)):
        scene, idx = kit.Surface([V], [path], cubic=cubic).build()
        for F in [(0.5, 0.5), (0.501, 0.5), (0.5, 0.5 + 1e-9)]:
            for a in SIZES:
                assert kit.evaluate(scene, idx, F, [a, 0], [0, a], [0, 0, 1], []) is None
    plain, _ = kit.RenderCase(V, [np.array([(5.0, 5.0), (5.0, 6.0)])],
                              view=(30, 0)).check(tmp_path, "plain")
    for k, paths in enumerate(([np.array([(0.5, 0.5)] * 2)],
                               [np.array([(0.5, 0.5)] * 2), np.array([(0.5, 0.4)] * 5)])):
        img, st = kit.RenderCase(V, paths, view=(30, 0)).check(tmp_path, f"zero{k}")
        assert st["counters"]["footprints_with_grooves"] == 0
        np.testing.assert_array_equal(img, plain)
    kit.RenderCase(V, dup, view=(50, 0), light=(60, 180)).check(tmp_path, "dup")


def test_flat_profiles(tmp_path):
    """A flat profile (all w = 0) is the plain surface where its facets use
    the surface's material, and never needs masking or shadowing."""
    flat = np.array([(-0.01, 0.0), (-0.003, 0.0), (0.0, 0.0), (0.01, 0.0)])
    scene, idx = many(flat)
    for res in sweep(scene, idx, FOOTPRINTS, SIZES, angles_near([0.0, 60.0, 89.99]),
                     [kit.direction(50, 180), kit.direction(89.99, 0)]):
        if res is not None:
            np.testing.assert_allclose(res["normal"], np.tile([0.0, 0.0, 1.0], (len(res["normal"]), 1)))
            assert res["masking_sweeps"] == 0 and res["shadow_sweeps"] == 0
    plain, _ = kit.RenderCase(V, [np.array([(5.0, 5.0), (5.0, 6.0)])],
                              view=(50, 0), light=(60, 180)).check(tmp_path, "plain")
    img, st = kit.RenderCase(flat, kit.parallel_paths(20, 0.3, 0.7), view=(50, 0),
                             light=(60, 180)).check(tmp_path, "flat")
    assert st["counters"]["footprints_with_grooves"] > 0
    np.testing.assert_allclose(img, plain, atol=2e-6, rtol=1e-5)
    # ... and a flat groove of another material blends the two by coverage.
    kit.RenderCase(flat, kit.parallel_paths(20, 0.3, 0.7), view=(50, 0), light=(60, 180),
                   facets=[dict(diffuseColor=(0.1, 0.9, 0.1), roughness=0.2)],
                   facet_material_indices=[0, 0, 0]).check(tmp_path, "flat-mat")


# --- sizes and positions ---------------------------------------------------

@pytest.mark.parametrize("k", [pytest.param(2.0 ** -18, id="7.6e-8"),
                               pytest.param(2.0 ** 16, id="1.3e3")])
def test_grooves_1e_7_and_1e3_wide_are_scale_free(k):
    """The kernel is scale-free: the same layout scaled by k about the UV
    origin gives the same ratios. The widths are 0.02 k, with k a power of
    two so that the float32 paths the core stores scale exactly."""
    views = angles_near([0.0, 45.0, 89.9])
    lights = [kit.direction(50, 180), kit.direction(88, 10)]
    ref = kit.Surface([V], kit.parallel_paths(8, 0.42, 0.58)).build()
    scaled = kit.Surface([V * k], [kit.as_stored(p) * k for p in kit.parallel_paths(8, 0.42, 0.58)]
                         ).build()
    for F in FOOTPRINTS:
        for E in views:
            a = kit.evaluate(*ref, F, [0.003, 0.001], [0, 0.004], E, lights)
            b = kit.evaluate(*scaled, np.array(F) * k, [0.003 * k, 0.001 * k],
                             [0, 0.004 * k], E, lights)
            kit.check_footprint(b, 2, conserving=True)
            # Positions ~0.5 carry ~eps of rounding, relative to the footprint.
            tol = 1e-9 + 64 * EPS / 0.004
            np.testing.assert_allclose(kit.moments(b), kit.moments(a), atol=tol)


def test_grooves_1e_7_uv_units_wide(tmp_path):
    """Far below a pixel: the image is the plain surface to within the
    grooves' coverage (~1e-7 / 0.02 per groove); zoomed in to a few pixels
    per groove (below float precision of the hit point): finite, bounded."""
    w = 1e-7
    prof = patterns.v_profile(w, w / 2)
    paths = [np.array([(0.5 + k * 1e-3, -0.1), (0.5 + k * 1e-3, 1.1)]) for k in range(-50, 51)]
    plain, _ = kit.RenderCase(prof, [np.array([(5.0, 5.0), (5.0, 6.0)])],
                              view=(40, 0)).check(tmp_path, "plain")
    img, st = kit.RenderCase(prof, paths, view=(40, 0)).check(tmp_path, "far")
    assert st["counters"]["footprints_with_grooves"] > 0
    np.testing.assert_allclose(img, plain, atol=1e-4)
    kit.RenderCase(prof, paths, view=(40, 0), frame=4e-7, target=(0.0, 0.0, 0.0),
                   res=(12, 12)).check(tmp_path, "near")


def test_grooves_1e3_uv_units_wide(tmp_path):
    """A V groove 2000 UV units wide (slope 0.1) along v at u = 0.5, seen
    along v (no parallax: the groove is 100 UV units deep): the whole plane
    is two facets, so every pixel is a blend a * left + (1 - a) * right of
    the two facets' shading, pure away from u = 0.5. The groove runs far
    beyond the view's reach (100 deep x tan 30 degrees): a groove ending
    within it would show its end wall (section 5). So does the surface (UV
    [-99.5, 100.5]^2 at the same 0.5 UV per unit): facets exist only over
    its UV domain, and a view ray that reached the groove's floor beyond a
    border within that reach would leave the surface there, as on the
    geometry method's triangles (docs/grooves.md, "The surface's UV
    border")."""
    prof = np.array([(-1000.0, 0.0), (0.0, -100.0), (1000.0, 0.0)])
    case = kit.RenderCase(prof, [np.array([(0.5, -1e4), (0.5, 1e4)])], view=(30, 90),
                          light=(50, 170), frame=1.5, res=(16, 16), size=200.0,
                          st_scale=200.0, st_offset=(-99.5, -99.5))
    img, _ = case.check(tmp_path, "wide")
    n = np.array([0.1, 0.0, 1.0]) / math.sqrt(1.01)      # facet at u < 0.5 (b > 0)
    m = case.materials()[0]
    e, l = kit.direction(*case.view), kit.direction(*case.light)
    left = sum(map(np.array, m.evaluate(list(n), e, l))) * case.irradiance
    right = sum(map(np.array, m.evaluate([-n[0], n[1], n[2]], e, l))) * case.irradiance
    px = img[img[..., 3] == 1][:, :3]
    a = (px - right) / (left - right)
    assert np.allclose(a, a[:, :1], atol=1e-4)            # one blend per pixel
    assert a.min() > -1e-4 and a.max() < 1 + 1e-4
    assert (np.abs(a[:, 0] - 1) < 1e-5).sum() > 20 and (np.abs(a[:, 0]) < 1e-5).sum() > 20
    scene, idx = kit.Surface([prof], [np.array([(0.5, -10.0), (0.5, 11.0)])]).build()
    sweep(scene, idx, [(0.5, 0.5), (0.2, 0.3), (0.9, 0.1)], [1e-6, 0.01, 1.0, 3e3],
          angles_near([0.0, 50.0, 89.9]), [kit.direction(50, 180)])


@pytest.mark.parametrize("offset", [1e4, 1e6])
def test_uv_coordinates_offset_by_1e4_and_more(tmp_path, offset):
    """Kernel: footprints offset by 1e4 .. 1e8 in double cost ~eps * offset /
    footprint, with grooves on the float32 grid there.
    Render: st and the paths offset by 1e4 or 1e6 (paths on the float32 grid
    the schema stores them in: 2^-10 at 1e4, 2^-4 at 1e6) give the same
    image. (At 1e7 float32 rounds the paths to whole UV units: the data
    itself is gone; docs/numerics.md.)"""
    q = 1 / 16
    p0 = [np.array([(0.5 + k * q, -0.1), (0.5 + k * q, 1.1)]) for k in range(-4, 5)]
    off = np.array([offset, offset])
    prof = patterns.v_profile(0.02, 0.01)
    a, _ = kit.RenderCase(prof, p0, view=(30, 10), light=(50, 170)).check(tmp_path, "a")
    b, st = kit.RenderCase(prof, [p + off for p in p0], st_offset=tuple(off), view=(30, 10),
                           light=(50, 170)).check(tmp_path, "b")
    assert st["counters"]["footprints_with_grooves"] > 0
    np.testing.assert_allclose(b, a, atol=1e-5)
    for big in (1e4, 1e6, 1e8):
        # Grooves on the float32 grid at that offset (spacing 1/32, or the
        # grid's own spacing where it is coarser: 2^-4 at 1e6, 8 at 1e8).
        o = np.array([big, -big])
        step = max(1 / 32, float(np.spacing(np.float32(big))))
        layout = [np.array([((j - 4) * step, -16.0), ((j - 4) * step, 16.0)]) for j in range(9)]
        ref = kit.Surface([V], layout).build()
        moved = kit.Surface([V], [p + o for p in layout]).build()
        for F in FOOTPRINTS:
            F = np.array(F) - 0.5
            for E in angles_near([0.0, 45.0, 89.0]):
                ra = kit.evaluate(*ref, F, [0.003, 0.001], [0, 0.004], E, [kit.direction(50, 0)])
                rb = kit.evaluate(*moved, F + o, [0.003, 0.001], [0, 0.004], E,
                                  [kit.direction(50, 0)])
                kit.check_footprint(rb, 1, conserving=True)
                tol = 64 * EPS * big / 0.004 * 60
                np.testing.assert_allclose(kit.moments(rb), kit.moments(ra), atol=tol + 1e-12)


def test_deep_narrow_grooves(tmp_path):
    """Depth 1000 x width: from any direction but the normal the floor is out
    of sight, the walls are seen at the rim only; everything stays bounded."""
    w = 1e-3
    slot = np.array([(-w / 2, 0), (-w / 2, -1000 * w), (w / 2, -1000 * w), (w / 2, 0)])
    vee = np.array([(-w / 2, 0), (0.0, -1000 * w), (w / 2, 0)])
    for prof in (slot, vee):
        scene, idx = kit.Surface([prof], kit.parallel_paths(50, 0.45, 0.55)).build()
        sweep(scene, idx, [(0.5, 0.5), (0.5 + w / 3, 0.5)], [1e-7, 1e-4, 3e-3, 0.2],
              angles_near([0.0, 0.01, 1.0, 45.0, 89.99]),
              [kit.direction(0.01, 0), kit.direction(45, 180), kit.direction(89.9, 90)])
        kit.RenderCase(prof, kit.parallel_paths(50, 0.45, 0.55), view=(45, 0),
                       light=(30, 180), frame=0.2).check(tmp_path, "deep")
    # From 45 degrees across a slot, the floor is hidden.
    scene, idx = kit.Surface([slot], [np.array([(0.5, -1.0), (0.5, 2.0)])]).build()
    res = kit.evaluate(scene, idx, (0.5, 0.5), [w, 0], [0, w], kit.direction(45, 0), [])
    assert res["r_view"][~res["ground"]].sum() == pytest.approx(0.5, abs=1e-12)  # one wall


def test_60000_grooves_in_view_at_a_distance(tmp_path):
    """60,000 grooves across the plane, ~1900 per pixel: a uniform image in
    well under a second of render time, and each footprint's ratios tile it."""
    w = 1 / 60000
    paths = kit.parallel_paths(60000, 0.0, 1.0)
    case = kit.RenderCase(patterns.v_profile(w, w / 2), paths, view=(30, 0), light=(40, 180),
                          frame=2.4, res=(32, 32))
    img, st = case.check(tmp_path, "dense")
    c = st["counters"]
    assert c["mean_grooves_per_footprint"] > 1000
    inner = img[6:26, 6:26]
    assert (inner[..., 3] == 1).all()
    np.testing.assert_allclose(inner[..., :3], np.broadcast_to(inner[..., :3].mean((0, 1)),
                                                                inner[..., :3].shape), rtol=2e-3)
    scene, idx = kit.Surface([patterns.v_profile(w, w / 2)], paths).build()
    sweep(scene, idx, [(0.5, 0.5), (0.123456, 0.9)], [0.03], angles_near([0.0, 60.0, 89.9]),
          [kit.direction(40, 180)])


def test_footprint_smaller_than_float_precision_of_its_uv_coordinates(tmp_path):
    """At u ~ 1e4 a float has ~1e-3 of precision; the kernel works in double
    with coordinates relative to the footprint centre, so a 1e-6 footprint
    there sees what it sees at u ~ 0.5, and even one below double precision
    (1e-13 at 1e4) stays finite, conserving and bounded. In a render, a
    footprint of ~3e-8 UV (below the float precision of the hit point)
    shades finitely within bounds."""
    o = np.array([1e4, 1e4])
    ref = kit.Surface([ASYM], kit.parallel_paths(8, 0.42, 0.58)).build()
    moved = kit.Surface([ASYM], [p + o for p in kit.parallel_paths(8, 0.42, 0.58)]).build()
    views = angles_near([0.0, 45.0, 89.0])
    for F in FOOTPRINTS:
        for E in views:
            for a in (1e-6, 1e-9):
                ra = kit.evaluate(*ref, F, [a, 0], [0, a], E, [kit.direction(50, 0)])
                rb = kit.evaluate(*moved, np.array(F) + o, [a, 0], [0, a], E,
                                  [kit.direction(50, 0)])
                kit.check_footprint(rb, 1, conserving=True)
                tol = 64 * EPS * 1e4 / a * 60
                if tol < 0.1:
                    np.testing.assert_allclose(kit.moments(rb), kit.moments(ra), atol=tol)
            for a in (1e-13, 1e-300, 0.0):
                rb = kit.evaluate(*moved, np.array(F) + o, [a, 0], [0, a], E,
                                  [kit.direction(50, 0)])
                kit.check_footprint(rb, 1)
    case = kit.RenderCase(ASYM, [p + o for p in kit.parallel_paths(8, 0.42, 0.58)],
                          st_offset=(1e4, 1e4), view=(40, 0), light=(50, 180), frame=1e-6,
                          target=(0.0, 0.0, 0.0), res=(12, 12))
    case.check(tmp_path, "tiny")


def test_footprint_covering_the_whole_grooved_region(tmp_path):
    """A footprint larger than all the grooves: conserving; seen from above
    the grooves' share is their total area (20 grooves 0.02 wide, 1.2 long,
    with their ends inside the footprint: section 5) over the footprint's."""
    scene, idx = kit.Surface([V], kit.parallel_paths(20, 0.25, 0.75)).build()  # not touching
    for a in (2.0, 1e3, 1e8):
        for E in angles_near([0.0, 60.0, 89.99]):
            res = kit.evaluate(scene, idx, (0.5, 0.5), [a, 0], [0, a], E, [kit.direction(40, 0)])
            kit.check_footprint(res, 1, conserving=True)
            if E[2] == 1.0:
                length = float(np.diff(kit.as_stored([-0.1, 1.1]))[0])  # as stored, float32
                assert kit.groove_coverage(res) == pytest.approx(
                    20 * 0.02 * length / (2 * a) ** 2, rel=1e-9)
    # In a render: the whole plane inside one pixel (its centre on the plane).
    # Its footprint reaches past the UV border, so the pixel's coverage is
    # the plane's share of it: its area 2 x 2 seen 20 degrees from its
    # normal in an orthographic pixel 200 wide.
    img, _ = kit.RenderCase(V, kit.parallel_paths(20, 0.3, 0.7), view=(20, 0), frame=200.0,
                            res=(1, 1)).check(tmp_path, "far")
    assert img[0, 0, 3] == pytest.approx(4 * math.cos(math.radians(20)) / 200**2, rel=1e-4)


# --- degenerate but legal data, through the command line ------------------

def test_touching_grooves_with_end_walls():
    """Square grooves 0.025 wide whose paths (exact in float32, along (3, 4))
    lie 0.025 apart: neighbouring vertical walls meet, and the 19 junctions
    are identical (to within a footprint shift of ~1e-17). The placement
    c = B . (P - F) rounds differently at each junction: a gap of a few ulps must not leave a knife-edge ridge of full
    wall height (its shadow would cover d tan(60) of the floor) where an
    overlap leaves none. Regression: a ridge at every junction here (lit
    share 0.5), at some junctions only in other layouts (0.947 / 0.447)."""
    T = np.array([3 / 8, 1 / 2])  # direction (3, 4) / 5, spacing 1/32 along u: 0.025 apart
    starts = [np.array([0.25 + k / 32, 0.0]) for k in range(20)]
    scene, idx = kit.Surface([patterns.square_profile(0.025, 0.01)],
                             [np.array([p, p + T]) for p in starts]).build()
    lit = []
    for j in range(1, 20):
        # Near the middle of the junction between paths j - 1 and j; the
        # offset's rounding differs with j, and so does the placement's.
        F = starts[j] + (-1 / 64 + 1e-4 / 3, 0.0) + T / 2
        res = kit.evaluate(scene, idx, F, [0.003, 0], [0, 0.003], [0, 0, 1],
                           [kit.direction(60, 0)])
        kit.check_footprint(res, 1, conserving=True)
        lit.append(res["r_lit"].sum())
    # Without ridges the floor is continuous: no wall within d tan(60) of a
    # junction, so every footprint is wholly lit (a ridge shadowed half).
    np.testing.assert_allclose(lit, 1.0, atol=1e-9)


def _degenerate_stages(tmp_path):
    """(name, stage path, expected exit codes) of degenerate-but-legal data and
    of invalid data that must be refused with a clear message."""
    from pxr import Sdf, UsdGeom
    out = []

    def case(name, expect, **kw):
        kw.setdefault("profile", V)
        kw.setdefault("paths", kit.parallel_paths(8, 0.4, 0.6))
        c = kit.RenderCase(**kw)
        path = tmp_path / f"{name}.usda"
        c.stage(path)
        out.append((name, path, expect, c))
        return path

    case("zero-length-path", {0}, paths=[np.array([(0.5, 0.5)] * 2)])
    case("zero-width-profile", {0}, profile=np.array([(0.0, 0.0), (0.0, -0.01), (0.0, 0.0)]))
    case("flat-profile", {0}, profile=np.array([(-0.01, 0.0), (0.01, 0.0)]))
    case("zero-scales", {0}, scales=[0.0] * 8)
    case("uv-offset-1e8", {0}, st_offset=(1e8, 1e8),
         paths=[p + 1e8 for p in kit.parallel_paths(8, 0.4, 0.6)])
    case("grazing-camera", {0}, view=(90.0, 0.0))
    case("camera-below", {0}, view=(120.0, 0.0))
    case("light-on-horizon", {0}, light_dir=(1.0, 0.0, 0.0))
    # Invalid data, refused by validation: exit 1 with the rule.
    p = case("profile-off-surface", {1})
    from pxr import Usd
    st = Usd.Stage.Open(str(p))
    st.GetPrimAtPath("/World/Grooves/Profile").GetAttribute("points").Set(
        [(-0.01, 0.0), (0.0, -0.01), (0.01, -0.001)])
    st.Save()
    p = case("nan-path", {1})
    st = Usd.Stage.Open(str(p))
    pts = st.GetPrimAtPath("/World/Grooves/Set").GetAttribute("points")
    v = list(pts.Get())
    v[3] = (float("nan"), 0.5)
    pts.Set(v)
    st.Save()
    p = case("no-uv", {1})
    st = Usd.Stage.Open(str(p))
    st.GetPrimAtPath("/World/Plane").RemoveProperty("primvars:st")
    st.Save()
    p = case("zero-area-mesh", {0})
    st = Usd.Stage.Open(str(p))
    UsdGeom.Mesh(st.GetPrimAtPath("/World/Plane")).GetPointsAttr().Set(
        [(0, 0, 0), (1, 0, 0), (2, 0, 0), (3, 0, 0)])
    st.Save()
    (tmp_path / "garbage.usda").write_text("#usda 1.0\n(\n not usd")
    out.append(("unreadable", tmp_path / "garbage.usda", {2}, None))
    return out


def test_degenerate_but_legal_data_through_the_cli(tmp_path):
    """The acceptance: every valid hard case renders with exit 0 to finite
    pixels within bounds; degenerate-but-legal data renders so or exits 1/2
    with one clear line; never a traceback, crash or hang (the renders run
    in a child process with a timeout)."""
    cases = _degenerate_stages(tmp_path)
    argvs = [["render", str(p), "-o", str(tmp_path / f"{n}.exr"), "--res", "12", "12"]
             for n, p, _, _ in cases]
    results = kit.cli_batch(argvs, timeout=120)
    for (name, path, expect, case), res in zip(cases, results):
        rc, err = res["rc"], res["stderr"].strip()
        assert rc in expect, (name, rc, err)
        out = tmp_path / f"{name}.exr"
        if rc == 0:
            # One summary line; a camera below the plane (its unlit
            # underside) and a light on the horizon light nothing the camera
            # sees, which a warning says (docs/input-contract.md).
            lines = [line for line in err.splitlines()
                     if not (name in ("camera-below", "light-on-horizon")
                             and "rendered black" in line)]
            assert out.stat().st_size > 0 and len(lines) == 1, (name, err)
            # The same stage in this process (it just rendered without crashing
            # in the child): finite pixels within the bound.
            from furrow.render import RenderRequest, render
            img = render(RenderRequest(stage=str(path), outputs=[], resolution=(12, 12))).image
            kit.check_image(img, case.bound(), what=name)
        else:
            assert not out.exists(), name
            lines = err.splitlines()
            assert len(lines) == 1 and "error:" in lines[0], (name, err)
            assert "Traceback" not in err


def test_touching_grooves_keep_their_facet_normals():
    """Grooves 1/64 wide spaced 1/64 (exact in float32): neighbours touch
    exactly, but the placement c = B . (P - F) rounds in double, so where two
    grooves meet a sliver of one facet a few ulps long (or a gap) appears
    whose direction is meaningless. Seen from overhead at the junction, each
    side must still be shaded with its own profile facet's normal
    (regression: the sliver's normal used to be taken for the whole facet),
    and by symmetry the ratio-weighted normals cancel across the junction."""
    h = 1 / 128
    prof = np.array([(-h, 0.0), (-h, -0.002), (0.0, 0.0), (h, -0.002), (h, 0.0)])
    scene, idx = kit.Surface([prof], kit.parallel_paths(4, 0.5 - 4 * h, 0.5 + 4 * h, 0.0, 1.0)
                             ).build()
    s = 0.002 / math.hypot(h, 0.002)
    allowed = [(0.0, 0.0, 1.0), (s, 0.0, math.sqrt(1 - s * s)), (-s, 0.0, math.sqrt(1 - s * s)),
               (1.0, 0.0, 0.0), (-1.0, 0.0, 0.0)]
    junctions = (0.5 - 2 * h, 0.5, 0.5 + 2 * h)
    for F in [(0.5, 0.5), (junctions[0], 0.5), (junctions[2], 0.5), (0.499, 0.3), (0.501, 0.7)]:
        res = kit.evaluate(scene, idx, F, [0.002, 0.0005], [0, 0.002], [0, 0, 1], [])
        kit.check_footprint(res, 0, conserving=True)
        for n, r in zip(res["normal"], res["r_view"]):
            if r > 1e-9:
                assert min(np.abs(n - a).max() for a in allowed) < 1e-9, (F, n, r)
        if F[0] in junctions:
            assert abs((res["normal"][:, 0] * res["r_view"]).sum()) < 1e-9, F
