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


def _covered(edges, p, out, half_width, slide, tol) -> bool:
    """Whether the border has an edge with outward normal `out` through p,
    and the border edges along that line cover p's offsets in [slide[0] -
    half_width, slide[1] + half_width] along it."""
    a, b, n = edges
    line = (np.einsum("ij,j->i", n, out) >= 1.0 - ALIGN) & \
        (np.abs(np.einsum("ij,j->i", a - p, out)) <= tol) & \
        (np.abs(np.einsum("ij,j->i", b - p, out)) <= tol)
    if not line.any():
        return False
    u = np.array([-out[1], out[0]])
    lo = np.minimum((a[line] - p) @ u, (b[line] - p) @ u)
    hi = np.maximum((a[line] - p) @ u, (b[line] - p) @ u)
    covered, need = slide[0] - half_width, slide[1] + half_width
    for s, e in sorted(zip(lo, hi)):  # covered: how far from the start they reach
        if e < covered - tol:
            continue
        if s > covered + tol:
            return False  # a gap
        covered = max(covered, e)
        if covered >= need - tol:
            return True
    return False


def _end_tangents(points: np.ndarray):
    """Unit directions of travel at a path's start and end (towards its
    first distinct vertex, from its last distinct one), None where the path
    has no length."""
    moved = np.any(points != points[0], axis=1)
    if not moved.any():
        return None, None
    t0 = points[np.argmax(moved)] - points[0]
    back = np.any(points != points[-1], axis=1)
    t1 = points[-1] - points[len(points) - 1 - np.argmax(back[::-1])]
    return t0 / np.hypot(*t0), t1 / np.hypot(*t1)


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
    counts = data.profile_counts
    starts = np.concatenate([[0], np.cumsum(counts)])
    reach = np.array([np.abs(data.profile_points[s:e, 0]).max()
                      for s, e in zip(starts[:-1], starts[1:])])
    arrays = {int(t): k for k, t in enumerate(data.array_templates)}
    copy_start = np.concatenate([[0], np.cumsum(data.array_counts)]).astype(np.int64)
    first = np.concatenate([[0], np.cumsum(data.path_counts)]).astype(np.int64)
    for i in range(npath):
        if data.path_periodic[i]:
            continue
        pts = data.path_points[first[i]:first[i + 1]].astype(np.float32).astype(np.float64)
        t0, t1 = _end_tangents(pts)
        if t0 is None:
            continue
        scales = data.path_scales[first[i]:first[i + 1]]
        slide, half_width = (0.0, 0.0), reach[data.path_profiles[i]]
        along = None
        if i in arrays:  # every copy: the ends offset by dir (phase + k pitch)
            k = arrays[i]
            c0, c1 = copy_start[k], copy_start[k + 1]
            along = np.asarray(data.array_directions[k], np.float64)
            offsets = data.array_phases[k] + np.array([0, data.array_counts[k] - 1]) * \
                data.array_pitches[k]
            half_width = max(reach[p] for p in set(data.copy_profiles[c0:c1].tolist())) * \
                float(np.max(data.copy_scales[c0:c1]))
            spread = (float(offsets.min()), float(offsets.max()))
        for bit, p, out, scale in ((1, pts[0], -t0, scales[0]), (2, pts[-1], t1, scales[-1])):
            w = half_width * float(scale)
            if along is not None:
                if abs(float(along @ out)) * max(map(abs, spread)) > tol:
                    continue  # the copies' ends leave the border's line
                u = np.array([-out[1], out[0]])
                sign = float(along @ u)
                slide = tuple(sorted((spread[0] * sign, spread[1] * sign)))
            if _covered(edges, p, out, w, slide, tol):
                flags[i] |= bit
    return flags
