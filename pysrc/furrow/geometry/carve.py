"""Phase 1: carve every piece's groove into the cell complex.

For each straight piece, the cells near its strip (bounding circles, then
the four boundary half-planes) are split by the strip boundary (the two end
lines and the two outer breaklines); the part inside is split by the inner
breaklines b = s b_k, and each resulting cell records (piece, facet k).
Splits are restricted to cells that meet the strip, so distant grooves do
not cut each other's cells. Afterwards every cell lies inside one facet
region or outside the strip of every piece: over a cell each groove that
covers it is one plane (strip.py).
"""
import numpy as np

from .cell_complex import CellComplex
from .strip import Strip


def carve(cx: CellComplex, strips):
    if len(strips) > 32:  # bucket the cells by the typical strip size
        polys = [np.array(s.polygon) for s in strips]
        lo = np.min([p.min(0) for p in polys], axis=0)
        hi = np.max([p.max(0) for p in polys], axis=0)
        size = float(np.median([np.ptp(p, axis=0).max() for p in polys]))
        extent = float((hi - lo).max())
        cx.use_grid(lo, hi, max(size, extent / 512.0, 1e-12))
    for strip in strips:
        carve_strip(cx, strip)


def carve_strip(cx: CellComplex, strip: Strip):
    poly = strip.polygon
    box = (min(p[0] for p in poly), min(p[1] for p in poly),
           max(p[0] for p in poly), max(p[1] for p in poly))
    for c in cx.near(strip.p0, strip.T, strip.B, (strip.t_lo, strip.t_hi),
                     (strip.b_lo, strip.b_hi), box):
        if cx.cells[c] is None or any(cx.outside(c, h) for h in strip.boundary):
            continue
        cur = c
        for half_plane in strip.boundary:       # keep the inside (negative) part
            cur, _ = cx.split(cur, half_plane)
            if cur is None:
                break
        if cur is None:
            continue
        lines = strip.breaklines
        last = len(lines) - 2                     # facets 0 .. last
        for k in range(1, last + 1):
            below, cur = cx.split(cur, lines[k])  # below: b < s b_k, facet k-1
            if below is not None:
                cx.add_member(below, (strip.piece, _solid(strip, k - 1)))
            if cur is None:
                break
        if cur is not None:
            cx.add_member(cur, (strip.piece, _solid(strip, last)))


def _solid(strip: Strip, k):
    """Facet k, or the nearest non-vertical facet before it (a cell can only
    land on a vertical facet's zero-width region through rounding)."""
    while strip.planes[k] is None and k > 0:
        k -= 1
    while strip.planes[k] is None:
        k += 1
    return k
