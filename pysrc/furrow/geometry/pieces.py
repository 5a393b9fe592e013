"""GrooveSurfaceData -> straight pieces: the units the builder carves.

Every groove is a union of straight pieces (surface definition,
docs/geometry.md): each polyline segment is one piece, a periodic path adds
its closing segment, and a Bezier piece is first tessellated within the
chordal tolerance (tessellate.py). A piece keeps its path's profile and the
scales at its two ends (linear in between, as the grooves method
interpolates them along a segment). Zero-length segments are dropped: their
groove region (projection parameter in [0, 1] of a point segment) is empty.

End lines. A polyline segment ends at the lines perpendicular to it (the
definition's straight ends; at a joint, the union of the two segments).
The joints of a tessellated Bezier path are not corners of the path but
chords of a smooth curve, whose groove has neither the notch on the outer
side nor the overlap on the inner side that perpendicular ends would make
there: those joints are mitred instead, each piece ending on the bisector
of the joint (m0, m1: unit normals of the end lines, pointing forward),
unless the joint turns by more than 60 degrees (a corner of the path).
"""
from dataclasses import dataclass

import numpy as np

from .tessellate import bezier_polyline

# Joints turning by more than 60 degrees (a corner between Bezier pieces,
# not a chord joint) keep perpendicular ends: a mitre there would be a spike.
MITRE_MIN_NORM = 2.0 * np.cos(np.radians(30.0))  # |T_prev + T| = 2 cos(turn / 2)


@dataclass
class StraightPieces:
    """n straight pieces, UV units. p0, p1 (n, 2) ends; s0, s1 (n,) scales
    at the ends; profile (n,) profile index; path (n,) source path index;
    m0, m1 (n, 2) unit normals of the start and end lines (= the tangent
    for a perpendicular end)."""
    p0: np.ndarray
    p1: np.ndarray
    s0: np.ndarray
    s1: np.ndarray
    profile: np.ndarray
    path: np.ndarray
    m0: np.ndarray
    m1: np.ndarray

    def __len__(self):
        return len(self.p0)

    def take(self, index):
        return StraightPieces(self.p0[index], self.p1[index], self.s0[index], self.s1[index],
                              self.profile[index], self.path[index], self.m0[index],
                              self.m1[index])


def _path_polyline(points, scales, cubic, periodic, tolerance):
    """(vertices (k, 2), scales (k,)) of one path, closed if periodic."""
    n = len(points)
    if not cubic:
        if periodic and n >= 2:
            points = np.vstack([points, points[:1]])
            scales = np.concatenate([scales, scales[:1]])
        return points, scales
    count = n // 3 if periodic else (n - 1) // 3
    verts, vs = [points[:1]], [scales[:1]]
    for k in range(count):
        idx = [(3 * k + c) % n for c in range(4)]
        p, s = bezier_polyline(points[idx], scales[idx], tolerance)
        verts.append(p[1:])
        vs.append(s[1:])
    return np.concatenate(verts), np.concatenate(vs)


def _end_normals(p0, p1, mitre, closed):
    """Unit normals of each segment's start and end lines."""
    d = p1 - p0
    T = d / np.linalg.norm(d, axis=1, keepdims=True)
    m0, m1 = T.copy(), T.copy()
    if mitre and len(T) > 1:
        prev = np.roll(T, 1, axis=0)
        bis = prev + T  # bisector normal at the joint before each segment
        norm = np.linalg.norm(bis, axis=1, keepdims=True)
        ok = norm[:, 0] >= MITRE_MIN_NORM  # a sharp corner keeps perpendicular ends
        bis[ok] /= norm[ok]
        bis[~ok] = T[~ok]
        first = 0 if closed else 1
        m0[first:] = bis[first:]
        m1[:-1] = bis[1:]
        if closed:
            m1[-1] = bis[0]
    return m0, m1


def straight_pieces(gdata, chordal_tolerance) -> StraightPieces:
    """All straight pieces of a grooved surface (Bezier paths tessellated)."""
    p0, p1, s0, s1, prof, path, m0, m1 = [], [], [], [], [], [], [], []
    first = 0
    for i, count in enumerate(np.asarray(gdata.path_counts, dtype=np.int64)):
        pts = np.asarray(gdata.path_points[first:first + count], dtype=np.float64)
        scl = np.asarray(gdata.path_scales[first:first + count], dtype=np.float64)
        first += count
        cubic, periodic = bool(gdata.path_cubic[i]), bool(gdata.path_periodic[i])
        verts, vs = _path_polyline(pts, scl, cubic, periodic, chordal_tolerance)
        keep = np.any(verts[1:] != verts[:-1], axis=1)
        if not keep.any():
            continue
        a, b = verts[:-1][keep], verts[1:][keep]
        n0, n1 = _end_normals(a, b, cubic, periodic)
        p0.append(a)
        p1.append(b)
        m0.append(n0)
        m1.append(n1)
        s0.append(vs[:-1][keep])
        s1.append(vs[1:][keep])
        prof.append(np.full(len(a), gdata.path_profiles[i], np.int64))
        path.append(np.full(len(a), i, np.int64))
    if not p0:
        e2, e1, ei = np.zeros((0, 2)), np.zeros(0), np.zeros(0, np.int64)
        return StraightPieces(e2, e2, e1, e1, ei, ei, e2, e2)
    cat = np.concatenate
    return StraightPieces(cat(p0), cat(p1), cat(s0), cat(s1), cat(prof), cat(path), cat(m0),
                          cat(m1))


def repeat_copies(pieces: StraightPieces, reach, lo, hi) -> StraightPieces:
    """groove:uvWrap = repeat: the pattern tiles with period 1 in u and v.

    Returns every integer-shifted copy of every piece whose influence box
    (its ends widened by `reach` (n,), the half-width of its strip) meets
    the UV box [lo, hi] of the mesh."""
    if len(pieces) == 0:
        return pieces
    plo = np.minimum(pieces.p0, pieces.p1) - reach[:, None]
    phi = np.maximum(pieces.p0, pieces.p1) + reach[:, None]
    i0 = np.floor(lo[None, :] - phi).astype(np.int64)
    i1 = np.ceil(hi[None, :] - plo).astype(np.int64)
    index, shifts = [], []
    for k in range(len(pieces)):
        for du in range(i0[k, 0], i1[k, 0] + 1):
            for dv in range(i0[k, 1], i1[k, 1] + 1):
                if (plo[k, 0] + du <= hi[0] and phi[k, 0] + du >= lo[0]
                        and plo[k, 1] + dv <= hi[1] and phi[k, 1] + dv >= lo[1]):
                    index.append(k)
                    shifts.append((du, dv))
    index = np.array(index, dtype=np.int64)
    shift = np.array(shifts, dtype=np.float64).reshape(-1, 2)
    out = pieces.take(index)
    out.p0 = out.p0 + shift
    out.p1 = out.p1 + shift
    return out
