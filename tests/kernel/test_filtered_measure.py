"""Pixel filters (core/pixel_filter, grooves/filtered_measure): each 1-D
profile against independent formulas and numerical integration, and the
projected 2-D filter (the weight a unified cross-section gives a facet's
interval) against brute-force integration of the separable 2-D filter."""
import math

import numpy as np
import pytest

from furrow import _core

K = _core.kernel
NAMES = ("box", "tent", "gaussian", "blackman-harris")
BH = (0.35875, 0.48829, 0.14128, 0.01168)


def density(name, t):
    """The normalised profiles written out independently of the core."""
    t = np.asarray(t, float)
    inside = np.abs(t) <= 1
    if name == "box":
        d = np.full_like(t, 0.5)
    elif name == "tent":
        d = 1 - np.abs(t)
    elif name == "gaussian":  # sigma = width / 4 = radius / 2, truncated at the radius
        s = 0.5
        d = np.exp(-t * t / (2 * s * s)) / (s * math.sqrt(2 * math.pi) * math.erf(1 / (s * math.sqrt(2))))
    else:
        d = sum(a * np.cos(k * np.pi * t) for k, a in enumerate(BH)) / (2 * BH[0])
    return np.where(inside, d, 0.0)


@pytest.mark.parametrize("name", NAMES)
def test_profile_density_cdf_and_inverse(name):
    t = np.linspace(-1.0, 1.0, 100001)
    d, c = K.filter_profile(name, 0, t)
    assert np.allclose(d, density(name, t), rtol=1e-13, atol=1e-15)
    # Trapezoid integral of the independent density.
    ref = np.concatenate([[0.0], np.cumsum(0.5 * (d[1:] + d[:-1]) * np.diff(t))])
    assert np.abs(c - ref).max() < 2e-9
    assert c[0] == 0.0 and c[-1] == 1.0 and np.all(np.diff(c) >= 0)
    outside = K.filter_profile(name, 0, np.array([-3.0, -1.01, 1.01, 3.0]))
    assert (outside[0] == 0).all() and outside[1].tolist() == [0, 0, 1, 1]
    u = np.linspace(0, 1, 257)
    back = K.filter_profile(name, 0, K.filter_inverse_cdf(name, 0, u))[1]
    assert np.abs(back - u).max() < 1e-12


def cdf(name, z):
    """The profiles' cumulative integrals written out independently."""
    z = np.clip(np.asarray(z, float), -1.0, 1.0)
    if name == "box":
        return 0.5 * (z + 1)
    if name == "tent":
        return np.where(z < 0, 0.5 * (1 + z) ** 2, 1 - 0.5 * (1 - z) ** 2)
    if name == "gaussian":
        erf = np.vectorize(math.erf)
        return 0.5 + 0.5 * erf(z / (0.5 * math.sqrt(2))) / math.erf(1 / (0.5 * math.sqrt(2)))
    return 0.5 * (z + 1) + sum(a * np.sin(k * np.pi * z) / (k * np.pi)
                               for k, a in enumerate(BH) if k) / (2 * BH[0])


def brute_projected(name, a, b, s, pieces=40, order=24):
    """P(a X + b Y <= s) by composite Gauss-Legendre over x (each piece
    between the integrand's kinks cut into `pieces`), numpy's own nodes."""
    a, b = sorted((abs(a), abs(b)))
    if a == 0:
        return float(cdf(name, s / b))
    X, W = np.polynomial.legendre.leggauss(order)
    cuts = sorted({-1.0, 1.0, *[p for p in (0.0, (s - b) / a, (s + b) / a, s / a) if -1 < p < 1]})
    total = 0.0
    for x0, x1 in zip(cuts[:-1], cuts[1:]):
        edges = np.linspace(x0, x1, pieces + 1)
        c, h = 0.5 * (edges[1:] + edges[:-1]), 0.5 * np.diff(edges)
        x = (c[:, None] + h[:, None] * X[None, :]).ravel()
        w = (h[:, None] * W[None, :]).ravel()
        total += np.sum(w * density(name, x) * cdf(name, (s - a * x) / b))
    return total


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("a,b", [(0.3, 0.7), (1.0, 1.0), (0.02, 0.5), (2.0, 0.1)])
def test_projected_cdf_matches_brute_force(name, a, b):
    s = np.linspace(-(a + b) * 1.05, (a + b) * 1.05, 15)
    got = K.projected_filter_cdf(name, 0, a, b, s)
    ref = np.array([brute_projected(name, a, b, x) for x in s])
    # The core's documented bound (filtered_measure.h): 2e-12.
    assert np.abs(got - ref).max() < 2e-12, np.abs(got - ref).max()


@pytest.mark.parametrize("name", NAMES)
def test_projected_cdf_is_a_distribution(name):
    a, b = 0.4, 0.9
    s = np.linspace(-1.5, 1.5, 301)
    F = K.projected_filter_cdf(name, 0, a, b, s)
    assert F[0] == 0.0 and F[-1] == 1.0
    assert np.all(np.diff(F) >= -1e-15)
    assert np.allclose(F + K.projected_filter_cdf(name, 0, a, b, -s), 1.0, atol=1e-14)
    # A footprint thin along one axis is the 1-D profile of the other.
    assert np.allclose(K.projected_filter_cdf(name, 0, 0.0, 0.8, s),
                       K.filter_profile(name, 0, s / 0.8)[1], atol=1e-15)


def test_tent_projection_is_exact_in_closed_form():
    """a = b: the sum of two tents on [-1, 1] is the 4-fold box spline; its
    cdf at 0.5 by the truncated-power formula."""
    c = [0.5] * 4  # a tent of half-width 1 is U(-1/2, 1/2) + U(-1/2, 1/2)
    def spline_cdf(x):
        total = 0.0
        for signs in np.ndindex(2, 2, 2, 2):
            e = [1 if s else -1 for s in signs]
            total += np.prod(e) * max(0.0, x + sum(ei * ci for ei, ci in zip(e, c))) ** 4
        return total / (math.factorial(4) * np.prod([2 * ci for ci in c]))
    for x in (-1.7, -0.5, 0.0, 0.25, 0.5, 1.3):
        assert K.projected_filter_cdf("tent", 0, 1.0, 1.0, np.array([x]))[0] == \
            pytest.approx(spline_cdf(x), abs=1e-14)


@pytest.mark.parametrize("name,width,match", [
    ("sinc", 0, "not one of"),
    ("tent", -1.0, "width"),
    ("tent", float("nan"), "width"),
    ("gaussian", 1e9, "width"),
    ("box", float("inf"), "width"),
])
def test_hostile_filters_are_refused(name, width, match):
    with pytest.raises(ValueError, match=match):
        K.filter_profile(name, width, np.zeros(1))
