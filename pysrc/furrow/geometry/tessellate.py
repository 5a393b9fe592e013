"""Cubic Bezier pieces -> polylines within a chordal tolerance.

The geometry method builds grooves exactly for straight pieces only, so a
Bezier piece is first replaced by a polyline: recursive de Casteljau
halving until every sub-curve lies within `tolerance` (UV units) of its
chord. The bound used is the classic one: a cubic lies within 3/4 of the
larger distance of its two inner control points from the chord line. The
scale (the paper's f(t)) is the cubic Bernstein interpolation of the
piece's four control scales, as in the grooves method, sampled at the same
parameters and linear in between.
"""
import numpy as np

_MAX_DEPTH = 16  # 65536 chords per piece at most


def _distance_to_line(p, a, b):
    d = b - a
    n = float(np.hypot(d[0], d[1]))
    if n == 0.0:
        return float(np.hypot(*(p - a)))
    return abs(float(d[0] * (p[1] - a[1]) - d[1] * (p[0] - a[0]))) / n


def _flat_enough(c, tolerance):
    return 0.75 * max(_distance_to_line(c[1], c[0], c[3]),
                      _distance_to_line(c[2], c[0], c[3])) <= tolerance


def _halve(c):
    p01, p12, p23 = 0.5 * (c[0] + c[1]), 0.5 * (c[1] + c[2]), 0.5 * (c[2] + c[3])
    p012, p123 = 0.5 * (p01 + p12), 0.5 * (p12 + p23)
    mid = 0.5 * (p012 + p123)
    return np.array([c[0], p01, p012, mid]), np.array([mid, p123, p23, c[3]])


def bernstein(s, t):
    """Cubic Bernstein interpolation of control values s (4,) at t (any shape)."""
    u = 1.0 - t
    return s[0] * u ** 3 + s[1] * 3 * u * u * t + s[2] * 3 * u * t * t + s[3] * t ** 3


def bezier_polyline(control, scales, tolerance):
    """Polyline of one cubic piece: ((k, 2) points, (k,) scales), k >= 2.

    control: (4, 2) control points; scales: (4,) control scales;
    tolerance: largest distance between the curve and its polyline (> 0).
    """
    control = np.asarray(control, dtype=np.float64)
    params = [0.0]
    stack = [(control, 0.0, 1.0, 0)]
    while stack:  # depth first, left half first: parameters come out sorted
        c, t0, t1, depth = stack.pop()
        if depth >= _MAX_DEPTH or _flat_enough(c, tolerance):
            params.append(t1)
            continue
        left, right = _halve(c)
        tm = 0.5 * (t0 + t1)
        stack.append((right, tm, t1, depth + 1))
        stack.append((left, t0, tm, depth + 1))
    t = np.array(params)
    u = 1.0 - t
    pts = (control[0] * (u ** 3)[:, None] + control[1] * (3 * u * u * t)[:, None]
           + control[2] * (3 * u * t * t)[:, None] + control[3] * (t ** 3)[:, None])
    return pts, bernstein(np.asarray(scales, dtype=np.float64), t)
