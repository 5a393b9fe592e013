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


def groove_heights(gdata, uv, shifts=((0.0, 0.0),)):
    """(G, m) heights of every segment groove at uv (m, 2), NaN outside."""
    prof = profiles(gdata)
    rows = []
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
    return np.array(rows).reshape(-1, len(uv))


def surface_height(gdata, uv, repeat_shifts=None):
    """H at uv (m, 2)."""
    shifts = repeat_shifts if repeat_shifts is not None else ((0.0, 0.0),)
    h = groove_heights(gdata, uv, shifts)
    neg = np.where(h < 0, h, np.inf).min(axis=0)
    pos = np.where(h >= 0, h, -np.inf).max(axis=0)
    return np.where(np.isfinite(neg), neg, np.where(np.isfinite(pos), pos, 0.0))
