"""Tests of furrow.patterns: geometry measured from the output paths."""
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from pxr import Usd

import furrow  # noqa: F401  registers the schema plugin
from furrow import patterns
from furrow.authoring import define_groove_set, define_profile


def directions(paths):
    d = np.array([p[-1] - p[0] for p in paths]).reshape(-1, 2)
    return d / np.linalg.norm(d, axis=1, keepdims=True)


def inside(points, lo=(0, 0), hi=(1, 1), tol=1e-12):
    return np.all((points >= np.subtract(lo, tol)) & (points <= np.add(hi, tol)))


def bezier(p, t):
    return ((1 - t) ** 3 * p[0] + 3 * (1 - t) ** 2 * t * p[1]
            + 3 * (1 - t) * t ** 2 * p[2] + t ** 3 * p[3])


# ---------------------------------------------------------------- parallel

@settings(max_examples=60, deadline=None)
@given(count=st.integers(1, 40), angle=st.floats(-360, 360), fill=st.floats(0.05, 0.99))
def test_parallel_spacing_and_angle_measured(count, angle, fill):
    theta = math.radians(angle)
    across = abs(math.sin(theta)) + abs(math.cos(theta))  # unit square width across the grooves
    spacing = fill * across / count
    pattern = patterns.parallel(count, angle, spacing=spacing)
    assert (pattern.type, pattern.wrap, len(pattern.paths)) == ("linear", "nonperiodic", count)
    tangent = np.array([math.cos(theta), math.sin(theta)])
    np.testing.assert_allclose(directions(pattern.paths), np.tile(tangent, (count, 1)), atol=1e-9)
    offsets = np.array([p[0] for p in pattern.paths]) @ np.array([-tangent[1], tangent[0]])
    np.testing.assert_allclose(np.diff(offsets), spacing, rtol=1e-9, atol=1e-12)
    ends = np.concatenate(pattern.paths)
    assert inside(ends)
    on_edge = np.isclose(ends, 0, atol=1e-9) | np.isclose(ends, 1, atol=1e-9)
    assert on_edge.any(axis=1).all(), "grooves are clipped exactly to the square"


def test_parallel_default_spacing_fills_bounds_in_equal_bands():
    pattern = patterns.parallel(4, 0.0, bounds=((0.0, 1.0), (2.0, 3.0)))
    np.testing.assert_allclose([p[0] for p in pattern.paths], [(0, 1.25), (0, 1.75), (0, 2.25), (0, 2.75)])
    np.testing.assert_allclose([p[1] for p in pattern.paths], [(2, 1.25), (2, 1.75), (2, 2.25), (2, 2.75)])


def test_parallel_fixed_length_is_centred():
    pattern = patterns.parallel(3, 90.0, spacing=0.1, length=2.0)
    np.testing.assert_allclose([np.linalg.norm(p[1] - p[0]) for p in pattern.paths], 2.0)
    np.testing.assert_allclose([p.mean(axis=0)[1] for p in pattern.paths], 0.5, atol=1e-12)


@pytest.mark.parametrize("kwargs, message", [
    (dict(count=0), "count must be an integer >= 1"),
    (dict(count=2.5), "count must be an integer"),
    (dict(count=3, spacing=0.0), "spacing must be > 0"),
    (dict(count=11, spacing=0.1), "rectangle is only 1 wide"),
    (dict(count=3, angle_deg=float("nan")), "angle_deg must be finite"),
    (dict(count=3, bounds=((0, 0), (0, 1))), "must exceed bounds min"),
])
def test_parallel_rejects(kwargs, message):
    with pytest.raises(ValueError, match=message):
        patterns.parallel(**kwargs)


# ---------------------------------------------------------------- tiles

def split(pattern):
    d = directions(pattern.paths)
    return ([p for p, t in zip(pattern.paths, d) if abs(t[0]) == 1],
            [p for p, t in zip(pattern.paths, d) if abs(t[1]) == 1])


@pytest.mark.parametrize("nu, nv, border, n_h, n_v", [(4, 8, False, 7, 3), (4, 8, True, 9, 5), (1, 1, False, 0, 0)])
def test_tiles_grid_counts_and_positions(nu, nv, border, n_h, n_v):
    horizontal, vertical = split(patterns.tiles(nu, nv, border=border))
    assert (len(horizontal), len(vertical)) == (n_h, n_v)
    first = 0 if border else 1
    np.testing.assert_allclose(sorted(p[0, 1] for p in horizontal), np.arange(first, nv + 1 - first) / nv)
    np.testing.assert_allclose(sorted(p[0, 0] for p in vertical), np.arange(first, nu + 1 - first) / nu)
    assert all(np.allclose(p[:, 1], [0, 1]) for p in vertical), "grid joints run the full height"


def test_tiles_brick_bond_rows_are_shifted_segments():
    nu, nv, offset = 4, 3, 0.5
    pattern = patterns.tiles(nu, nv, offset, bounds=((0, 0), (2, 3)))
    horizontal, vertical = split(pattern)
    assert len(horizontal) == nv - 1
    assert len(vertical) == 3 + 4 + 3  # rows 0 and 2: inner joints; row 1: shifted by half a tile
    width = 0.5
    for row in range(nv):
        joints = [p for p in vertical if np.allclose(p[:, 1], [row, row + 1])]
        expected = (np.arange(1, nu) if row % 2 == 0 else np.arange(nu) + offset) * width
        np.testing.assert_allclose(sorted(p[0, 0] for p in joints), expected)
    assert len(split(patterns.tiles(nu, nv, offset, border=True))[1]) == 10 + 2


@pytest.mark.parametrize("kwargs", [dict(nu=0, nv=2), dict(nu=2, nv=2, brick_offset=1.0),
                                    dict(nu=2, nv=2, brick_offset=-0.1)])
def test_tiles_rejects(kwargs):
    with pytest.raises(ValueError):
        patterns.tiles(**kwargs)


# ---------------------------------------------------------------- circles

def test_circles_bezier_radii_exact_at_vertices():
    centre = np.array([0.25, 0.75])
    pattern = patterns.circles(5, 0.05, 0.2, center=centre)
    assert (pattern.type, pattern.wrap) == ("bezier", "periodic")
    radii = np.linspace(0.05, 0.2, 5)
    for path, r in zip(pattern.paths, radii):
        assert path.shape == (12, 2)
        np.testing.assert_allclose(np.linalg.norm(path[::3] - centre, axis=1), r, rtol=1e-14)
        closed = np.vstack([path, path[:1]])
        t = np.linspace(0, 1, 101)[:, None]
        for k in range(4):
            curve = bezier(closed[3 * k:3 * k + 4], t)
            error = np.abs(np.linalg.norm(curve - centre, axis=1) - r)
            assert error.max() < 2.8e-4 * r
            assert error[50] < 1e-12, "quarter-arc midpoints lie on the circle"
        a, b = path[::3] - centre, np.roll(path[::3], -1, axis=0) - centre
        signed_area = (a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]).sum()
        assert signed_area > 0, "counter-clockwise: B points to the centre"


def test_circles_polyline():
    pattern = patterns.circles(3, 0.1, 0.3, segments=64)
    assert (pattern.type, pattern.wrap) == ("linear", "periodic")
    for path, r in zip(pattern.paths, (0.1, 0.2, 0.3)):
        assert path.shape == (64, 2)
        np.testing.assert_allclose(np.linalg.norm(path - 0.5, axis=1), r, rtol=1e-12)


@pytest.mark.parametrize("args, kwargs", [((3, 0.0, 0.2), {}), ((3, 0.3, 0.2), {}),
                                          ((3, 0.1, 0.2), dict(segments=2)),
                                          ((3, 0.1, 0.2), dict(center=(0.5,)))])
def test_circles_rejects(args, kwargs):
    with pytest.raises(ValueError):
        patterns.circles(*args, **kwargs)


# ---------------------------------------------------------------- scratches

def test_scratches_deterministic_per_seed_and_differ_across_seeds():
    a, b = patterns.scratches(30, seed=7), patterns.scratches(30, seed=7)
    c = patterns.scratches(30, seed=8)
    assert len(a.paths) == 30
    assert all(np.array_equal(p, q) for p, q in zip(a.paths, b.paths))
    assert not any(np.allclose(p[0], q[0]) for p, q in zip(a.paths, c.paths))


def test_scratches_respect_lengths_bends_and_bounds():
    lo, hi = (0.2, 0.3), (0.6, 0.9)
    pattern = patterns.scratches(200, seed=1, length=(0.1, 0.2), bends=(1, 4), max_bend_deg=15,
                                 bounds=(lo, hi))
    counts = np.array([len(p) for p in pattern.paths])
    assert counts.min() >= 3 and counts.max() <= 6
    assert len(set(counts)) > 1
    starts = np.array([p[0] for p in pattern.paths])
    assert inside(starts, lo, hi)
    for path in pattern.paths:
        steps = np.diff(path, axis=0)
        lengths = np.linalg.norm(steps, axis=1)
        np.testing.assert_allclose(lengths, lengths[0], rtol=1e-9)  # equal segments
        assert 0.1 - 1e-12 <= lengths.sum() <= 0.2 + 1e-12
        headings = np.arctan2(steps[:, 1], steps[:, 0])
        turns = np.angle(np.exp(1j * np.diff(headings)))
        assert np.all(np.abs(turns) <= math.radians(15) + 1e-9)


@pytest.mark.parametrize("kwargs", [dict(seed=-1), dict(seed=1.5), dict(length=(0.3, 0.1)),
                                    dict(bends=(-1, 2)), dict(max_bend_deg=180)])
def test_scratches_rejects(kwargs):
    with pytest.raises(ValueError):
        patterns.scratches(5, **{"seed": 0, **kwargs})


# ---------------------------------------------------------------- profiles

@pytest.fixture
def stage():
    return Usd.Stage.CreateInMemory()


@pytest.mark.parametrize("profile", [
    patterns.v_profile(0.02, 0.01), patterns.u_profile(0.02, 0.01, 5),
    patterns.square_profile(0.02, 0.01), patterns.ridge_profile(0.02, 0.003),
    patterns.asymmetric_profile(0.02, 0.01, 0.2),
])
def test_profiles_are_valid_and_span_width(stage, profile):
    define_profile(stage, "/p", profile)  # validates endpoints, order, finiteness
    np.testing.assert_allclose(profile[[0, -1], 0], [-0.01, 0.01])


def test_profile_shapes():
    u = patterns.u_profile(2.0, 1.0, n=6)
    assert len(u) == 7 and np.all(u[1:-1, 1] < 0) and u[3, 1] == -1.0
    square = patterns.square_profile(2.0, 1.0)
    assert square[0, 0] == square[1, 0] and square[2, 0] == square[3, 0]
    assert patterns.ridge_profile(2.0, 0.5)[1, 1] == 0.5
    assert patterns.v_profile(2.0, 1.0)[1].tolist() == [0.0, -1.0]
    assert patterns.asymmetric_profile(2.0, 1.0, apex=0.25)[1].tolist() == [-0.5, -1.0]
    with pytest.raises(ValueError, match="width must be > 0"):
        patterns.v_profile(0.0, 1.0)
    with pytest.raises(ValueError, match="apex"):
        patterns.asymmetric_profile(1.0, 1.0, apex=1.0)


# ---------------------------------------------------------------- authoring

@pytest.mark.parametrize("pattern", [patterns.circles(3, 0.1, 0.3), patterns.tiles(3, 3, 0.5),
                                     patterns.scratches(4, seed=0), patterns.parallel(5, 45)])
def test_author_pattern(stage, pattern):
    [prim] = patterns.author_pattern(stage, "/Grooves/g", pattern, patterns.v_profile(0.02, 0.01))
    assert prim.GetAttribute("type").Get() == pattern.type
    assert prim.GetAttribute("wrap").Get() == pattern.wrap
    assert list(prim.GetAttribute("curveVertexCounts").Get()) == [len(p) for p in pattern.paths]
    np.testing.assert_allclose(np.array(prim.GetAttribute("points").Get()),
                               np.concatenate(pattern.paths), atol=1e-6)
    profile = stage.GetPrimAtPath("/Grooves/gProfile")
    assert prim.GetRelationship("profiles").GetTargets() == [profile.GetPath()]
    # The pattern's paths are accepted as they are by define_groove_set.
    define_groove_set(stage, "/Grooves/again", pattern.paths, [profile], type=pattern.type,
                      wrap=pattern.wrap)
