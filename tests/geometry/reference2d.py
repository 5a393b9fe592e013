"""A dense 2-D reference for straight parallel grooves seen in their
cross-section plane (orthographic camera and distant light in that plane),
written in numpy from the surface definition, independent of furrow's
geometry builder and renderer: each pixel's footprint is sampled densely
along B, each ray finds its first hit on the section polyline (world y, z),
a shadow ray towards the light tests the polyline again, and the facet is
shaded with UsdPreviewSurface (furrow._core.PreviewSurface().evaluate, the
core's own BRDF evaluation, cosine included)."""
import numpy as np


def section_polyline(centres, profile, scale, v0, v1, size):
    """World (y, z) vertices of the section of non-overlapping parallel
    grooves at UV v = centres with profile (b, w) (UV units), on the plane
    mapping v in [0, 1] to y in [-size, size] (world per UV = 2 size),
    covering v in [v0, v1]. Facet k of groove g is segment index recorded in
    `owner` (-1 = ground)."""
    s = 2.0 * size
    pts, owner = [(v0, 0.0)], []
    for c in sorted(centres):
        for k, (b, w) in enumerate(profile):
            pts.append((c + scale * b, scale * w))
            owner.append(-1 if k == 0 else k - 1)
    pts.append((v1, 0.0))
    owner.append(-1)
    uv = np.array(pts, float)
    return np.stack([-size + s * uv[:, 0], s * uv[:, 1]], -1), np.array(owner)


def _first_hit(org, d, seg_a, seg_b):
    """Per ray (m, 2) origin and direction (2,): (t, segment) of the first
    hit among segments a -> b (n, 2); t = inf where none."""
    e = seg_b - seg_a                                   # (n, 2)
    denom = d[0] * e[:, 1] - d[1] * e[:, 0]             # (n,)
    rel = seg_a[None, :, :] - org[:, None, :]           # (m, n, 2)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (rel[..., 0] * e[:, 1] - rel[..., 1] * e[:, 0]) / denom
        u = (rel[..., 0] * d[1] - rel[..., 1] * d[0]) / denom
    ok = (np.abs(denom) > 1e-15) & (u >= 0) & (u <= 1) & (t > 1e-9)
    t = np.where(ok, t, np.inf)
    seg = np.argmin(t, axis=1)
    return t[np.arange(len(org)), seg], seg


def render_rows(poly, owner, materials, origins, direction, to_light, irradiance):
    """Mean radiance (RGB) over each row's rays: origins (rows, k, 2) world
    (y, z), direction (2,) shared (orthographic), to_light (2,) in the
    section plane. materials[owner index + 1] -> PreviewSurface (index 0 =
    ground)."""
    a, b = poly[:-1], poly[1:]
    e = b - a
    normals = np.stack([-e[:, 1], e[:, 0]], -1)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    rows = []
    view = -direction / np.linalg.norm(direction)
    light = to_light / np.linalg.norm(to_light)
    cache = {}
    for row in origins:
        t, seg = _first_hit(row, direction, a, b)
        hit = np.isfinite(t)
        p = row + t[:, None] * direction
        n = normals[seg]
        flip = (n @ view) < 0                          # two-sided: face the viewer
        n[flip] = -n[flip]
        ts, _ = _first_hit(p + 1e-7 * n, light, a, b)
        lit = hit & ~np.isfinite(ts) & ((n @ light) > 0)
        rad = np.zeros((len(row), 3))
        for i in np.nonzero(lit)[0]:
            key = (int(seg[i]), bool(flip[i]))
            if key not in cache:
                mat = materials[int(owner[seg[i]]) + 1]
                nn = [0.0, float(n[i, 0]), float(n[i, 1])]
                dif, spec = mat.evaluate(nn, [0.0, float(view[0]), float(view[1])],
                                         [0.0, float(light[0]), float(light[1])])
                cache[key] = (np.array(dif) + np.array(spec)) * irradiance
            rad[i] = cache[key]
        rows.append(rad.mean(axis=0))
    return np.array(rows)
