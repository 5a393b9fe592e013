"""Brute-force reference for section-5 footprints (crossings, ends): rays
through a dense stratified grid of the footprint parallelogram are marched
against the grooved heightfield H (tests/geometry/brute_height.py, written
from the surface definition and sharing no code with the core), the hit
facet's normal is read from H around the hit (walls where H jumps), and a
second march towards each light decides the shadow. It returns what a
Lambertian facet would reflect: per light the footprint mean of
lit * max(0, N . L), and the share of the footprint seen on the ground
plane's level (N = +W at height 0) - the same quantities formed from the
kernel's (r_view, r_lit, normal)."""
from types import SimpleNamespace

import numpy as np

from geometry.brute_height import surface_height


def surface_data(profiles, paths, scales=None, path_profiles=None):
    """The groove arrays brute_height reads, for straight polyline paths."""
    prof = [np.asarray(p, float) for p in profiles]
    pts = [np.asarray(p, float) for p in paths]
    sc = scales or [np.ones(len(p)) for p in pts]
    return SimpleNamespace(
        profile_points=np.concatenate(prof), profile_counts=[len(p) for p in prof],
        facet_materials=np.arange(sum(len(p) - 1 for p in prof)) + 1,
        path_points=np.concatenate(pts), path_counts=[len(p) for p in pts],
        path_cubic=[0] * len(pts), path_periodic=[0] * len(pts),
        path_profiles=path_profiles or [0] * len(pts),
        path_scales=np.concatenate([np.broadcast_to(s, (len(p),)) for s, p in zip(sc, pts)]),
        surface_material=0)


def _march(gd, start, direction, z_top, z_bottom, steps):
    """First point where the ray start + t * direction (going down from
    z_top) meets z <= H; returns (hit points, hit mask). direction has
    d_z < 0; t from where z = z_top to where z = z_bottom."""
    n = len(start)
    t0 = (z_top - start[:, 2]) / direction[2]
    t1 = (z_bottom - start[:, 2]) / direction[2]
    ts = np.linspace(0.0, 1.0, steps + 1)
    prev_t = t0
    hit_t = np.full(n, np.nan)
    alive = np.ones(n, bool)
    for f in ts[1:]:
        t = t0 + (t1 - t0) * f
        p = start + t[:, None] * direction
        below = alive & (p[:, 2] <= surface_height(gd, p[:, :2]) + 1e-15)
        if below.any():
            lo, hi = prev_t[below].copy(), t[below].copy()
            s, d = start[below], direction
            for _ in range(40):  # bisection on "below the surface"
                mid = 0.5 * (lo + hi)
                q = s + mid[:, None] * d
                inside = q[:, 2] <= surface_height(gd, q[:, :2]) + 1e-15
                hi = np.where(inside, mid, hi)
                lo = np.where(inside, lo, mid)
            hit_t[below] = hi
            alive &= ~below
        prev_t = t
        if not alive.any():
            break
    return start + hit_t[:, None] * direction, ~np.isnan(hit_t)


def _normals(gd, hits, direction, eps):
    """The outward normal at each hit: from H's gradient on a top facet, or
    horizontal (against the ray's horizontal direction's jump) on a wall."""
    uv = hits[:, :2]
    h0 = surface_height(gd, uv)
    hu = surface_height(gd, uv + [eps, 0]) - surface_height(gd, uv - [eps, 0])
    hv = surface_height(gd, uv + [0, eps]) - surface_height(gd, uv - [0, eps])
    n = np.stack([-hu / (2 * eps), -hv / (2 * eps), np.ones(len(uv))], 1)
    # A wall: the hit lies strictly above the surface just behind it (the
    # ray came from there) while H jumps within eps.
    back = uv - direction[:2] / max(np.hypot(*direction[:2]), 1e-300) * eps
    wall = (np.abs(hu) > 1e3 * eps) | (np.abs(hv) > 1e3 * eps)
    wall |= surface_height(gd, back) < hits[:, 2] - 1e-9
    wall &= np.abs(h0 - hits[:, 2]) > 1e-9
    # On a wall the air side is an arc of the small circle around the hit
    # (a half-circle, or less at a corner); its mid direction is the normal.
    ang = np.linspace(0.0, 2 * np.pi, 720, endpoint=False)
    circle = np.stack([np.cos(ang), np.sin(ang)], 1)
    wn = np.zeros((len(uv), 3))
    for i in np.nonzero(wall)[0]:
        air = surface_height(gd, uv[i] + circle * eps) < hits[i, 2] - 1e-12
        if air.any():
            d = circle[air].sum(0)
            wn[i, :2] = d / max(np.hypot(*d), 1e-300)
    n = np.where(wall[:, None], wn, n)
    return n / np.linalg.norm(n, axis=1, keepdims=True)


def footprint(gd, F, A1, A2, E, lights, n=48, steps=400, eps=1e-7):
    """(mean lit * max(0, N.L) per light, share seen at ground level with
    N = +W) over an n x n stratified grid of the footprint; with A2 None,
    over n stratified points of the segment F + t A1, t in [-1, 1]."""
    F, A1, E = (np.asarray(x, float) for x in (F, A1, E))
    g = (np.arange(n) + 0.5) / n * 2 - 1
    if A2 is None:
        uv = F + g.reshape(-1, 1) * A1
    else:
        a, b = np.meshgrid(g, g)
        uv = F + a.reshape(-1, 1) * A1 + b.reshape(-1, 1) * np.asarray(A2, float)
    hmax = max(float(np.max(gd.profile_points[:, 1] * np.max(gd.path_scales))), 0.0) + 1e-9
    dmin = min(float(np.min(gd.profile_points[:, 1] * np.max(gd.path_scales))), 0.0) - 1e-9
    down = -E / np.linalg.norm(E)
    start = np.concatenate([uv, np.zeros((len(uv), 1))], 1)
    start = start - down * ((hmax - 0.0) / down[2])  # move up to z = hmax along the ray
    hits, ok = _march(gd, start, down, hmax, dmin, steps)
    assert ok.all(), "every view ray meets the surface"
    N = _normals(gd, hits, down, eps)
    out = []
    for L in lights:
        L = np.asarray(L, float) / np.linalg.norm(L)
        cos = np.maximum(N @ L, 0.0)
        lit = np.zeros(len(hits), bool)
        facing = cos > 0
        if facing.any():
            up = hits[facing] + N[facing] * 1e-9
            # March from the hit towards the light until above every peak:
            # a hit below the surface on the way is a shadow.
            reach = (hmax - up[:, 2]) / L[2]
            ts = np.linspace(0, 1, steps + 1)[1:]
            blocked = np.zeros(len(up), bool)
            for f in ts:
                p = up + (reach * f)[:, None] * L
                blocked |= p[:, 2] < surface_height(gd, p[:, :2]) - 1e-12
            lit[facing] = ~blocked
        out.append(float(np.mean(lit * cos)))
    ground = float(np.mean((np.abs(hits[:, 2]) < 1e-9) & (N[:, 2] > 1 - 1e-9)))
    return np.array(out), ground


def kernel_terms(res, lights):
    """The same quantities from evaluate_footprint's result."""
    if res is None:
        return np.array([max(0.0, l[2] / np.linalg.norm(l)) for l in lights]), 1.0
    r, rl, nrm = res["r_view"], res["r_lit"], res["normal"]
    terms = []
    for k, L in enumerate(lights):
        L = np.asarray(L, float) / np.linalg.norm(L)
        terms.append(float(np.sum(rl[:, k] * np.maximum(nrm @ L, 0.0))))
    return np.array(terms), None
