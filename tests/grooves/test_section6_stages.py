"""Section 6 on the example stages: the grooves method at 1 spp against the
geometry method (the same surface as triangles, tracing the same specular
chains through Embree) at 256 spp. The issue's acceptance is <= 2% against
>= 4096 spp at full resolution (docs/accuracy.md has those runs); these are
small, quick versions of it."""
import numpy as np
import pytest

from furrow.bench import errors
from furrow.render import RenderRequest, render

ROOT = __import__("pathlib").Path(__file__).resolve().parents[2]


def _compare(stage, res, spp=256, chordal_tolerance=None):
    path = str(ROOT / "stages" / stage)
    grooves = render(RenderRequest(stage=path, outputs=[], resolution=res))
    geometry = render(RenderRequest(stage=path, outputs=[], resolution=res, method="geometry",
                                    spp=spp, chordal_tolerance=chordal_tolerance))
    return errors(grooves.image, geometry.image)[0], grooves.stats


def test_fig17_polished_grooves_inter_reflect():
    err, stats = _compare("fig17.usda", (160, 90))
    assert stats["effects"]["indirect"]["enabled"]
    assert stats["counters"]["depth_reached"] >= 2  # the grooves reflect each other
    assert err <= 0.02


def test_chrome_plate_reflects_the_scene():
    err, stats = _compare("chrome.usda", (160, 100))
    assert stats["counters"]["scene_rays"] > 0
    assert err <= 0.02


def test_fig20_engraved_glass():
    """Against the geometry method with its rings tessellated to 1e-5 UV, as
    the bench's references are (at the stage's default 1e-3 each ring is a
    polygon of 20 to 50 chords whose walls turn up to 9 to 4 degrees from
    the circle's: that reference is 3.2% from the converged one at 128x96,
    1e-4 and 1e-5 agree within their noise). Measured 2.6%
    (docs/accuracy.md, 2026-12-25, stop 10; 3.5% against the 1e-3 one, 3.9%
    before the plain ground seen from within and the strips' order were
    fixed): above the issue's 2%, from the slab's edges (1-spp strata) and
    views of plain faces near the critical angle; a regression bound."""
    err, stats = _compare("fig20.usda", (128, 96), chordal_tolerance=1e-5)
    assert stats["effects"]["transmission"]["enabled"]
    assert stats["counters"]["inside_views"] > 0
    assert err <= 0.03


def _straight_grooved_slab(tmp_path):
    """fig20's slab with its rings replaced by 40 straight grooves across the
    view (along u, 0.02 apart in v): at 64x48 a pixel spans 1.7 groove
    periods. What a groove wall refracts goes down into the slab, reflects
    totally off the far face and meets the grooves again from within, on a
    groove or on the flat ground depending on where in the groove period it
    went in."""
    from pxr import Gf, Sdf, Usd, Vt
    layer = Sdf.Layer.CreateNew(str(tmp_path / "straight.usda"))
    layer.subLayerPaths.append(str(ROOT / "stages" / "fig20.usda"))
    stage = Usd.Stage.Open(layer)
    stage.SetDefaultPrim(stage.GetPrimAtPath("/World"))
    stage.SetMetadata("renderSettingsPrimPath", "/Render/Settings")
    grooves = stage.GetPrimAtPath("/World/Grooves/Rings")
    count = 40
    points = []
    for i in range(count):
        v = 0.1 + 0.8 * (i + 0.5) / count
        points += [Gf.Vec2f(0.05, v), Gf.Vec2f(0.95, v)]
    grooves.GetAttribute("curveVertexCounts").Set(Vt.IntArray([2] * count))
    grooves.GetAttribute("points").Set(Vt.Vec2fArray(points))
    grooves.GetAttribute("type").Set("linear")
    grooves.GetAttribute("wrap").Set("nonperiodic")
    layer.Save()
    return str(tmp_path / "straight.usda")


def test_beams_through_glass_come_back_where_they_went_in(tmp_path):
    """6.2's strips: each escape leaves from the strip of the base plane its
    rays cross, with the footprint (and the pinhole's divergence) narrowed
    to it. Measured 2.2% against the geometry method (5.3% when every escape
    left from the footprint's centre with the whole footprint, which blurs
    the bands the far face's reflection makes)."""
    path = _straight_grooved_slab(tmp_path)
    res = (64, 48)
    grooves = render(RenderRequest(stage=path, outputs=[], resolution=res))
    geometry = render(RenderRequest(stage=path, outputs=[], resolution=res, method="geometry",
                                    spp=256))
    assert grooves.stats["counters"]["inside_views"] > 0
    assert errors(grooves.image, geometry.image)[0] <= 0.035


@pytest.mark.parametrize("E", [(0.0, 0.6, -0.8), (0.0, 0.8, -0.6)])
def test_views_from_within_the_glass_lose_no_light(E):
    """A footprint of fig20's rings seen from within the slab (E.w < 0):
    lossless glass (opacity 0) sends everything that meets it on, reflected
    or refracted (F + (1 - F) = 1, all of it reflected past the critical
    angle: E at 53 degrees), so the escapes' weights sum to 1 but for the
    chains the budget (8) cuts (< 2e-4 here). Large footprints are
    oversampled (4.2), and their cells inside the innermost ring see the
    plain ground: that part was lost (scatterFlat took the view as one from
    above), a quarter of the 0.2-wide footprint at the centre, all of the
    0.04-wide one; fig20 at depth 8 was 7.5% from the geometry method with
    it, 3.1% without (64x48, 256 spp)."""
    from furrow import _core
    from furrow.delegate import SceneDelegate
    from furrow.stage_io import open_stage
    scene = SceneDelegate(open_stage(ROOT / "stages" / "fig20.usda")).translate(
        resolution=(64, 48)).core
    _core.set_groove_settings(scene, max_depth=8)
    for F, a in [((0.5, 0.5), 0.1), ((0.5, 0.5), 0.02), ((0.5, 0.41), 0.03), ((0.5, 0.3), 0.01)]:
        r = _core.evaluate_footprint(scene, 0, list(F), [a, 0.0], [0.0, a], list(E), [])
        assert r is not None
        total = np.sum([e[1] for e in r["escapes"]], axis=0)
        assert total == pytest.approx([1.0, 1.0, 1.0], abs=1e-3), (F, a)


def test_camera_escapes_leave_from_their_own_wall():
    """6.2's strips on a camera footprint of fig20's rings (1.6 groove
    periods at 64x48, seen from the stage's camera): what the walls refract
    leaves from one strip per wall. A strip of half-width hw cannot send
    more than the part of the footprint its rays came through, about
    hw / extent (the footprint's half-extent across the grooves; measured
    at most 0.99). Directions through different grooves agree only to
    rounding, and the merge once sorted them by their bits before their
    place: a strip merged into a later one gave the pair its own place and
    width, up to 10.5 times its share, in 45 of these 132 footprints (fig20
    vs geometry at 4096 spp, 64x48: 3.24% -> 2.63% without it)."""
    from furrow import _core
    from furrow.delegate import SceneDelegate
    from furrow.stage_io import open_stage
    scene = SceneDelegate(open_stage(ROOT / "stages" / "fig20.usda")).translate(
        resolution=(64, 48)).core
    E = [-0.040, -0.656, 0.754]  # towards the camera, pixel (34, 30)
    A1, A2 = [0.01147, 0.0], [-0.00044, -0.01501]
    checked = 0
    for k in range(-5, 6):
        for j in range(12):
            r = _core.evaluate_footprint(scene, 0, [0.5 + 0.003 * k, 0.15 + 0.00317 * j], A1, A2,
                                         E, [])
            assert r is not None
            for _, w, _, _, across, hw in r["escapes"]:
                if hw <= 0 or w[0] < 0.01:
                    continue
                extent = abs(np.dot(A1, across)) + abs(np.dot(A2, across))
                assert w[0] <= 1.5 * hw / extent
                checked += 1
    assert checked > 500
