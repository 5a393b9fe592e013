"""Simulate only the effects a scene calls for: the work counters prove that
no masking, shadowing, peak or oversampling work is done where the scene
does not need it, and that switching an effect off changes the image."""
import numpy as np
import pytest

from furrow import patterns
from grooves.scenes import grooved_plane, render_stats

V = patterns.v_profile(0.02, 0.01)       # walls at 45 degrees
RIDGE = patterns.ridge_profile(0.02, 0.01)
FLAT = np.array([(-0.01, 0.0), (0.0, 0.0), (0.01, 0.0)])


def _render(tmp_path, profile, res=(64, 64), **scene):
    """(image, stats) of grooved_plane(profile, **scene), each in a stage of its own."""
    path = tmp_path / f"s{len(list(tmp_path.glob('*.usda')))}.usda"
    grooved_plane(path, profile, **scene)
    return render_stats(path, res=res)


def test_no_light_above_the_surface_means_no_shadowing_work(tmp_path):
    img, st = _render(tmp_path, V, light_elev=-20.0, view_tilt_deg=50.0)
    c = st["counters"]
    assert c["footprints_with_grooves"] > 0
    assert c["shadow_sweeps"] == 0 and c["shadow_rays"] == 0
    assert (img[..., :3] == 0).all()


def test_no_lights_at_all_gets_the_camera_headlight(tmp_path):
    # A stage without lights is lit as usdrecord lights it (issue 11): one
    # headlight, which the effect plan counts; its reason names the lights.
    img, st = _render(tmp_path, V, lights=False)
    assert "the scene has 1 light" in st["effects"]["shadowing"]["reason"]  # one grammar
    assert img[..., :3].max() > 0


def test_light_that_cannot_cast_a_shadow_into_v_grooves(tmp_path):
    # A light 70 degrees up in the cross-section plane is steeper than the
    # 45 degree walls: no facet can shadow another, so no sweep is done.
    _, st = _render(tmp_path, V, light_elev=70.0, light_azim=90.0)
    assert st["counters"]["footprints_with_grooves"] > 0
    assert st["counters"]["shadow_sweeps"] == 0
    _, st = _render(tmp_path, V, light_elev=20.0, light_azim=90.0)
    assert st["counters"]["shadow_sweeps"] > 0


def test_overhead_view_does_no_masking_work(tmp_path):
    _, st = _render(tmp_path, V, view_tilt_deg=0.0)
    assert st["counters"]["masking_sweeps"] == 0
    _, st = _render(tmp_path, V, view_tilt_deg=60.0)
    assert st["counters"]["masking_sweeps"] > 0


def test_profiles_without_peaks_do_no_peak_enlargement(tmp_path):
    _, st = _render(tmp_path, V, view_tilt_deg=40.0)
    assert st["counters"]["peak_enlargements"] == 0
    assert not st["effects"]["peaks"]["enabled"]
    _, st = _render(tmp_path, RIDGE, view_tilt_deg=40.0)
    assert st["counters"]["peak_enlargements"] > 0
    assert st["effects"]["peaks"]["enabled"]


def test_flat_profiles_need_neither_masking_nor_shadowing(tmp_path):
    img, st = _render(tmp_path, FLAT, view_tilt_deg=60.0, light_elev=10.0)
    assert not st["effects"]["masking"]["enabled"]
    assert not st["effects"]["shadowing"]["enabled"]
    assert st["counters"]["masking_sweeps"] == 0 and st["counters"]["shadow_sweeps"] == 0


def test_footprints_away_from_grooves_do_no_groove_work(tmp_path):
    paths = [np.array([(0.45, -0.1), (0.45, 1.1)])]  # one groove, left of centre
    _, st = _render(tmp_path, V, paths=paths)
    c = st["counters"]
    assert c["footprints_shaded"] == 64 * 64
    assert 0 < c["footprints_with_grooves"] < 0.1 * c["footprints_shaded"]


def test_straight_grooves_are_never_oversampled(tmp_path):
    _, st = _render(tmp_path, V)
    assert st["counters"]["oversampled_footprints"] == 0
    assert not st["effects"]["oversampling"]["enabled"]


def test_tight_curves_are_oversampled(tmp_path):
    rings = patterns.circles(3, 0.01, 0.03)  # radius comparable to a pixel
    _, st = _render(tmp_path, patterns.v_profile(0.004, 0.002), paths=rings.paths,
                    curve=rings.type, wrap=rings.wrap, res=(128, 128))
    assert st["effects"]["oversampling"]["enabled"]
    assert st["counters"]["oversampled_footprints"] > 0
    assert st["counters"]["sub_footprints"] >= 4 * st["counters"]["oversampled_footprints"]


@pytest.mark.parametrize("effect,counter", [("masking", "masking_sweeps"),
                                            ("shadowing", "shadow_sweeps")])
def test_switching_an_effect_off_changes_the_image_and_skips_its_work(tmp_path, effect, counter):
    # Square grooves: their walls hide part of the floor from the viewer
    # (tilted towards +u) and, on the other side, from the light (towards -u).
    grooved_plane(tmp_path / "s.usda", patterns.square_profile(0.02, 0.01), view_tilt_deg=40.0,
                  light_elev=60.0, light_azim=270.0)
    on, st_on = render_stats(tmp_path / "s.usda")
    off, st_off = render_stats(tmp_path / "s.usda", effects={effect: False})
    assert st_on["counters"][counter] > 0 and st_off["counters"][counter] == 0
    assert not st_off["effects"][effect]["enabled"]
    assert "switched off" in st_off["effects"][effect]["reason"]
    assert np.abs(on - off).max() > 1e-3
