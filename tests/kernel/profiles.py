"""Random groove profiles and directions for the kernel tests (numpy Generator,
fixed seeds in the callers)."""
from __future__ import annotations

import math

import numpy as np


def v_groove(rng, width, depth):
    apex = rng.uniform(-0.4, 0.4) * width  # asymmetric in general
    return np.array([[-width / 2, 0.0], [apex, -depth], [width / 2, 0.0]])


def u_groove(rng, width, depth, n=None):
    n = n or int(rng.integers(5, 17))
    th = np.linspace(math.pi, 0.0, n)
    pts = np.stack([width / 2 * np.cos(th), -depth * np.sin(th)], axis=1)
    pts[0, 1] = pts[-1, 1] = 0.0
    return pts


def rect_groove(rng, width, depth):
    a = width / 2
    return np.array([[-a, 0.0], [-a, -depth], [a, -depth], [a, 0.0]])


def stepped_groove(rng, width, depth):
    a = width / 2
    d1 = depth * rng.uniform(0.2, 0.8)
    c = rng.uniform(-0.3, 0.3) * width
    return np.array([[-a, 0.0], [-a, -d1], [c, -d1], [c, -depth], [a, -depth], [a, 0.0]])


def ridge_groove(rng, width, depth):
    """Protruding ridges (w > 0) on both sides of a V."""
    a = width / 2
    h = depth * rng.uniform(0.05, 0.6)
    return np.array([[-a, 0.0], [-0.6 * a, h], [rng.uniform(-0.2, 0.2) * a, -depth],
                     [0.6 * a, h * rng.uniform(0.3, 1.5)], [a, 0.0]])


def peak(rng, width, depth):
    """A pure protrusion."""
    a = width / 2
    return np.array([[-a, 0.0], [rng.uniform(-0.5, 0.5) * a, depth], [a, 0.0]])


def random_polyline(rng, width, depth, n=None):
    """Random heightfield: sorted b with repeated values (vertical walls),
    heights of both signs, end points on the ground."""
    n = n or int(rng.integers(4, 12))
    b = np.sort(rng.uniform(-width / 2, width / 2, n))
    b[0], b[-1] = -width / 2, width / 2
    walls = rng.random(n) < 0.25
    walls[0] = walls[-1] = False
    b = np.concatenate([[bb, bb] if wall else [bb] for bb, wall in zip(b, walls)])
    w = rng.uniform(-depth, 0.3 * depth, len(b))
    w[0] = w[-1] = 0.0
    return np.stack([b, w], axis=1)


KINDS = [v_groove, u_groove, rect_groove, stepped_groove, ridge_groove, peak, random_polyline]


def random_profile(rng, width=None, depth=None, kinds=KINDS):
    width = width if width is not None else float(rng.uniform(0.3, 2.0))
    depth = depth if depth is not None else float(width * rng.uniform(0.1, 3.0))
    kind = kinds[int(rng.integers(len(kinds)))]
    return kind(rng, width, depth)


def mirror(p):
    """The profile seen from the opposite tangent: b -> -b, order reversed."""
    q = np.asarray(p, float)[::-1].copy()
    q[:, 0] = -q[:, 0]
    return q


def placed_row(rng, count, gap=(0.0, 1.0), overlap=False):
    """`count` profiles placed left to right with ground between (or, with
    overlap=True, shifted so that neighbours overlap). Returns the placed
    profiles, the original (unmirrored) ones and the mirrored flags."""
    placed, originals, flags = [], [], []
    x = 0.0
    for _ in range(count):
        p = random_profile(rng)
        m = bool(rng.random() < 0.5)
        q = mirror(p) if m else p.copy()
        width = q[-1, 0] - q[0, 0]
        if overlap and placed:
            x -= width * rng.uniform(0.1, 0.9)
        else:
            x += rng.uniform(*gap)
        q[:, 0] += x - q[0, 0]
        x = max(x, q[-1, 0]) if overlap else q[-1, 0]
        placed.append(q)
        originals.append(p)
        flags.append(m)
    centre = 0.5 * (placed[0][0, 0] + max(q[-1, 0] for q in placed))
    for q in placed:
        q[:, 0] -= centre
    return placed, originals, flags


def direction(theta_deg, phi_deg):
    """Unit texture-space direction at polar angle theta from W, azimuth phi."""
    th, ph = math.radians(theta_deg), math.radians(phi_deg)
    return np.array([math.sin(th) * math.cos(ph), math.sin(th) * math.sin(ph), math.cos(th)])
