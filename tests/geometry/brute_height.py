"""Independent numpy evaluation of the product's grooved surface H(u, v)
(the surface definition of docs/geometry.md), for straight polyline paths:
every segment is a groove with straight ends; h_g = s * profile(b / s) with
s linear along the segment; H = min of the penetrating h_g, else the max of
the others, else 0. Written from the definition, sharing no code with
furrow.geometry."""
import numpy as np


def segments(gdata):
    """(p0, p1, s0, s1, profile) per polyline segment (periodic closed)."""
    out = []
    first = 0
    for i, n in enumerate(gdata.path_counts):
        assert not gdata.path_cubic[i], "brute force handles polylines only"
        pts = np.asarray(gdata.path_points[first:first + n], float)
        sc = np.asarray(gdata.path_scales[first:first + n], float)
        first += n
        idx = list(range(n)) + ([0] if gdata.path_periodic[i] else [])
        for a, b in zip(idx[:-1], idx[1:]):
            if np.any(pts[a] != pts[b]):
                out.append((pts[a], pts[b], sc[a], sc[b], int(gdata.path_profiles[i])))
    return out


def profiles(gdata):
    starts = np.concatenate([[0], np.cumsum(gdata.profile_counts)[:-1]])
    return [np.asarray(gdata.profile_points[s:s + n], float)
            for s, n in zip(starts, gdata.profile_counts)]


def groove_heights(gdata, uv, shifts=((0.0, 0.0),), with_materials=False):
    """(G, m) heights of every segment groove at uv (m, 2), NaN outside
    (and the (G, m) material of the facet under each point)."""
    prof = profiles(gdata)
    first_facet = np.concatenate([[0], np.cumsum(np.asarray(gdata.profile_counts) - 1)[:-1]])
    rows, mats = [], []
    for p0, p1, s0, s1, k in segments(gdata):
        for sh in shifts:
            q0, q1 = p0 + sh, p1 + sh
            d = q1 - q0
            L = np.hypot(*d)
            T = d / L
            B = np.array([-T[1], T[0]])
            rel = uv - q0
            t = rel @ T / L
            b = rel @ B
            s = s0 + (s1 - s0) * t
            pb, pw = prof[k][:, 0], prof[k][:, 1]
            inside = (t >= 0) & (t <= 1) & (b >= s * pb[0]) & (b <= s * pb[-1]) & (s > 0)
            with np.errstate(divide="ignore", invalid="ignore"):
                h = s * np.interp(b / np.where(s > 0, s, 1), pb, pw)
            rows.append(np.where(inside, h, np.nan))
            with np.errstate(divide="ignore", invalid="ignore"):
                facet = np.searchsorted(pb, b / np.where(s > 0, s, 1), side="right") - 1
            facet = np.clip(facet, 0, len(pb) - 2)
            mats.append(np.asarray(gdata.facet_materials)[first_facet[k] + facet])
    heights = np.array(rows).reshape(-1, len(uv))
    if with_materials:
        return heights, np.array(mats, dtype=np.int64).reshape(-1, len(uv))
    return heights


def surface_height(gdata, uv, repeat_shifts=None, with_materials=False):
    """H at uv (m, 2) (and the material of the facet realising it)."""
    shifts = repeat_shifts if repeat_shifts is not None else ((0.0, 0.0),)
    h, mat = groove_heights(gdata, uv, shifts, with_materials=True)
    if len(h) == 0:
        zero = np.zeros(len(uv))
        return (zero, np.full(len(uv), gdata.surface_material)) if with_materials else zero
    negs = np.where(h < 0, h, np.inf)
    poss = np.where(h >= 0, h, -np.inf)
    neg, pos = negs.min(axis=0), poss.max(axis=0)
    H = np.where(np.isfinite(neg), neg, np.where(np.isfinite(pos), pos, 0.0))
    if not with_materials:
        return H
    cols = np.arange(len(uv))
    pick = np.where(np.isfinite(neg), negs.argmin(axis=0), poss.argmax(axis=0))
    M = np.where(np.isfinite(neg) | np.isfinite(pos), mat[pick, cols], gdata.surface_material)
    return H, M
