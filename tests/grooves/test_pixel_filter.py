"""Pixel filters on grooved surfaces (grooves/filtered_measure.h): the
kernel's facet ratios under each filter against brute-force integration
of the separable 2-D filter over the footprint, normalisation, and the
spp-1 analytic footprint against the converged image of many strata."""
import math

import numpy as np
import pytest

from furrow import _core, patterns
from furrow.delegate import SceneDelegate
from furrow.stage_io import open_stage
from grooves.scenes import grooved_plane
from kernel.test_filtered_measure import density

NAMES = ("box", "tent", "gaussian", "blackman-harris")
DOWN = [0.0, 0.0, 1.0]


def one_groove(profile):
    scene = _core.Scene()
    prof = np.asarray(profile, float)
    _core.add_groove_surface(
        scene, prof, [len(prof)], np.full(len(prof) - 1, -1, np.int32),
        np.array([(0.5, 0.0), (0.5, 1.0)]), [2], np.zeros(1, np.int32), np.ones(2),
        np.zeros(1, np.int32), np.zeros(1, np.int32))
    return scene


def brute_share(name, F, A1, A2, lo, hi, n=1500):
    """The filter's mass of the footprint F + x A1 + y A2 whose u lies in
    [lo, hi]: a midpoint grid over (x, y) in [-1, 1]^2."""
    t = (np.arange(n) + 0.5) / n * 2 - 1
    w = density(name, t) * (2.0 / n)
    x, y = np.meshgrid(t, t, indexing="ij")
    u = F[0] + x * A1[0] + y * A2[0]
    inside = (u >= lo) & (u <= hi)
    return float(np.sum(np.outer(w, w) * inside))


@pytest.mark.parametrize("name", NAMES)
def test_groove_edges_give_the_filters_step_response(name):
    """Seen from above, a V groove's two facets are the strips
    [0.49, 0.5] and [0.5, 0.51] of u: their ratios are the filter's mass
    over each strip, its integrated step response at their edges."""
    scene = one_groove(patterns.v_profile(0.02, 0.01))
    F, A1, A2 = [0.497, 0.5], [0.006, 0.004], [-0.003, 0.007]
    r = _core.evaluate_footprint(scene, 0, F, A1, A2, DOWN, [], filter=name)
    groove = ~r["ground"]
    got = sorted(r["r_view"][groove])
    want = sorted([brute_share(name, F, A1, A2, 0.49, 0.5),
                   brute_share(name, F, A1, A2, 0.5, 0.51)])
    assert np.allclose(got, want, atol=2e-3 / 1500 * 10), (got, want)
    assert r["r_view"].sum() == pytest.approx(1.0, abs=1e-12)


@pytest.mark.parametrize("name", NAMES)
def test_ratios_are_normalised_under_every_filter(name):
    """A constant image stays constant: the facets' ratios sum to 1 for a
    footprint seen obliquely, masked, over several grooves."""
    scene = _core.Scene()
    prof = np.asarray(patterns.v_profile(0.02, 0.01), float)
    xs = [0.48, 0.5, 0.52]
    _core.add_groove_surface(
        scene, prof, [3], np.full(2, -1, np.int32),
        np.array([p for x in xs for p in ((x, 0.0), (x, 1.0))]), [2] * 3,
        np.zeros(3, np.int32), np.ones(6), np.zeros(3, np.int32), np.zeros(3, np.int32))
    E = [math.sin(0.6), 0.0, math.cos(0.6)]
    r = _core.evaluate_footprint(scene, 0, [0.503, 0.5], [0.02, 0.005], [-0.004, 0.015], E, [],
                                 filter=name)
    assert r["r_view"].sum() == pytest.approx(1.0, abs=1e-12)


def _scene(tmp_path, angle):
    paths = [np.array(p) for p in patterns.parallel(60, angle_deg=angle).paths]
    grooved_plane(tmp_path / "s.usda", patterns.v_profile(0.006, 0.004), paths=paths,
                  view_tilt_deg=20.0, light_elev=35.0)
    return SceneDelegate(open_stage(tmp_path / "s.usda")).translate(resolution=(48, 48))


def _render(sc, spp, name, threads=2):
    return _core.render(sc.core, 48, 48, spp=spp, threads=threads, filter=name)[0]


@pytest.mark.parametrize("name", ("tent", "gaussian", "blackman-harris"))
def test_analytic_footprint_matches_many_strata(tmp_path, name):
    """At spp 1 the kernel weighs the whole support by the filter; at spp
    400 each stratum holds 1/400 of the filter's mass and is uniform: the
    two converge to the same filtered image."""
    sc = _scene(tmp_path, 57.0)
    one = _render(sc, 1, name)[..., :3]
    many = _render(sc, 400, name)[..., :3]
    err = np.sqrt(np.mean((one - many) ** 2)) / np.sqrt(np.mean(many ** 2))
    assert err < 0.01, err
    box = _render(sc, 1, "box")[..., :3]
    assert not np.allclose(one, box, rtol=1e-3)  # the filter did something


@pytest.mark.parametrize("name,spp", [("tent", 1), ("gaussian", 4), ("blackman-harris", 1)])
def test_same_image_for_any_thread_count(tmp_path, name, spp):
    sc = _scene(tmp_path, 57.0)
    assert np.array_equal(_render(sc, spp, name, threads=1), _render(sc, spp, name, threads=2))


def _by_facet(r, weight=1.0, into=None):
    """r_view summed per (ground, normal) of an evaluate_footprint result."""
    into = {} if into is None else into
    if r is None:
        return into
    for g, n, v in zip(r["ground"], np.round(r["normal"], 6), r["r_view"]):
        key = (bool(g), tuple(n))
        into[key] = into.get(key, 0.0) + weight * v
    return into


@pytest.mark.slow
@pytest.mark.parametrize("name", ("tent", "gaussian"))
def test_crossing_footprint_under_a_filter(name):
    """Section 5's polygons measure areas, so a crossing under a filter is
    split into 4 x 4 uniform cells weighed by the filter's exact mass: it
    stays normalised and converges to the same split into 32 x 32 cells
    (each a box footprint of the polygon path), within the 4 x 4 midpoint
    rule's error (measured 0.021 of the footprint for the tent here)."""
    scene = _core.Scene()
    prof = np.asarray(patterns.v_profile(0.02, 0.01), float)
    _core.add_groove_surface(
        scene, prof, [3], np.full(2, -1, np.int32),
        np.array([(0.5, 0.0), (0.5, 1.0), (0.0, 0.5), (1.0, 0.5)]), [2, 2],
        np.zeros(2, np.int32), np.ones(4), np.zeros(2, np.int32), np.zeros(2, np.int32))
    F, A1, A2 = np.array([0.503, 0.498]), np.array([0.012, 0.002]), np.array([-0.003, 0.01])
    r = _core.evaluate_footprint(scene, 0, F, A1, A2, DOWN, [], filter=name)
    assert r["r_view"].sum() == pytest.approx(1.0, abs=1e-9)
    got = _by_facet(r)
    k = 32
    edges = np.linspace(-1, 1, k + 1)
    mass = np.diff(_core.kernel.filter_profile(name, 0, edges)[1])
    ref = {}
    for j in range(k):
        for i in range(k):
            c = F + A1 * (edges[i] + 1 / k) + A2 * (edges[j] + 1 / k)
            sub = _core.evaluate_footprint(scene, 0, c, A1 / k, A2 / k, DOWN, [])
            if sub is None:
                ref[(True, (0.0, 0.0, 1.0))] = ref.get((True, (0.0, 0.0, 1.0)), 0) + mass[i] * mass[j]
            _by_facet(sub, mass[i] * mass[j], ref)
    assert set(got) == set(ref)
    err = max(abs(got[key] - ref[key]) for key in ref)
    assert err < 0.03, (err, got, ref)
    box = _by_facet(_core.evaluate_footprint(scene, 0, F, A1, A2, DOWN, []))
    assert max(abs(box[key] - ref[key]) for key in ref) > err  # the filter mattered


def test_a_region_is_bit_identical_to_the_whole_image(tmp_path):
    """Farm buckets and data windows: the wider filter's coverage edges
    (neighbours within 2 pixels for Blackman-Harris) read the same centres."""
    sc = _scene(tmp_path, 57.0)
    whole = _core.render(sc.core, 48, 48, threads=2, filter="blackman-harris")[0]
    part = _core.render(sc.core, 48, 48, threads=2, filter="blackman-harris",
                        region=(5, 10, 40, 30))[0]
    assert np.array_equal(part, whole[10:30, 5:40])
