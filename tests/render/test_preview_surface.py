"""The core's UsdPreviewSurface against an independent numpy transcription
of Storm's previewSurface.glslfx lighting (both workflows)."""
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from furrow import _core


def glslfx(diffuse, specular, rough, metallic, ior, spec_wf, N, E, L):
    NdotL, NdotE = N @ L, N @ E
    if NdotL <= 0 or NdotE <= 0:
        return np.zeros(3), np.zeros(3)
    H = (E + L) / np.linalg.norm(E + L)
    NdotH, EdotH = max(N @ H, 0), max(E @ H, 0)
    rough_in, rough = rough, max(rough, 0.001)
    fres = max(0.0, 1 - EdotH) ** 5
    d = np.array(diffuse) / math.pi
    F0, F90 = np.array(specular, float), np.ones(3)
    if not spec_wf:
        R = (1 - ior) / (1 + ior)
        spec_color = (1 - metallic) * np.ones(3) + metallic * np.array(diffuse)
        F0 = (1 - metallic) * R * R * spec_color + metallic * spec_color
        F90 = spec_color
        d = d * (1 - metallic)
    F = F0 + (F90 - F0) * fres
    a2 = (rough * rough) ** 2
    D = a2 / (math.pi * (NdotH * NdotH * (a2 - 1) + 1) ** 2)
    k = rough * rough / 2
    G = NdotE / (NdotE * (1 - k) + k) * NdotL / (NdotL * (1 - k) + k)
    s = F * D * G / (4 * NdotE * NdotL)
    d = d * (1 - F)
    if np.float32(rough_in) == 0:  # float roughness 0: an ideal mirror, its lobe the reflected ray
        s = np.zeros(3)
    return d * NdotL, s * NdotL


def unit(v):
    v = np.asarray(v, float)
    return v / np.linalg.norm(v)


hemi = st.tuples(st.floats(-1, 1), st.floats(-1, 1), st.floats(0.05, 1)).map(unit)
color = st.tuples(*[st.floats(0, 1)] * 3)


@settings(max_examples=300, deadline=None)
@given(diffuse=color, specular=color, rough=st.floats(0, 1), metallic=st.floats(0, 1),
       ior=st.floats(1.0, 3.0), spec_wf=st.booleans(), E=hemi, L=hemi)
def test_matches_glslfx(diffuse, specular, rough, metallic, ior, spec_wf, E, L):
    p = _core.PreviewSurface()
    p.diffuse_color, p.specular_color = list(diffuse), list(specular)
    p.roughness, p.metallic, p.ior, p.use_specular_workflow = rough, metallic, ior, spec_wf
    N = np.array([0.0, 0.0, 1.0])
    d, s = p.evaluate(list(N), list(E), list(L))
    wd, ws = glslfx(diffuse, specular, rough, metallic, ior, spec_wf, N, E, L)
    assert np.allclose(d, wd, rtol=2e-4, atol=1e-6)
    assert np.allclose(s, ws, rtol=2e-3, atol=1e-5)


@settings(max_examples=100, deadline=None)
@given(diffuse=color, opacity=st.floats(0, 1), E=hemi, L=hemi)
def test_glass_scales_the_diffuse_term_by_opacity(diffuse, opacity, E, L):
    """hdPrman's diffuseGain x opacity: the rest is refracted (section 6)."""
    p = _core.PreviewSurface()
    p.diffuse_color = list(diffuse)
    N = [0.0, 0.0, 1.0]
    d1, s1 = p.evaluate(N, list(E), list(L))
    p.opacity = opacity
    d, s = p.evaluate(N, list(E), list(L))
    assert np.allclose(d, np.array(d1) * opacity, rtol=1e-6, atol=1e-9)
    assert np.allclose(s, s1)


def test_below_the_horizon_reflects_nothing():
    p = _core.PreviewSurface()
    d, s = p.evaluate([0, 0, 1], [0, 0, 1], [0, 1, -0.1])
    assert d == [0, 0, 0] and s == [0, 0, 0]
