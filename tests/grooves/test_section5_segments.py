"""Paper 5.6's two-segment alternative (furrow:section5Footprint =
segments): the footprint's axes A1, A2 clipped, masked and shadowed by the
same faces as the polygon, ratios by length, combined by Jones-Perry
weighting. Against the polygon path on the layouts of test_section5: finite
and bounded everywhere, equal to it where one straight edge crosses the
footprint along an axis (analytic), and its error against the brute-force
footprint and the geometry method measured (docs/accuracy.md)."""
import numpy as np
import pytest

from furrow import _core
from furrow.render import RenderRequest, render
from grooves.test_section5 import ANGLES, V, _compare, _paths, _scene, footprint_cases
from kernel import brute_section5 as bs
from stability import kit


def _surface(layout, mode, profile=V):
    scene, idx = kit.Surface([profile], _paths(layout)).build()
    _core.set_groove_settings(scene, section5_footprint=mode)
    return scene, idx


def _both(layout, F, A1, A2, E, lights):
    out = []
    for mode in ("polygon", "segments"):
        scene, idx = _surface(layout, mode)
        out.append(kit.evaluate(scene, idx, F, A1, A2, E, lights))
    return out


def _by_facet(res):
    """(key -> r_view, r_lit) with facets named by their rounded normal."""
    out = {}
    for n, r, rl in zip(res["normal"], res["r_view"], res["r_lit"]):
        key = tuple(np.round(n, 9))
        a, b = out.get(key, (0.0, np.zeros(len(rl))))
        out[key] = (a + r, b + rl)
    return out


@pytest.mark.parametrize("layout", ["cross", "tee", "corner", "end"])
def test_segments_are_finite_bounded_and_counted(layout):
    """Footprints near the crossing / end, views from 30 to 75 degrees and
    lights down to 10: finite ratios, sum r_view <= 1, lit within visible,
    and the lit term within what the facets can reflect."""
    for F, A1, A2, E, L in footprint_cases(6, seed=7):
        poly, seg = _both(layout, F, A1, A2, E, [L])
        kit.check_footprint(seg, 1)
        if seg is None:
            assert poly is None
            continue
        assert seg["section5_segment_footprints"] == seg["section5_footprints"]
        cos = np.maximum(seg["normal"] @ (np.asarray(L) / np.linalg.norm(L)), 0.0)
        got = float(np.sum(seg["r_lit"][:, 0] * cos))
        assert 0.0 <= got <= cos.max() + 1e-12


def _assert_equal(poly, seg):
    assert poly["section5_footprints"] == 1 and seg["section5_segment_footprints"] == 1
    p, s = _by_facet(poly), _by_facet(seg)
    keys = {k for k in p if p[k][0] > 1e-14} | {k for k in s if s[k][0] > 1e-14}
    assert len(keys) == 2
    for k in keys:
        a, b = p.get(k, (0.0, np.zeros(1))), s.get(k, (0.0, np.zeros(1)))
        assert abs(a[0] - b[0]) < 1e-12, (k, a, b)
        assert np.all(np.abs(a[1] - b[1]) < 1e-12), (k, a, b)


def test_one_edge_across_an_axis_equals_the_polygon():
    """Analytic: seen head-on, a footprint inside one facet of a V groove
    over its isolated end holds one edge, the end line, parallel to A2 and
    crossing A1. Segment A1 splits as the polygon's area does (the edge is
    parallel to the parallelogram's side), A2 crosses nothing, so A1 takes
    all of the Jones-Perry weight: the two agree to rounding. The light,
    along the groove from behind its end, casts no shadow there."""
    h = 0.005
    for dv in (0.002, -0.0031, 0.0):
        poly, seg = _both("end", (0.52, 0.5 + dv), (0.0, h), (h, 0.0), (0.0, 0.0, 1.0),
                          [(0.0, -0.6, 0.8)])
        _assert_equal(poly, seg)


def test_one_groove_edge_across_an_axis_equals_the_polygon():
    """The same with the groove's outer edge (along v) crossing A1 = (h, 0)
    a little before the end, whose end wall puts the footprint on the
    section-5 path through a light towards it (no shadow reaches it)."""
    h = 0.005
    for du in (0.001, -0.002):
        poly, seg = _both("end", (0.55 + du, 0.49), (h, 0.0), (0.0, h), (0.0, 0.0, 1.0),
                          [(0.0, 0.6, 0.8)])
        _assert_equal(poly, seg)


@pytest.mark.parametrize("layout", ["cross", "corner", "oblique"])
def test_segments_combine_the_two_axes_exact_lines(layout):
    """Independent of the kernel: the result is a convex combination of the
    two axes' line integrals, each brute-forced along its axis (400 view
    rays and shadow marches). Measured worst outside [line 1, line 2]:
    3.5e-5 (corner; cross 1e-12, oblique 2e-8), where the brute force's
    own resolution is ~1/400 of an edge's contrast per edge."""
    scene, idx = _surface(layout, "segments")
    gd = bs.surface_data([V], _paths(layout))
    worst = 0.0
    for F, A1, A2, E, L in footprint_cases(1):
        res = kit.evaluate(scene, idx, F, A1, A2, E, [L])
        assert res["section5_segment_footprints"] == 1
        got = bs.kernel_terms(res, [L])[0][0]
        lines = [bs.footprint(gd, F, A, None, E, [L], n=400, steps=300)[0][0] for A in (A1, A2)]
        worst = max(worst, min(lines) - got, got - max(lines))
    assert worst < 1e-3, worst


def test_segment_renders_do_not_depend_on_the_thread_count(tmp_path):
    stage = _scene(tmp_path, "cross", V, *ANGLES[2])
    images = [render(RenderRequest(stage=stage, outputs=[], resolution=(32, 32), threads=n,
                                   section5_footprint="segments")).image for n in (1, 2)]
    assert np.array_equal(np.asarray(images[0]), np.asarray(images[1]))


@pytest.mark.parametrize("layout", ["cross", "tee", "corner", "end"])
@pytest.mark.parametrize("angles", ANGLES, ids=lambda a: "view%g-light%g" % a[:2])
def test_images_against_the_geometry_method(tmp_path, layout, angles):
    """Acceptance 1's comparison with segments (48 x 48, 1 spp against the
    geometry method at 256 spp): measured worst 1.65% relative RMSE
    (cross, view 60 degrees; polygons 0.27% there), 0.04% head-on; the
    polygon path stays the default for that reason (docs/accuracy.md)."""
    err, st = _compare(_scene(tmp_path, layout, V, *angles), section5_footprint="segments")
    assert err < (0.001 if angles[0] == 0 else 0.02), err
    assert st["counters"]["section5_segment_footprints"] == st["counters"]["section5_footprints"]
    assert st["counters"]["section5_footprints"] > 0
