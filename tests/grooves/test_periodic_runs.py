"""Bounded cost per footprint: a uniform array's copies in a footprint are
integrated once per period (periodic_run.h) and must give what the
copy-by-copy path gives (set_groove_settings(periodic_runs=False), the
exact reference of section 4) over random profiles (V, W, with peaks,
wider than the pitch), pitches, array directions, footprints (inside the
run, over its ends), views (grazing included) and lights (below the
surface included), both footprint filters. The closed-form weight of
the shifted periods is checked against a brute-force sum."""
import math

import numpy as np
import pytest

from furrow import _core

K = _core.kernel


def _surface(profile, count, pitch, direction, template, scales=None, profiles=None,
             repeat=False):
    scene = _core.Scene()
    profile = np.asarray(profile, float)
    extra = [] if profiles is None else [np.asarray(p, float) for p in profiles]
    points = np.vstack([profile] + extra)
    counts = np.array([len(profile)] + [len(p) for p in extra], np.int32)
    surface = _core.add_groove_surface(
        scene, points, counts, np.full(int(counts.sum() - len(counts)), -1, np.int32),
        np.asarray(template, float), np.array([2], np.int32), np.zeros(1, np.int32), np.ones(2),
        np.zeros(1, np.int32), np.zeros(1, np.int32), repeat=repeat,
        array_templates=np.zeros(1, np.int32),
        array_counts=np.array([count], np.int32), array_directions=np.array([direction], float),
        array_pitches=np.array([pitch]), array_phases=np.zeros(1),
        copy_scales=np.ones(count) if scales is None else np.asarray(scales, float),
        copy_profiles=np.zeros(count, np.int32) if profiles is None else
        np.asarray([i % (1 + len(extra)) for i in range(count)], np.int32))
    return scene, surface


def _direction(rng, max_deg):
    th, ph = math.radians(rng.uniform(0, max_deg)), rng.uniform(0, 2 * math.pi)
    return [math.sin(th) * math.cos(ph), math.sin(th) * math.sin(ph), math.cos(th)]


def _random_profile(rng, width):
    """A profile of 2-5 interior points across [-width/2, width/2]: V, W,
    with or without a peak above the ground."""
    n = int(rng.integers(1, 5))
    b = np.sort(rng.uniform(-width / 2, width / 2, n))
    w = -rng.uniform(0.05, 0.6, n) * width
    if rng.random() < 0.3:
        w[int(rng.integers(n))] = rng.uniform(0.02, 0.2) * width  # a peak
    return [(-width / 2, 0.0)] + list(zip(b, w)) + [(width / 2, 0.0)]


def _by_facet(d):
    """Contributions summed per (ground, normal): the two paths merge
    facets in different orders, never differently."""
    out = {}
    for n, rv, rl, g in zip(d["normal"], d["r_view"], d["r_lit"], d["ground"]):
        k = (bool(g),) + tuple(np.round(n, 8))
        out[k] = out.get(k, 0) + np.concatenate([[rv], rl])
    return out


def _compare(scene, surface, F, A1, A2, E, L):
    got = []
    for periodic in (True, False):
        _core.set_groove_settings(scene, periodic_runs=periodic, footprint_filter=FILTER[0])
        got.append(_core.evaluate_footprint(scene, surface, F, A1, A2, E, L))
    fast, ref = got
    if ref is None:
        assert fast is None
        return 0, 0.0
    a, b = _by_facet(fast), _by_facet(ref)
    assert set(a) == set(b)
    scale = max(1.0, max(float(np.abs(v).max()) for v in b.values()))
    err = max(float(np.abs(a[k] - b[k]).max()) for k in a) / scale
    return fast["periodic_runs"], err


FILTER = ["parallelogram"]


@pytest.mark.parametrize("filt", ["parallelogram", "largestAxis"])
def test_periodic_run_matches_copy_by_copy(filt):
    FILTER[0] = filt
    rng = np.random.default_rng(14)
    runs, worst = 0, 0.0
    for trial in range(300):
        count = int(rng.integers(40, 600))
        pitch = 1.0 / count * rng.uniform(0.5, 1.0)
        width = pitch * rng.uniform(0.3, 1.6)  # wider than the pitch: overlapping copies
        ang = rng.uniform(-0.6, 0.6)  # the copies' direction, oblique to the grooves
        direction = [math.cos(ang), math.sin(ang)]
        scene, surface = _surface(_random_profile(rng, width), count, pitch, direction,
                                  [(0.0, -0.5), (0.0, 1.5)])
        span = pitch * count * math.cos(ang)
        g = rng.uniform(5, 300) * pitch
        # Centres over the run, its ends and beyond them.
        F = [rng.uniform(-0.1, 1.1) * span, rng.uniform(0.2, 0.8)]
        A1 = [g * rng.uniform(0.3, 1.0), rng.uniform(-3, 3) * pitch]
        A2 = [g * rng.uniform(-0.3, 0.3), rng.uniform(0.5, 4) * pitch]
        E = _direction(rng, 89.5 if trial % 10 == 0 else 80)  # grazing, sometimes
        L = [_direction(rng, 88), [0.3, 0.2, -0.9]]  # the second one below the surface
        r, err = _compare(scene, surface, F, A1, A2, E, L)
        runs += r
        worst = max(worst, err)
    assert runs > 40  # the shortcut engaged
    assert worst < 1e-12, worst


@pytest.mark.parametrize("template", [[(0.0, 0.0), (0.0, 1.0)], [(0.1, 0.2), (0.3, 0.7)],
                                      [(0.0, -0.2), (0.0, 1.3)]])
def test_periodic_run_with_repeat_matches_copy_by_copy(template):
    """uvWrap = repeat: copies found in the neighbouring tiles too; a run only
    where no copy can be met in two tiles (a tile-long groove along an axis,
    or a short one), else copy by copy (the 1.5-tile groove)."""
    FILTER[0] = "parallelogram"
    rng = np.random.default_rng(8)
    runs, worst = 0, 0.0
    for _ in range(60):
        count = int(rng.integers(100, 400))
        pitch = 1.0 / count
        scene, surface = _surface(_random_profile(rng, pitch * rng.uniform(0.3, 1.2)), count,
                                  pitch, [1.0, 0.0], template, repeat=True)
        g = rng.uniform(10, 60) * pitch
        F = [rng.uniform(-1.2, 1.2), rng.uniform(-1.0, 2.0)]  # other tiles, their edges
        r, err = _compare(scene, surface, F, [g, 0.0], [0.0, 2 * pitch], _direction(rng, 75),
                          [_direction(rng, 75)])
        runs += r
        worst = max(worst, err)
    assert worst < 1e-12, worst
    assert (runs == 0) == (template[1][1] - template[0][1] > 1)


def test_run_broken_by_a_copy_scale_or_profile_stays_exact():
    """Per-copy scales or profiles that differ: the array is not uniform,
    every copy is evaluated on its own (no run), the same result."""
    FILTER[0] = "parallelogram"
    rng = np.random.default_rng(3)
    count, pitch = 200, 1 / 200
    v = [(-pitch / 4, 0.0), (0.0, -pitch / 4), (pitch / 4, 0.0)]
    scales = np.ones(count)
    scales[100] = 0.5
    for kw in ({"scales": scales}, {"profiles": [[(-pitch / 3, 0.0), (0, -pitch / 8),
                                                  (pitch / 3, 0.0)]]}):
        scene, surface = _surface(v, count, pitch, [1.0, 0.0], [(0.0, 0.0), (0.0, 1.0)], **kw)
        for _ in range(10):
            F = [rng.uniform(0.3, 0.7), 0.5]
            r, err = _compare(scene, surface, F, [40 * pitch, 0], [0, 2 * pitch],
                              _direction(rng, 70), [_direction(rng, 70)])
            assert r == 0 and err == 0.0


def test_cost_does_not_grow_with_the_copies():
    """The same work (facets on the sections, sweeps) for 20 or 2000 copies
    in the footprint: the interior is weighed in closed form."""
    pitch = 1 / 4096
    scene, surface = _surface([(-pitch / 4, 0.0), (0.0, -pitch / 4), (pitch / 4, 0.0)], 4096,
                              pitch, [1.0, 0.0], [(pitch / 2, 0.0), (pitch / 2, 1.0)])
    _core.set_groove_settings(scene)
    E, L = [math.sin(1.0), 0.0, math.cos(1.0)], [[-0.7, 0.0, 0.71]]
    work = []
    for g in (20, 2000):
        d = _core.evaluate_footprint(scene, surface, [0.5, 0.5], [0.5 * g * pitch, 0],
                                     [0, pitch], E, L)
        assert d["periodic_runs"] == 1 and d["grooves_found"] >= g
        work.append((len(d["r_view"]), d["masking_sweeps"], d["shadow_sweeps"]))
    assert work[0] == work[1]


def _trapezoid_cdf(x, a, b):
    """The projected box filter's CDF, U(-a, a) + U(-b, b), by inclusion-
    exclusion over the rectangle's corners (independent of the kernel's
    piecewise form): the area of {u + v <= x} over 4ab."""
    g = lambda y: np.maximum(y, 0.0) ** 2 / 2
    return (g(x + a + b) - g(x - a + b) - g(x + a - b) + g(x - a - b)) / (4 * a * b)


@pytest.mark.parametrize("trapezoid", [False, True])
def test_periodic_measure_is_the_sum_over_shifts(trapezoid):
    rng = np.random.default_rng(5)
    for _ in range(60):
        a, b = rng.uniform(0.1, 1.0), rng.uniform(0.05, 1.0)
        s1 = a + b if trapezoid else rng.uniform(0.2, 1.5)
        s0 = -s1
        P = rng.uniform(0.002, 0.2)
        x0 = rng.uniform(-2.5, 0.5)
        x1 = x0 + rng.uniform(0.0, 1.2) * P
        count = int(rng.integers(1, 3000))
        lo, hi = x0 + P * np.arange(count), x1 + P * np.arange(count)
        lo, hi = np.maximum(lo, s0), np.minimum(hi, s1)
        keep = hi > lo
        if trapezoid:
            brute = np.sum(_trapezoid_cdf(hi[keep], a, b) - _trapezoid_cdf(lo[keep], a, b))
        else:
            brute = np.sum(hi[keep] - lo[keep]) / (s1 - s0)
        got = K.periodic_measure(x0, x1, P, count, s0, s1, a, b, trapezoid)
        assert got == pytest.approx(brute, rel=1e-10, abs=1e-12)


@pytest.mark.parametrize("name", ["tent", "gaussian", "blackman-harris"])
def test_a_pixel_filter_weighs_a_run_copy_by_copy(name):
    """periodicMeasure is the box filter's closed form: under another pixel
    filter a run is expanded, and the result is the copy-by-copy one."""
    rng = np.random.default_rng(7)
    count, pitch = 400, 1.0 / 400
    scene, surface = _surface(_random_profile(rng, 0.8 * pitch), count, pitch, [1.0, 0.0],
                              [(0.0, -0.5), (0.0, 1.5)])
    F, A1, A2 = [0.5, 0.5], [60 * pitch, 0.0], [0.0, 2 * pitch]
    E, L = _direction(rng, 60), [_direction(rng, 45)]
    got = []
    for periodic in (True, False):
        _core.set_groove_settings(scene, periodic_runs=periodic)
        got.append(_core.evaluate_footprint(scene, surface, F, A1, A2, E, L, filter=name))
    assert got[0]["periodic_runs"] == 0
    a, b = _by_facet(got[0]), _by_facet(got[1])
    assert set(a) == set(b) and all(np.array_equal(a[k], b[k]) for k in a)
    _core.set_groove_settings(scene)
    box = _core.evaluate_footprint(scene, surface, F, A1, A2, E, L)
    assert box["periodic_runs"] == 1  # the same footprint takes the shortcut under the box
