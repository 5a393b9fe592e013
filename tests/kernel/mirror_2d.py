"""An exact 2-D reference for mirror grooves (paper section 6.1), written
independently of the renderer: rays of an orthographic camera whose view
lies in the grooves' cross-section plane are traced one by one through the
surface's world-space polyline (numpy, every reflection followed), each
reflection scaled by the facet's Fresnel reflectance, until the ray leaves
the surface and sees a uniform dome of radiance 1. A pixel column is the
mean over its rays (the box filter), with `rays` rays per column at their
strata's midpoints."""
import numpy as np


def section_polyline(groove_xs, profile, scale, half_width=1.0):
    """The surface as one polyline over world x: ground from -half_width to
    +half_width at height 0, with `profile` ((b, w) in UV units, b
    increasing) placed at each groove centre x (world) and scaled by `scale`
    (world units per UV unit). The grooves run along +v, so b = B . uv with
    B = W x T points along -x. Grooves must not overlap."""
    pts = [(-half_width, 0.0)]
    for x in sorted(groove_xs):
        for b, w in reversed(profile):
            pts.append((x - scale * b, scale * w))
    pts.append((half_width, 0.0))
    return np.array(pts, dtype=np.float64)


def first_hits(a, e, org, d, last):
    """For rays org + t d (n, 2) against the segments a + s e: the index of
    the first segment each meets (t > 1e-9, not the one it leaves from,
    `last`) and its t (inf: none)."""
    # solve [d, -e] (t, s) = a - o per ray and segment
    den = d[:, None, 0] * (-e[None, :, 1]) - d[:, None, 1] * (-e[None, :, 0])
    rx = a[None, :, 0] - org[:, None, 0]
    ry = a[None, :, 1] - org[:, None, 1]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (rx * (-e[None, :, 1]) - ry * (-e[None, :, 0])) / den
        s = (d[:, None, 0] * ry - d[:, None, 1] * rx) / den
    ok = (np.abs(den) > 1e-15) & (t > 1e-9) & (s >= 0) & (s <= 1)
    ok &= np.arange(len(a))[None, :] != last[:, None]
    t = np.where(ok, t, np.inf)
    j = np.argmin(t, axis=1)
    return j, t[np.arange(len(org)), j]


def trace(points, origins, direction, reflectance, max_depth):
    """Radiance of rays from `origins` (n, 2) along unit `direction` (2,):
    each hit multiplies by reflectance(cos_incidence); a ray that meets
    nothing sees radiance 1; one that needs more than max_depth
    reflections ends black (0)."""
    n = len(origins)
    org = np.asarray(origins, dtype=np.float64).copy()
    d = np.tile(np.asarray(direction, dtype=np.float64), (n, 1))
    throughput = np.ones(n)
    result = np.zeros(n)
    alive = np.ones(n, dtype=bool)
    a, b = points[:-1], points[1:]
    e = b - a
    normal = np.stack([-e[:, 1], e[:, 0]], axis=1)
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    last = np.full(n, -1)
    for depth in range(max_depth + 2):
        idx = np.nonzero(alive)[0]
        if len(idx) == 0:
            break
        j, tj = first_hits(a, e, org[idx], d[idx], last[idx])
        escaped = ~np.isfinite(tj)
        result[idx[escaped]] = throughput[idx[escaped]]
        alive[idx[escaped]] = False
        hit = idx[~escaped]
        if depth == max_depth:  # the budget is spent: what would follow is black
            alive[hit] = False
            break
        jh = j[~escaped]
        nrm = normal[jh]
        dh = d[hit]
        cos = -np.sum(dh * nrm, axis=1)
        org[hit] = org[hit] + dh * tj[~escaped][:, None]
        d[hit] = dh + 2.0 * cos[:, None] * nrm
        throughput[hit] *= reflectance(np.abs(cos))
        last[hit] = jh
    return result


def columns(points, tilt_deg, columns, x_range, rays=2048, reflectance=lambda c: 0.8,
            max_depth=8):
    """Per pixel column of an orthographic camera looking down, tilted by
    tilt_deg about the groove direction (towards +x), whose columns split
    the base line x in [x_range[0], x_range[1]] evenly: the mean radiance."""
    t = np.radians(tilt_deg)
    direction = np.array([-np.sin(t), -np.cos(t)])
    lo, hi = x_range
    edges = np.linspace(lo, hi, columns + 1)
    out = np.zeros(columns)
    for c in range(columns):
        x0 = edges[c] + (np.arange(rays) + 0.5) / rays * (edges[c + 1] - edges[c])
        # start well above the surface on the ray that crosses height 0 at x0
        back = 10.0 / -direction[1]
        origins = np.stack([x0, np.zeros(rays)], axis=1) - direction[None, :] * back
        out[c] = trace(points, origins, direction, reflectance, max_depth).mean()
    return out


def schlick(f0, f90, cos):
    m = np.clip(1.0 - cos, 0.0, 1.0)
    return f0 + (f90 - f0) * m ** 5


def trace_glass(points, origins, direction, ior, gain, f0, f90, max_depth, mirror=True):
    """As trace() for a dielectric below the polyline (the solid is under
    the surface): every hit splits a ray into a reflected one (Schlick's
    Fresnel F with the cosine on the air side; only when `mirror`) and a
    refracted one ((1 - F) x gain, Snell's law with index `ior`); total
    internal reflection sends the refracted share back with the reflection.
    A ray that meets nothing, on either side, sees radiance 1."""
    a, b = points[:-1], points[1:]
    e = b - a
    normal = np.stack([-e[:, 1], e[:, 0]], axis=1)
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)  # towards the air
    org = np.asarray(origins, dtype=np.float64)
    d = np.tile(np.asarray(direction, dtype=np.float64), (len(org), 1))
    w = np.ones(len(org))
    src = np.arange(len(org))  # which primary ray each one belongs to
    last = np.full(len(org), -1)
    result = np.zeros(len(org))
    for depth in range(max_depth + 1):
        if len(org) == 0:
            break
        j, tj = first_hits(a, e, org, d, last)
        esc = ~np.isfinite(tj)
        np.add.at(result, src[esc], w[esc])
        hit = ~esc
        if depth == max_depth or not hit.any():
            break
        org, d, w, src, j, tj = org[hit], d[hit], w[hit], src[hit], j[hit], tj[hit]
        p = org + d * tj[:, None]
        n = normal[j]
        dn = np.sum(d * n, axis=1)
        inside = dn > 0
        nn = np.where(inside[:, None], -n, n)  # on the incident side
        ci = np.abs(dn)
        eta = np.where(inside, ior, 1.0 / ior)
        sin2 = eta ** 2 * (1.0 - ci ** 2)
        tir = sin2 >= 1.0
        ct = np.sqrt(np.clip(1.0 - sin2, 0.0, 1.0))
        F = schlick(f0, f90, np.where(inside & ~tir, ct, ci))
        refl_w = (F if mirror else np.zeros_like(F)) + np.where(tir, (1 - F) * gain, 0.0)
        refr_w = np.where(tir, 0.0, (1 - F) * gain)
        r_dir = d - 2.0 * np.sum(d * nn, axis=1)[:, None] * nn
        t_dir = eta[:, None] * d + (eta * ci - ct)[:, None] * nn
        keep_r = refl_w * w > 1e-9
        keep_t = refr_w * w > 1e-9
        org = np.concatenate([p[keep_r], p[keep_t]])
        d = np.concatenate([r_dir[keep_r], t_dir[keep_t]])
        w = np.concatenate([(w * refl_w)[keep_r], (w * refr_w)[keep_t]])
        src = np.concatenate([src[keep_r], src[keep_t]])
        last = np.concatenate([j[keep_r], j[keep_t]])
    return result


def glass_columns(points, tilt_deg, columns, x_range, ior, gain, f0, f90, rays=512,
                  max_depth=8, mirror=True):
    """columns() for a glass surface (trace_glass)."""
    t = np.radians(tilt_deg)
    direction = np.array([-np.sin(t), -np.cos(t)])
    edges = np.linspace(x_range[0], x_range[1], columns + 1)
    out = np.zeros(columns)
    for c in range(columns):
        x0 = edges[c] + (np.arange(rays) + 0.5) / rays * (edges[c + 1] - edges[c])
        back = 10.0 / -direction[1]
        origins = np.stack([x0, np.zeros(rays)], axis=1) - direction[None, :] * back
        out[c] = trace_glass(points, origins, direction, ior, gain, f0, f90, max_depth,
                             mirror).mean()
    return out
