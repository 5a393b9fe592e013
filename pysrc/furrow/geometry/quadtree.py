"""Phase 0: keep the carving local with a UV quadtree.

A split line crosses its whole cell, so on a large cell the end lines and
breaklines of many short, differently oriented pieces (circles, scratches,
polyline joints) would cut each other everywhere: a quadratic arrangement.
Before carving, the cells are therefore cut along quadtree lines wherever
that could happen: a node is split in four while more than MAX_PIECES
pieces meet it, their lines in that node have more than one direction
(breaklines run along T; an end line, along B, counts only when the piece's
end is in the node) and the node is larger than half the narrowest of
those strips (below that, halving no longer separates them). Parallel
grooves without ends in a node (the figure-14 case) never split it. The
extra lines only add cells; the surface is unchanged.
"""
import math

import numpy as np

from .cell_complex import CellComplex

MAX_PIECES = 16
MAX_DEPTH = 14
ANGLE_TOL = 1e-6


class PieceBoxes:
    """Axis-aligned boxes of every strip and of its two end lines."""

    def __init__(self, strips):
        n = len(strips)
        self.lo, self.hi = np.zeros((n, 2)), np.zeros((n, 2))
        self.t_angle, self.b_angle, self.width = np.zeros(n), np.zeros(n), np.zeros(n)
        self.end_lo = np.full((n, 4, 2), np.inf)   # up to 4 end edges per strip
        self.end_hi = np.full((n, 4, 2), -np.inf)
        for i, s in enumerate(strips):
            poly = np.array(s.polygon)
            self.lo[i], self.hi[i] = poly.min(0), poly.max(0)
            for k, (p, q) in enumerate(s.end_segments[:4]):
                self.end_lo[i, k] = np.minimum(p, q)
                self.end_hi[i, k] = np.maximum(p, q)
            self.t_angle[i] = math.atan2(s.T[1], s.T[0]) % math.pi
            self.b_angle[i] = (self.t_angle[i] + 0.5 * math.pi) % math.pi
            self.width[i] = max(s.b_hi - s.b_lo, 1e-300)


def _directions(angles):
    a = np.sort(angles)
    if len(a) <= 1:
        return len(a)
    gaps = np.diff(a) > ANGLE_TOL
    count = 1 + int(gaps.sum())
    if a[-1] - a[0] > math.pi - ANGLE_TOL and count > 1:  # 0 and pi are one direction
        count -= 1
    return count


def _needs_split(boxes, lo, hi, size, tol):
    lo_in, hi_in = lo + tol, hi - tol  # touching the node's boundary is not meeting it
    meet = np.all((boxes.lo < hi_in) & (boxes.hi > lo_in), axis=1)
    idx = np.nonzero(meet)[0]
    if len(idx) <= MAX_PIECES:
        return False
    if size < 0.5 * boxes.width[idx].min():
        return False
    end_in = np.all((boxes.end_lo[idx] < hi_in) & (boxes.end_hi[idx] > lo_in), axis=2).any(axis=1)
    angles = np.concatenate([boxes.t_angle[idx], boxes.b_angle[idx][end_in]])
    return _directions(angles) > 1


def subdivide(cx: CellComplex, strips):
    """Cut the live cells along quadtree lines where carving would be global.
    Returns the number of quadtree nodes split."""
    if not strips:
        return 0
    boxes = PieceBoxes(strips)
    cells = cx.live_cells()
    if not cells:
        return 0
    pts = np.array([(cx.us[v], cx.vs[v]) for c in cells for v in cx.cells[c]])
    lo, hi = pts.min(0), pts.max(0)
    size = float((hi - lo).max())
    hi = lo + size  # square root node
    stack = [(lo, hi, cells, 0)]
    splits = 0
    while stack:
        nlo, nhi, ncells, depth = stack.pop()
        nsize = float(nhi[0] - nlo[0])
        if depth >= MAX_DEPTH or not _needs_split(boxes, nlo, nhi, nsize, cx.eps):
            continue
        splits += 1
        mid = 0.5 * (nlo + nhi)
        quads = [[] for _ in range(4)]  # (left/right) + 2 * (below/above)
        for c in ncells:
            if cx.cells[c] is None:
                continue
            left, right = cx.split(c, (1.0, 0.0, -float(mid[0])))
            for side, part in ((0, left), (1, right)):
                if part is None:
                    continue
                below, above = cx.split(part, (0.0, 1.0, -float(mid[1])))
                if below is not None:
                    quads[side].append(below)
                if above is not None:
                    quads[side + 2].append(above)
        for q in range(4):
            qlo = np.array([nlo[0] if q % 2 == 0 else mid[0], nlo[1] if q < 2 else mid[1]])
            stack.append((qlo, qlo + 0.5 * nsize, quads[q], depth + 1))
    return splits
