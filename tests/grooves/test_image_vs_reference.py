"""Issue 3, acceptance 1: straight parallel grooves under an orthographic
camera and a distant light, both in the cross-section plane, reduce to a 2-D
problem. Each image column is compared with an exact reference: the pixel's
footprint on the base line sampled densely by the independent brute-force
ray caster of tests/kernel (first facet hit, shadow ray to the light), each
facet shaded with its own normal and material."""
import numpy as np
import pytest

from furrow import _core, patterns
from grooves.scenes import grooved_plane, render_stats
from kernel.brute_force import facet_ratios

RES = 48
APERTURE_HALF = 0.4   # scene units: half the aperture at tilt 0 (scenes.grooved_plane)
LIGHT = 3.0           # irradiance of the distant light


def _section_in_u(profile, count, u_lo, u_hi):
    """The whole cross-section as a polyline over u (increasing), for
    grooves along +v at u_k = (k + 0.5) / count. B = (-1, 0) for T = (0, 1),
    so profile offset b lies at u = u_k - b."""
    pts, src = [(u_lo - 1.0, 0.0)], []
    prof = np.asarray(profile, float)
    for k in range(count):
        uk = (k + 0.5) / count
        if uk + prof[:, 0].max() < u_lo - 0.05 or uk - prof[:, 0].max() > u_hi + 0.05:
            continue
        placed = [(uk - b, w) for b, w in prof[::-1]]
        pts.append(placed[0])
        src.append(-1)  # ground before this groove
        for j in range(1, len(placed)):
            pts.append(placed[j])
            src.append(len(prof) - 1 - j)  # profile facet index (reversed order)
    pts.append((u_hi + 1.0, 0.0))
    src.append(-1)
    return np.array(pts), np.array(src)


def _reference_column(section, sources, materials, u0, u1, view, light):
    r_view, r_lit = facet_ratios(section, view, [light], u0, u1, n=40_000)
    radiance = np.zeros(3)
    L = np.array([light[0], 0.0, light[1]])
    E = np.array([view[0], 0.0, view[1]])
    d = np.diff(section, axis=0)
    for i, r in enumerate(r_lit[0]):
        if r <= 0:
            continue
        n = np.array([-d[i, 1], 0.0, d[i, 0]])
        n /= np.linalg.norm(n)
        m = materials[sources[i]]
        diff, spec = m.evaluate(list(n), list(E), list(L))
        radiance += r * (np.array(diff) + np.array(spec)) * LIGHT
    return radiance


def _material(color, roughness):
    p = _core.PreviewSurface()
    p.diffuse_color = list(color)
    p.roughness = roughness
    return p


CASES = {  # name: profile, count, view tilt, light elevation, light azimuth
    "v-wide": (patterns.v_profile(0.1, 0.05), 5, 35.0, 50.0, 270.0),
    "asym-medium": (patterns.asymmetric_profile(0.03, 0.02), 20, 50.0, 30.0, 90.0),
    "square-walls": (patterns.square_profile(0.02, 0.012), 25, 30.0, 55.0, 270.0),
    "ridges": (patterns.ridge_profile(0.02, 0.008), 25, 45.0, 35.0, 90.0),
    "dense-dozens-per-pixel": (patterns.v_profile(0.0002, 0.00015), 4000, 40.0, 45.0, 270.0),
    "grazing-view": (patterns.u_profile(0.03, 0.015, n=6), 12, 80.0, 45.0, 90.0),
    "grazing-light": (patterns.v_profile(0.04, 0.02), 10, 20.0, 5.0, 270.0),
}


@pytest.mark.parametrize("name", CASES)
def test_columns_match_the_exact_reference(tmp_path, name):
    profile, count, tilt, elev, azim = CASES[name]
    _check(tmp_path, profile, count, tilt, elev, azim)


def test_per_facet_materials(tmp_path):
    prof = patterns.u_profile(0.05, 0.025, n=4)  # 4 facets
    mats = [dict(diffuseColor=(0.1, 0.8, 0.2), roughness=0.3),
            dict(diffuseColor=(0.9, 0.1, 0.1), roughness=0.7)]
    _check(tmp_path, prof, 8, 30.0, 40.0, 270.0, materials=mats,
           facet_material_indices=[0, -1, 1, 0])


def _check(tmp_path, profile, count, tilt, elev, azim, materials=(),
           facet_material_indices=None):
    grooved_plane(tmp_path / "s.usda", profile, count=count, view_tilt_deg=tilt,
                  light_elev=elev, light_azim=azim, materials=materials,
                  facet_material_indices=facet_material_indices)
    img, _ = render_stats(tmp_path / "s.usda", res=(RES, RES))
    t, e = np.radians(tilt), np.radians(elev)
    view = (np.sin(t), np.cos(t))
    light = ((1.0 if azim == 90.0 else -1.0) * np.cos(e), np.sin(e))
    # Pixel column j spans camera x in [-a + j p, -a + (j + 1) p]; on the
    # plane x / cos(tilt); u = (x + 1) / 2.
    half = APERTURE_HALF * np.cos(t)
    p = 2 * half / RES
    edges = ((-half + np.arange(RES + 1) * p) / np.cos(t) + 1.0) / 2.0
    section, sources = _section_in_u(profile, count, edges[0], edges[-1])
    base = _material((0.6, 0.5, 0.4), 0.5)
    facet_mats = [base] * (len(profile) - 1)
    fmi = facet_material_indices or [-1] * (len(profile) - 1)
    extra = [_material(m["diffuseColor"], m["roughness"]) for m in materials]
    facet_mats = [extra[i] if i >= 0 else base for i in fmi]
    lut = {-1: base, **{k: facet_mats[k] for k in range(len(facet_mats))}}
    ref = np.array([_reference_column(section, sources, lut, edges[j], edges[j + 1], view, light)
                    for j in range(RES)])
    got = img[..., :3]
    scale = max(ref.mean(), 1e-6)
    for j in range(RES):
        err = np.sqrt(np.mean((got[:, j] - ref[j]) ** 2))
        denom = max(np.linalg.norm(ref[j]) / np.sqrt(3), 0.05 * scale)
        assert err / denom <= 0.01, (j, got[RES // 2, j], ref[j], err / denom)
