"""GrooveSurfaceData -> straight pieces: the units the builder carves.

Every groove is a union of straight pieces (surface definition,
docs/geometry.md): each polyline segment is one piece, a periodic path adds
its closing segment, and a Bezier piece is first tessellated within the
chordal tolerance (tessellate.py). A piece keeps its path's profile and the
scales at its two ends (linear in between, as the grooves method
interpolates them along a segment). Zero-length segments are dropped: their
groove region (projection parameter in [0, 1] of a point segment) is empty.
"""
from dataclasses import dataclass

import numpy as np

from .tessellate import bezier_polyline


@dataclass
class StraightPieces:
    """n straight pieces, UV units. p0, p1 (n, 2) ends; s0, s1 (n,) scales
    at the ends; profile (n,) profile index; path (n,) source path index."""
    p0: np.ndarray
    p1: np.ndarray
    s0: np.ndarray
    s1: np.ndarray
    profile: np.ndarray
    path: np.ndarray

    def __len__(self):
        return len(self.p0)

    def take(self, index):
        return StraightPieces(self.p0[index], self.p1[index], self.s0[index], self.s1[index],
                              self.profile[index], self.path[index])


def _path_polylines(points, scales, cubic, periodic, tolerance):
    """Yield (vertices (k, 2), scales (k,)) polylines of one path."""
    n = len(points)
    if not cubic:
        if periodic and n >= 2:
            points = np.vstack([points, points[:1]])
            scales = np.concatenate([scales, scales[:1]])
        yield points, scales
        return
    count = n // 3 if periodic else (n - 1) // 3
    for k in range(count):
        idx = [(3 * k + c) % n for c in range(4)]
        yield bezier_polyline(points[idx], scales[idx], tolerance)


def straight_pieces(gdata, chordal_tolerance) -> StraightPieces:
    """All straight pieces of a grooved surface (Bezier paths tessellated)."""
    p0, p1, s0, s1, prof, path = [], [], [], [], [], []
    first = 0
    for i, count in enumerate(np.asarray(gdata.path_counts, dtype=np.int64)):
        pts = np.asarray(gdata.path_points[first:first + count], dtype=np.float64)
        scl = np.asarray(gdata.path_scales[first:first + count], dtype=np.float64)
        first += count
        for verts, vs in _path_polylines(pts, scl, bool(gdata.path_cubic[i]),
                                         bool(gdata.path_periodic[i]), chordal_tolerance):
            keep = np.any(verts[1:] != verts[:-1], axis=1)
            p0.append(verts[:-1][keep])
            p1.append(verts[1:][keep])
            s0.append(vs[:-1][keep])
            s1.append(vs[1:][keep])
            prof.append(np.full(int(keep.sum()), gdata.path_profiles[i], np.int64))
            path.append(np.full(int(keep.sum()), i, np.int64))
    if not p0:
        e2, e1 = np.zeros((0, 2)), np.zeros(0)
        return StraightPieces(e2, e2, e1, e1, np.zeros(0, np.int64), np.zeros(0, np.int64))
    return StraightPieces(np.concatenate(p0), np.concatenate(p1), np.concatenate(s0),
                          np.concatenate(s1), np.concatenate(prof), np.concatenate(path))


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
