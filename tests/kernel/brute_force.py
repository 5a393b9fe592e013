"""Independent dense-sampling references for the groove section kernel.

Nothing here shares code or logic with cpp/src/grooves: visibility is found
by casting one 2-D ray per sample and taking the nearest segment it hits,
shadowing by casting a second ray from the hit point towards each light, and
the unified heightfield by evaluating every placed profile on a grid.

Conventions (as in the kernel): a section is a polyline of points (b, w),
w = height (negative = into the surface); a direction is given on the
cross-section plane by (d_b, d_w), pointing away from the surface, d_w > 0;
a point (b, w) is seen on the base line w = 0 at x = b - w d_b / d_w.
"""
from __future__ import annotations

import numpy as np


def plane_direction(B, d):
    """(d_b, d_w) of a texture-space direction d on the plane with binormal B."""
    B = np.asarray(B, float)
    d = np.asarray(d, float)
    return float(B[0] * d[0] + B[1] * d[1]), float(d[2])


def _extended(points, reach):
    """The polyline with long ground segments on both sides (the infinite base
    plane the kernel assumes beyond the section); returns segments P, Q and the
    index of the first original segment."""
    pts = np.asarray(points, float)
    ext = np.vstack([[pts[0, 0] - reach, 0.0], pts, [pts[-1, 0] + reach, 0.0]])
    return ext[:-1], ext[1:]


def _cross(ax, ay, bx, by):
    return ax * by - ay * bx


def _first_hits(P, Q, ox, oy, dx, dy):
    """Nearest segment hit by rays o + s (dx, dy), s > 0, for arrays of ray
    origins (ox, oy) (one ray per entry; common direction). Returns the
    segment index (-1 = none) and s."""
    ex = (Q[:, 0] - P[:, 0])[None, :]
    ey = (Q[:, 1] - P[:, 1])[None, :]
    px = P[:, 0][None, :] - ox[:, None]
    py = P[:, 1][None, :] - oy[:, None]
    den = _cross(dx, dy, ex, ey)  # (1, K)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = _cross(px, py, ex, ey) / den
        u = _cross(px, py, dx, dy) / den
    ok = (den != 0) & (u >= 0) & (u <= 1) & (s > 0)
    s = np.where(ok, s, np.inf)
    k = np.argmin(s, axis=1)
    sk = s[np.arange(len(ox)), k]
    k = np.where(np.isfinite(sk), k, -1)
    return k, sk


def _any_hit(P, Q, ox, oy, dx, dy, exclude, smin):
    """Whether rays o + s (dx, dy), s > smin, hit any segment other than
    `exclude` (per ray)."""
    ex = (Q[:, 0] - P[:, 0])[None, :]
    ey = (Q[:, 1] - P[:, 1])[None, :]
    px = P[:, 0][None, :] - ox[:, None]
    py = P[:, 1][None, :] - oy[:, None]
    den = _cross(dx, dy, ex, ey)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = _cross(px, py, ex, ey) / den
        u = _cross(px, py, dx, dy) / den
    ok = (den != 0) & (u >= 0) & (u <= 1) & (s > smin)
    ok &= np.arange(P.shape[0])[None, :] != exclude[:, None]
    return ok.any(axis=1)


def facet_ratios(points, view, lights, s0, s1, n=200_000, chunk=16384):
    """Brute-force ratios: (r_view (M-1,), r_lit (K, M-1)).

    view = (d_b, d_w), lights = list of (l_b, l_w), all with positive w.
    The footprint segment S = [s0, s1] is sampled at n midpoints x_j; the
    ray through (x_j, 0) arriving from the viewer (descending along -view)
    starts above every point of the section; the first segment hit gets the
    sample. From the hit point a ray towards each light decides shadowing.
    """
    pts = np.asarray(points, float)
    m = len(pts) - 1
    vb, vw = float(view[0]), float(view[1])
    lights = [(float(a), float(b)) for a, b in lights]
    slopes = [abs(vb / vw)] + [abs(a / b) for a, b in lights]
    hmin, hmax = min(pts[:, 1].min(), 0.0), max(pts[:, 1].max(), 0.0)
    span = float(pts[:, 0].max() - pts[:, 0].min()) + abs(s0) + abs(s1)
    reach = 4.0 * (span + (hmax - hmin + 1.0) * (max(slopes) + 1.0)) + 1.0
    P, Q = _extended(pts, reach)
    count_v = np.zeros(m + 2, np.int64)
    count_l = np.zeros((len(lights), m + 2), np.int64)
    xs_all = s0 + (np.arange(n) + 0.5) * ((s1 - s0) / n)
    lift = (hmax - hmin + 1.0) / vw  # ray parameter from the base line to above the section
    scale = span + hmax - hmin + 1.0
    # Acceleration only (no effect on the result): a ray can only meet the
    # segments whose shadow along its direction, on the base line, reaches
    # the rays' own base-line range.
    def near(slope, lo, hi):
        xp = P[:, 0] - P[:, 1] * slope
        xq = Q[:, 0] - Q[:, 1] * slope
        pad = 1e-9 * scale
        return np.nonzero((np.maximum(xp, xq) >= lo - pad) & (np.minimum(xp, xq) <= hi + pad))[0]

    view_segs = near(vb / vw, s0, s1)
    Pv, Qv = P[view_segs], Q[view_segs]
    for c in range(0, n, chunk):
        xs = xs_all[c:c + chunk]
        ox = xs + lift * vb
        oy = np.full_like(xs, lift * vw)
        kl, s = _first_hits(Pv, Qv, ox, oy, -vb, -vw)
        hit = kl >= 0
        k = view_segs[kl[hit]]
        np.add.at(count_v, k, 1)
        hx = ox[hit] - s[hit] * vb
        hy = oy[hit] - s[hit] * vw
        for li, (lb, lw) in enumerate(lights):
            if not len(k):
                break
            norm = np.hypot(lb, lw)
            xl = hx - hy * (lb / lw)
            segs = near(lb / lw, xl.min(), xl.max())
            excl = np.searchsorted(segs, k)  # position of the hit segment in segs
            excl = np.where(segs[np.minimum(excl, len(segs) - 1)] == k, excl, -1)
            shadowed = _any_hit(P[segs], Q[segs], hx, hy, lb / norm, lw / norm, excl,
                                1e-12 * scale)
            np.add.at(count_l[li], k[~shadowed], 1)
    # Segment 0 and m + 1 are the extensions (not facets of the section).
    r_view = count_v[1:m + 1] / n
    r_lit = count_l[:, 1:m + 1] / n
    return r_view, r_lit


def heightfield(profiles, bs):
    """H(b) of the heightfield rule on the grid bs, with the index of the
    profile realising it (-1 = ground).

    Each profile g defines h_g on [first b, last b] by linear interpolation
    (grid points should avoid vertical walls); H = min of the h_g < 0 if
    any, else the max of the h_g >= 0, and 0 outside every profile.
    """
    bs = np.asarray(bs, float)
    H = np.zeros_like(bs)
    who = np.full(bs.shape, -1)
    hs = np.full((len(profiles), len(bs)), np.nan)
    if not len(profiles):
        return H, who, hs
    for g, p in enumerate(profiles):
        p = np.asarray(p, float)
        inside = (bs >= p[0, 0]) & (bs <= p[-1, 0])
        hs[g, inside] = np.interp(bs[inside], p[:, 0], p[:, 1])
    neg = np.where(hs < 0, hs, np.inf)
    has_neg = np.isfinite(neg).any(axis=0)
    pos = np.where(hs >= 0, hs, -np.inf)
    has_pos = np.isfinite(pos).any(axis=0)
    H[has_neg] = neg.min(axis=0)[has_neg]
    who[has_neg] = neg.argmin(axis=0)[has_neg]
    only_pos = has_pos & ~has_neg
    H[only_pos] = pos.max(axis=0)[only_pos]
    who[only_pos] = pos.argmax(axis=0)[only_pos]
    return H, who, hs
