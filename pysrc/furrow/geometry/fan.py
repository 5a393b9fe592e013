"""Triangulating a convex polygon that may have straight (180 degree)
vertices, without degenerate triangles and without T-junctions: fan from a
corner whose two neighbours are corners too (then no fan triangle has
three collinear vertices), else from a new centroid vertex."""
import math

STRAIGHT_SIN = 1e-9


def _corners(coords):
    n = len(coords)
    out = []
    for i in range(n):
        (au, av), (bu, bv), (cu, cv) = coords[i - 1], coords[i], coords[(i + 1) % n]
        e1u, e1v, e2u, e2v = bu - au, bv - av, cu - bu, cv - bv
        cr = abs(e1u * e2v - e1v * e2u)
        out.append(cr > STRAIGHT_SIN * math.hypot(e1u, e1v) * math.hypot(e2u, e2v))
    return out


def fan(coords, ids, centroid_vertex):
    """Triangles (id, id, id) of the polygon coords (list of (x, y)) whose
    vertices are ids; centroid_vertex() returns the id of a new vertex at
    the centroid, called only when no suitable corner exists."""
    n = len(ids)
    if n < 3:
        return []
    corner = _corners(coords)
    apex = None
    if all(corner):
        apex = 0
    else:
        for i in range(n):
            if corner[i] and corner[i - 1] and corner[(i + 1) % n]:
                apex = i
                break
    if apex is not None:
        return [(ids[apex], ids[(apex + i) % n], ids[(apex + i + 1) % n]) for i in range(1, n - 1)]
    mid = centroid_vertex()
    return [(mid, ids[i], ids[(i + 1) % n]) for i in range(n)]
