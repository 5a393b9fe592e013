"""Procedural groove arrays as explicit paths, for the geometry method.

The geometry method is the reference: it builds every groove as triangles,
so each copy of an array (groove:array:*, docs/grooves.md) becomes the path
it stands for, in place of its template (the set order is kept, as if the
copies had been authored). A copy is the template's float32 vertices plus
its offset in float64, as the grooves method places it.
"""
import dataclasses

import numpy as np

from ..resources import BYTES_PER_PATH_VERTEX


def expand_arrays(gdata, budget=None):
    """GrooveSurfaceData with every array replaced by its copies (gdata
    itself when it has none); the copies' vertices are counted in `budget`
    (resources.MemoryBudget) first."""
    if not len(gdata.array_counts):
        return gdata
    starts = np.concatenate(([0], np.cumsum(gdata.path_counts)))
    templates = gdata.array_templates
    if budget is not None:
        vertices = int(np.sum(gdata.array_counts.astype(np.int64)
                              * gdata.path_counts[templates]))
        budget.add(vertices * BYTES_PER_PATH_VERTEX,
                   f"the groove arrays' {int(gdata.array_counts.sum())} copies as paths "
                   "(geometry method)")
    first_copy = np.concatenate(([0], np.cumsum(gdata.array_counts)))
    parts = {name: [] for name in ("points", "counts", "profiles", "scales", "cubic", "periodic")}

    def keep(p0, p1):  # explicit paths [p0, p1) as they are
        v0, v1 = starts[p0], starts[p1]
        for name, values in (("points", gdata.path_points[v0:v1]),
                             ("counts", gdata.path_counts[p0:p1]),
                             ("profiles", gdata.path_profiles[p0:p1]),
                             ("scales", gdata.path_scales[v0:v1]),
                             ("cubic", gdata.path_cubic[p0:p1]),
                             ("periodic", gdata.path_periodic[p0:p1])):
            parts[name].append(values)

    previous = 0
    for a in np.argsort(templates, kind="stable"):
        t, n = int(templates[a]), int(gdata.array_counts[a])
        keep(previous, t)
        previous = t + 1
        v0, v1 = starts[t], starts[t + 1]
        template = gdata.path_points[v0:v1].astype(np.float32).astype(np.float64)
        u = gdata.array_phases[a] + np.arange(n) * gdata.array_pitches[a]
        offsets = u[:, None] * gdata.array_directions[a][None, :]
        copies = slice(first_copy[a], first_copy[a + 1])
        parts["points"].append((template[None] + offsets[:, None]).reshape(-1, 2))
        parts["counts"].append(np.full(n, v1 - v0, np.int32))
        parts["profiles"].append(gdata.copy_profiles[copies])
        parts["scales"].append((gdata.path_scales[v0:v1][None]
                                * gdata.copy_scales[copies][:, None]).reshape(-1))
        parts["cubic"].append(np.full(n, gdata.path_cubic[t]))
        parts["periodic"].append(np.full(n, gdata.path_periodic[t]))
    keep(previous, len(gdata.path_counts))
    empty = type(gdata)(**{f.name: getattr(gdata, f.name) for f in dataclasses.fields(gdata)
                           if not f.name.startswith(("array_", "copy_"))})
    return dataclasses.replace(
        empty, path_points=np.concatenate(parts["points"]),
        path_counts=np.concatenate(parts["counts"]).astype(np.int32),
        path_profiles=np.concatenate(parts["profiles"]).astype(np.int32),
        path_scales=np.concatenate(parts["scales"]),
        path_cubic=np.concatenate(parts["cubic"]).astype(np.int32),
        path_periodic=np.concatenate(parts["periodic"]).astype(np.int32))
