"""Issue 9: intersections and ends (paper section 5).

Three independent references:
* per footprint, the brute-force ray marcher of tests/kernel/brute_section5
  (the heightfield of docs/grooves.md evaluated from its definition, one
  view ray per sample of a dense grid, a shadow march per light): the
  kernel's sum_i r_lit_i max(0, N_i . L) against the footprint mean of
  lit * max(0, N . L);
* per image, the geometry method (the same surface as triangles, ray traced
  with 256 strata per pixel) against the grooves method at 1 spp: relative
  RMSE over the covered pixels, orthographic views in and out of the
  crossing planes, grazing ones included;
* the hard cases of acceptance 4, finite, bounded and against the
  geometry method.
"""
import numpy as np
import pytest

from furrow.bench import errors
from furrow.render import RenderRequest, render
from grooves.scenes import grooved_plane
from kernel import brute_section5 as bs
from stability import kit

V = np.array([(-0.05, 0.0), (0.0, -0.04), (0.05, 0.0)])
BOX = np.array([(-0.04, 0.0), (-0.04, -0.03), (0.04, -0.03), (0.04, 0.0)])
SHALLOW = np.array([(-0.03, 0.0), (0.0, -0.012), (0.03, 0.0)])

LAYOUTS = {
    "cross": [[(0.5, -0.1), (0.5, 1.1)], [(-0.1, 0.5), (1.1, 0.5)]],
    "tee": [[(0.5, -0.1), (0.5, 1.1)], [(-0.1, 0.5), (0.5, 0.5)]],
    "corner": [[(0.5, -0.1), (0.5, 0.5), (1.1, 0.5)]],
    "end": [[(0.5, -0.1), (0.5, 0.5)]],
    "oblique": [[(0.2, -0.1), (0.8, 1.1)], [(-0.1, 0.45), (1.1, 0.6)]],
}
# (view tilt about v, light elevation, light azimuth): overhead, oblique,
# grazing view with a low light.
ANGLES = [(0.0, 60.0, 30.0), (30.0, 40.0, 120.0), (60.0, 20.0, 200.0), (75.0, 10.0, 280.0)]


def _paths(layout):
    return [np.array(p, float) for p in LAYOUTS[layout]]


def _light(elevation, azimuth):
    # stagekit's distant_light: azimuth 0 lies towards -Y, 90 towards +X.
    e, a = np.radians(elevation), np.radians(azimuth)
    return (np.cos(e) * np.sin(a), -np.cos(e) * np.cos(a), np.sin(e))


def footprint_cases(per_view, seed=3):
    """(F, A1, A2, E, L): pixel-sized footprints (0.2 / 64 across, stretched
    along the view) within 0.05 of the layouts' crossing point, per_view of
    them under each of ANGLES[1:]."""
    rng = np.random.default_rng(seed)
    h = 0.2 / 64
    for tilt, elev, azim in ANGLES[1:]:
        t = np.radians(tilt)
        E = (np.sin(t), 0.0, np.cos(t))
        L = _light(elev, azim)
        for _ in range(per_view):
            yield 0.5 + rng.uniform(-0.05, 0.05, 2), (h / np.cos(t), 0.0), (0.0, h), E, L


@pytest.mark.parametrize("layout", ["cross", "tee", "corner", "end", "oblique"])
@pytest.mark.parametrize("profile", ["v", "box"])
def test_footprints_match_brute_force(layout, profile):
    prof = {"v": V, "box": BOX}[profile]
    paths = _paths(layout)
    scene, idx = kit.Surface([prof], paths).build()
    gd = bs.surface_data([prof], paths)
    worst = 0.0
    for F, A1, A2, E, L in footprint_cases(3):
        res = kit.evaluate(scene, idx, F, A1, A2, E, [L])
        kit.check_footprint(res, 1)
        got, _ = bs.kernel_terms(res, [L])
        want, _ = bs.footprint(gd, F, A1, A2, E, [L], n=24, steps=300)
        worst = max(worst, abs(got[0] - want[0]))
    # 24 x 24 rays per footprint: the brute force itself is good to ~1/24
    # of an edge's contrast; the kernel is exact.
    assert worst < 0.03, worst


def _scene(tmp_path, layout, profile, tilt, elev, azim):
    path = tmp_path / f"{layout}-{tilt:g}-{elev:g}-{azim:g}.usda"
    grooved_plane(str(path), profile, paths=_paths(layout), view_tilt_deg=tilt, light_elev=elev,
                  light_azim=azim)
    return str(path)


def _compare(stage, res=(48, 48), spp=256, **kw):
    g = render(RenderRequest(stage=stage, outputs=[], resolution=res, **kw))
    r = render(RenderRequest(stage=stage, outputs=[], resolution=res, method="geometry",
                             spp=spp))
    img = np.asarray(g.image)
    assert np.all(np.isfinite(img))
    return errors(img, np.asarray(r.image))[0], g.stats


@pytest.mark.parametrize("layout", ["cross", "tee", "corner", "end"])
@pytest.mark.parametrize("angles", ANGLES, ids=lambda a: "view%g-light%g" % a[:2])
def test_images_match_the_geometry_method(tmp_path, layout, angles):
    """Acceptance 1 on crossing, T, corner and end layouts of V grooves (box
    grooves below): grooves at 1 spp within 1% of the geometry method."""
    err, st = _compare(_scene(tmp_path, layout, V, *angles))
    assert err < 0.01, err
    assert st["counters"]["section5_footprints"] > 0


@pytest.mark.parametrize("layout", ["cross", "end"])
def test_box_grooves_match_the_geometry_method(tmp_path, layout):
    """Vertical walls: profile walls through the crossing, end walls."""
    for angles in (ANGLES[1], ANGLES[3]):
        err, _ = _compare(_scene(tmp_path, layout, BOX, *angles))
        assert err < 0.01, (angles, err)


def _two_profile_scene(tmp_path, name, paths, profiles, indices, tilt=35.0, elev=35.0,
                       azim=140.0):
    """grooved_plane's scene with the groove set re-authored over two
    profiles (indices: per path)."""
    from pxr import Usd
    from furrow import authoring
    path = tmp_path / f"{name}.usda"
    grooved_plane(str(path), profiles[0], paths=paths, view_tilt_deg=tilt, light_elev=elev,
                  light_azim=azim)
    stage = Usd.Stage.Open(str(path))
    first = stage.GetPrimAtPath("/World/Grooves/Profile")
    second = authoring.define_profile(stage, "/World/Grooves/Second", profiles[1])
    authoring.define_groove_set(stage, "/World/Grooves/Set", paths, [first, second],
                                profile_indices=list(indices))
    stage.Save()
    return str(path)


def test_hard_cases_stay_finite_and_match_the_geometry_method(tmp_path):
    """Acceptance 4: crossings at 0.01 degrees, 20 grooves through one
    point, an end exactly at a pixel centre and exactly on another groove's
    edge, a self-intersecting loop, grazing view and light."""
    cases = {
        "shallow-crossing": [[(-0.1, 0.5), (1.1, 0.5)],
                             [(-0.1, 0.5 - 0.6 * np.tan(np.radians(0.01))),
                              (1.1, 0.5 + 0.6 * np.tan(np.radians(0.01)))]],
        "star": [[(0.5 - 0.6 * np.cos(a), 0.5 - 0.6 * np.sin(a)),
                  (0.5 + 0.6 * np.cos(a), 0.5 + 0.6 * np.sin(a))]
                 for a in np.linspace(0, np.pi, 20, endpoint=False)],
        # the camera frames u in [0.3, 0.7] over 48 pixels: 0.5 + 1/120 is
        # a pixel centre
        "end-at-pixel-centre": [[(0.5 + 1 / 120, -0.1), (0.5 + 1 / 120, 0.5 + 1 / 120)]],
        "end-on-edge": [[(-0.1, 0.5), (1.1, 0.5)], [(0.5, -0.1), (0.5, 0.45)]],
        "loop": [[(0.3, 0.3), (0.7, 0.6), (0.7, 0.3), (0.3, 0.6), (0.5, 0.75)]],
    }
    for name, paths in cases.items():
        paths = [np.array(p, float) for p in paths]
        for angles in ((35.0, 35.0, 140.0), (70.0, 8.0, 250.0)):
            path = tmp_path / f"{name}-{angles[0]:g}.usda"
            grooved_plane(str(path), SHALLOW if name == "star" else V, paths=paths,
                          view_tilt_deg=angles[0], light_elev=angles[1], light_azim=angles[2])
            err, _ = _compare(str(path), res=(32, 32))
            assert err < 0.02, (name, angles, err)


def test_t_junction_of_grooves_of_different_depths(tmp_path):
    """The deeper groove decides where they meet (the heightfield rule)."""
    paths = [np.array([(0.5, -0.1), (0.5, 1.1)]), np.array([(-0.1, 0.5), (0.5, 0.5)])]
    for order in ((0, 1), (1, 0)):
        stage = _two_profile_scene(tmp_path, f"depths{order[0]}", paths, [V, SHALLOW], order)
        err, _ = _compare(stage, res=(32, 32))
        assert err < 0.02, (order, err)


def test_a_view_along_a_groove_sees_its_end_wall():
    """Section 5 where section 4 saw an infinite groove: a box groove ending
    0.1 ahead of the footprint, seen along it from 80 degrees (a view ray
    falls 0.018 there, above the floor at 0.03), shows its end wall (N = -v,
    towards the viewer) to part of the footprint."""
    paths = [np.array([(0.5, -0.5), (0.5, 0.6)])]
    scene, idx = kit.Surface([BOX], paths).build()
    t = np.radians(80.0)
    res = kit.evaluate(scene, idx, (0.5, 0.5), (0.01, 0.0), (0.0, 0.01),
                       (0.0, -np.sin(t), np.cos(t)), [])
    kit.check_footprint(res, 0, conserving=True)
    wall = np.isclose(res["normal"][:, 1], -1.0)
    assert res["r_view"][wall].sum() > 0.01
    gd = bs.surface_data([BOX], paths)
    E = (0.0, -np.sin(t), np.cos(t))
    L = (0.0, -0.6, 0.8)
    res = kit.evaluate(scene, idx, (0.5, 0.5), (0.01, 0.0), (0.0, 0.01), E, [L])
    got, _ = bs.kernel_terms(res, [L])
    want, _ = bs.footprint(gd, (0.5, 0.5), (0.01, 0.0), (0.0, 0.01), E, [L], n=24, steps=600)
    assert abs(got[0] - want[0]) < 0.03


def test_section5_is_counted_and_switchable(tmp_path):
    """Effect selection: the polygon path only where crossings or ends are
    in reach, counted; switched off, footprints are composited as before."""
    stage = _scene(tmp_path, "cross", V, *ANGLES[1])
    on = render(RenderRequest(stage=stage, outputs=[], resolution=(32, 32))).stats
    c = on["counters"]
    assert 0 < c["section5_footprints"] < c["footprints_shaded"]
    assert c["crossings"] > 0 and c["polygon_clips"] > 0
    assert on["effects"]["intersections"]["enabled"]
    assert "1 surface has non-parallel grooves" in on["effects"]["intersections"]["reason"]
    off = render(RenderRequest(stage=stage, outputs=[], resolution=(32, 32),
                               effects={"intersections": False, "ends": False})).stats
    assert off["counters"]["section5_footprints"] == 0
    assert not off["effects"]["intersections"]["enabled"]
    parallel = _scene(tmp_path, "end", V, *ANGLES[1])
    st = render(RenderRequest(stage=parallel, outputs=[], resolution=(32, 32))).stats
    assert not st["effects"]["intersections"]["enabled"]
    assert "parallel" in st["effects"]["intersections"]["reason"]
    assert st["effects"]["ends"]["enabled"] and st["counters"]["isolated_ends"] > 0


def test_a_light_below_every_grooved_surface_reports_shadowing_off(tmp_path):
    """Issue 9, item 6: the only light is below the plane (as the camera sees
    it): no shadow work is possible, and the plan says so."""
    stage = _scene(tmp_path, "cross", V, 30.0, -20.0, 120.0)
    st = render(RenderRequest(stage=stage, outputs=[], resolution=(16, 16))).stats
    assert not st["effects"]["shadowing"]["enabled"]
    assert "every light is below" in st["effects"]["shadowing"]["reason"]
    assert st["counters"]["shadow_sweeps"] == 0 and st["counters"]["polygon_shadowings"] == 0
    above = render(RenderRequest(stage=_scene(tmp_path, "cross", V, 30.0, 20.0, 120.0),
                                 outputs=[], resolution=(16, 16))).stats
    assert above["effects"]["shadowing"]["enabled"]
    assert "1 light" in above["effects"]["shadowing"]["reason"]
