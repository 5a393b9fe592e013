"""Path ends on the base mesh's UV border (docs/grooves.md, "Ends on the
surface's border").

A groove drawn from edge to edge of a surface ends exactly where the
surface does. Its end facets (the perpendicular half groove beyond the end
point, section 5) would lie off the surface, where the geometry method's
triangles have nothing: carved into the surface, the groove is an open
notch in its border. So the grooves method treats such an end as no end at
all: the groove runs off the surface, section 5 is not called for there,
and footprints on the border are evaluated as section 4's. An end counts
when it lies on a border edge of the mesh's UV triangles (seams included:
across one the other side has other UVs), the groove leaves the surface
there at right angles (so that its end facets lie wholly beyond the edge),
and the border runs straight for the groove's half-width on either side.
For an array's template the test holds for every copy: the copies' ends
slide along the border. Surfaces with uvWrap repeat tile the pattern and
keep every end.
"""
import numpy as np

# UV distances below TOLERANCE x max(1, the UV extent) are zero (paths are
# float32); directions within ALIGN of 1 - |cos| are parallel.
TOLERANCE = 1e-6
ALIGN = 1e-9
# Ends times border edges above this are not tested (every end kept): the
# test is one vectorised pass over the edges per end.
MAX_WORK = 50_000_000


def border_edges(uv_triangles: np.ndarray):
    """(a, b, n): the border edges of UV triangles (T, 3, 2), those used by
    one triangle, from a to b, with n their unit normals pointing away from
    the triangle."""
    tri = np.asarray(uv_triangles, np.float64).reshape(-1, 3, 2)
    a = tri[:, [0, 1, 2]].reshape(-1, 2)
    b = tri[:, [1, 2, 0]].reshape(-1, 2)
    opposite = tri[:, [2, 0, 1]].reshape(-1, 2)
    swap = (a[:, 0] > b[:, 0]) | ((a[:, 0] == b[:, 0]) & (a[:, 1] > b[:, 1]))
    key = np.where(swap[:, None], np.concatenate([b, a], 1), np.concatenate([a, b], 1))
    _, first, counts = np.unique(key, axis=0, return_index=True, return_counts=True)
    one = first[counts == 1]
    a, b, opposite = a[one], b[one], opposite[one]
    d = b - a
    length = np.hypot(d[:, 0], d[:, 1])
    keep = length > 0
    a, b, opposite, d, length = a[keep], b[keep], opposite[keep], d[keep], length[keep]
    n = np.stack([d[:, 1], -d[:, 0]], 1) / length[:, None]
    n *= np.where(np.einsum("ij,ij->i", opposite - a, n) > 0, -1.0, 1.0)[:, None]
    return a, b, n


def uv_border(uv_triangles: np.ndarray) -> np.ndarray:
    """The border edges of UV triangles as (E, 4) rows (a, b), each turned
    so that the surface lies on its left: what the core bounds the
    surface's facets by (grooves/uv_domain.h; a convex border only)."""
    if len(uv_triangles) == 0:
        return np.zeros((0, 4))
    a, b, n = border_edges(uv_triangles)
    d = b - a
    right = n[:, 0] * d[:, 1] - n[:, 1] * d[:, 0] > 0  # the outward normal on d's right
    return np.where(right[:, None], np.concatenate([a, b], 1), np.concatenate([b, a], 1))


def _border_lines(edges, tol):
    """The border as straight lines: (normal, offset, merged [lo, hi]
    intervals along the line's direction (-n.y, n.x)) for each set of border
    edges on one line with one outward normal."""
    a, b, n = edges
    lines = []
    used = np.zeros(len(a), bool)
    for i in range(len(a)):
        if used[i]:
            continue
        c = float(n[i] @ a[i])
        same = ~used & (n @ n[i] >= 1.0 - ALIGN) & (np.abs(a @ n[i] - c) <= tol) & \
            (np.abs(b @ n[i] - c) <= tol)
        used |= same
        u = np.array([-n[i][1], n[i][0]])
        ta, tb = a[same] @ u, b[same] @ u
        merged = []
        for lo, hi in sorted(zip(np.minimum(ta, tb), np.maximum(ta, tb))):
            if merged and lo <= merged[-1][1] + tol:
                merged[-1][1] = max(merged[-1][1], hi)
            else:
                merged.append([lo, hi])
        lines.append((n[i], c, np.array(merged)))
    return lines


def _first_moves(points, first, last):
    """Per path [first, last] (inclusive vertex indices, first rising): the
    index of its first vertex that differs from the one before it, -1 if
    none (the path has no length)."""
    moved = np.any(points[1:] != points[:-1], axis=1)  # vertex k+1 differs from k
    idx = np.where(moved, np.arange(1, len(points)), len(points))
    out = np.full(len(first), -1)
    for_paths = last > first
    if len(idx) and for_paths.any():
        # the smallest k in (first, last] whose vertex moved from its predecessor
        mins = np.minimum.reduceat(np.append(idx, len(points)), first[for_paths])
        ok = mins <= last[for_paths]
        out[np.nonzero(for_paths)[0][ok]] = mins[ok]
    return out


def open_path_ends(data, uv_triangles: np.ndarray) -> np.ndarray:
    """Per path of data (GrooveSurfaceData): bit 0 set when its start, bit 1
    when its end, lies on the UV border as the module's docstring says."""
    npath = len(data.path_counts)
    flags = np.zeros(npath, np.int32)
    if data.repeat or npath == 0 or len(uv_triangles) == 0:
        return flags
    edges = border_edges(uv_triangles)
    if len(edges[0]) == 0 or 2 * npath * len(edges[0]) > MAX_WORK:
        return flags
    uv = np.asarray(uv_triangles, np.float64).reshape(-1, 2)
    tol = TOLERANCE * max(1.0, float(np.max(uv.max(0) - uv.min(0))))
    pts = np.asarray(data.path_points, np.float32).astype(np.float64)  # as the core stores them
    first = np.concatenate([[0], np.cumsum(data.path_counts)[:-1]]).astype(np.int64)
    last = first + np.asarray(data.path_counts, np.int64) - 1
    # Directions of travel at each end: from the start to its first moving
    # vertex, into the end from its last one (the same search, reversed).
    k0 = _first_moves(pts, first, last)
    rev = pts[::-1]  # the paths reversed, in reverse order (reduceat wants rising starts)
    k1 = _first_moves(rev, (len(pts) - 1 - last)[::-1], (len(pts) - 1 - first)[::-1])[::-1]
    moving = (k0 >= 0) & ~np.asarray(data.path_periodic, bool)
    t0 = pts[np.maximum(k0, 0)] - pts[first]
    t1 = pts[last] - rev[np.maximum(k1, 0)]
    # Half-widths: the profile's largest |b| times the scale at the end
    # (an array's copies: their largest profile and copy scale).
    counts = np.asarray(data.profile_counts)
    reach = np.maximum.reduceat(np.abs(data.profile_points[:, 0]),
                                np.concatenate([[0], np.cumsum(counts)[:-1]]))
    width = reach[data.path_profiles].astype(np.float64)
    slide = np.zeros((npath, 2))  # each copy's offset range along the array's direction
    along = np.zeros((npath, 2))
    copy_start = np.concatenate([[0], np.cumsum(data.array_counts)]).astype(np.int64)
    for k, t in enumerate(np.asarray(data.array_templates, np.int64)):
        c0, c1 = copy_start[k], copy_start[k + 1]
        width[t] = reach[np.unique(data.copy_profiles[c0:c1])].max() * \
            float(np.max(data.copy_scales[c0:c1]))
        offsets = data.array_phases[k] + np.array([0, data.array_counts[k] - 1]) * \
            data.array_pitches[k]
        slide[t] = (offsets.min(), offsets.max())
        along[t] = data.array_directions[k]
    scales = np.asarray(data.path_scales, np.float64)
    for bit, p, t, scale in ((1, pts[first], -t0, scales[first]), (2, pts[last], t1, scales[last])):
        length = np.hypot(t[:, 0], t[:, 1])
        ok = moving & (length > 0)
        out = t / np.where(length > 0, length, 1.0)[:, None]
        w = width * scale
        spread = np.max(np.abs(slide), axis=1)
        # The copies' ends stay on the border's line only if the array
        # slides along it.
        ok &= np.abs(np.einsum("ij,ij->i", along, out)) * spread <= tol
        for n, c, merged in _border_lines(edges, tol):
            on = ok & (out @ n >= 1.0 - ALIGN) & (np.abs(p @ n - c) <= tol)
            if not on.any():
                continue
            u = np.array([-n[1], n[0]])
            sign = along[on] @ u
            s0, s1 = slide[on, 0] * sign, slide[on, 1] * sign
            lo = p[on] @ u + np.minimum(s0, s1) - w[on]
            hi = p[on] @ u + np.maximum(s0, s1) + w[on]
            j = np.searchsorted(merged[:, 0], lo + tol, side="right") - 1
            inside = (j >= 0) & (hi <= merged[np.maximum(j, 0), 1] + tol)
            flags[np.nonzero(on)[0][inside]] |= bit
    return flags
