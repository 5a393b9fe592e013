"""GrooveSurfaceAPI / GrooveSet / GrooveProfile -> compact C++ groove data.

The prims were validated first (furrow.validation, the same rules as
`furrow validate`), so this adapter only flattens: every set of a surface
is concatenated into one array per quantity, profiles are numbered across
sets, and facet materials are resolved to core material indices (-1 in the
schema, "the surface's own material", becomes the mesh's material).
"""
from dataclasses import dataclass, field
from typing import Optional

import numpy as np
from pxr import Usd, UsdShade

from .. import _core
from ..errors import FurrowError
from ..usd_arrays import array_length, read_array
from ..resources import (BYTES_PER_ARRAY_COPY, BYTES_PER_GRID_CELL, BYTES_PER_PATH_VERTEX,
                         MemoryBudget)
from .groove_borders import open_path_ends, uv_border
from .limits import Limits
from .material_adapter import MaterialTable


def _targets(prim, rel_name):
    rel = prim.GetRelationship(rel_name)
    return rel.GetForwardedTargets() if rel else []


class _Profiles:
    """Profiles of one surface, numbered in first-use order."""

    def __init__(self, stage, materials: MaterialTable, surface_material: int, limits: Limits,
                 time):
        self.stage, self.materials, self.surface_material = stage, materials, surface_material
        self.limits, self.time = limits, time
        self.index, self.points, self.counts, self.facet_materials = {}, [], [], []

    def index_of(self, path) -> int:
        if path not in self.index:
            prim = self.stage.GetPrimAtPath(path)
            t = self.time
            self.limits.check("profile_points", array_length(prim, "points", t), prim, "points")
            pts = read_array(prim, "points", np.float64, 2, t)
            nfacets = len(pts) - 1
            fmi = read_array(prim, "facetMaterialIndices", np.int64, time=t)
            if len(fmi) == 0:
                fmi = np.full(nfacets, -1)
            mats = [self.materials.index_of(UsdShade.Material(self.stage.GetPrimAtPath(t)))
                    for t in _targets(prim, "materials")]
            lut = np.array(mats + [self.surface_material], dtype=np.int32)  # -1 -> last entry
            self.index[path] = len(self.counts)
            self.points.append(pts)
            self.counts.append(len(pts))
            self.facet_materials.append(lut[fmi])
        return self.index[path]


@dataclass
class GrooveSurfaceData:
    """One grooved surface, flattened (the input of both render methods).

    Profiles: profile_points (P, 2) (b, w) UV units, profile_counts (nprof,),
    facet_materials (sum(counts - 1),) core material ids (never -1 for "the
    surface": resolved to surface_material). Paths: path_points (V, 2) UV,
    path_counts, path_profiles, path_cubic, path_periodic (npath,),
    path_scales (V,). Procedural arrays (groove:array:*): per array the
    index of its template path (drawn only as copies), count, unit
    direction (A, 2), pitch and phase (UV); per copy its scale factor and
    profile (copy_scales, copy_profiles, sum(array_counts)).
    """
    profile_points: np.ndarray
    profile_counts: np.ndarray
    facet_materials: np.ndarray
    path_points: np.ndarray
    path_counts: np.ndarray
    path_profiles: np.ndarray
    path_scales: np.ndarray
    path_cubic: np.ndarray
    path_periodic: np.ndarray
    grid: tuple
    repeat: bool
    surface_material: int
    array_templates: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int32))
    array_counts: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int32))
    array_directions: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    array_pitches: np.ndarray = field(default_factory=lambda: np.zeros(0))
    array_phases: np.ndarray = field(default_factory=lambda: np.zeros(0))
    copy_scales: np.ndarray = field(default_factory=lambda: np.zeros(0))
    copy_profiles: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int32))


class _Arrays:
    """The procedural arrays of one surface's sets, in set order."""

    def __init__(self):
        self.templates, self.counts, self.directions, self.pitches, self.phases = [], [], [], [], []
        self.scales, self.profiles = [], []

    def add(self, gset, template: int, profile_ids: np.ndarray, template_profile: int,
            budget: MemoryBudget, time) -> None:
        """The array of set `gset` (validated: one template path, at index
        `template` among the surface's paths), if it has one."""
        attr = gset.GetAttribute("groove:array:count")
        if not (attr and attr.HasAuthoredValue()):
            return
        count = int(attr.Get(time))
        budget.add(count * BYTES_PER_ARRAY_COPY, f"{count} copies of a groove array",
                   prim=str(gset.GetPath()), prop="groove:array:count")
        d = np.array(gset.GetAttribute("groove:array:direction").Get(time), np.float64)
        scales = read_array(gset, "groove:array:scales", np.float64, time=time)
        idx = read_array(gset, "groove:array:profileIndices", np.int64, time=time)
        self.templates.append(template)
        self.counts.append(count)
        self.directions.append(d / np.hypot(*d))
        self.pitches.append(float(gset.GetAttribute("groove:array:pitch").Get(time)))
        self.phases.append(float(gset.GetAttribute("groove:array:phase").Get(time)))
        self.scales.append(scales if len(scales) else np.ones(count))
        self.profiles.append(profile_ids[idx] if len(idx) else np.full(count, template_profile))

    def fields(self) -> dict:
        if not self.counts:
            return {}
        return dict(array_templates=np.array(self.templates, np.int32),
                    array_counts=np.array(self.counts, np.int32),
                    array_directions=np.array(self.directions, np.float64),
                    array_pitches=np.array(self.pitches), array_phases=np.array(self.phases),
                    copy_scales=np.concatenate(self.scales),
                    copy_profiles=np.concatenate(self.profiles).astype(np.int32))


def read_groove_surface(stage: Usd.Stage, mesh_prim, materials: MaterialTable,
                        surface_material: int, budget: MemoryBudget,
                        time=Usd.TimeCode.Default()) -> Optional[GrooveSurfaceData]:
    """The grooves of one mesh at `time` (profiles, paths and scales may be
    time-sampled), or None when it has no groove paths. The path data and
    the grid are counted in `budget` before they are built."""
    limits = Limits.from_env()
    profiles = _Profiles(stage, materials, surface_material, limits, time)
    path_points, path_counts, path_profiles, path_scales, cubic, periodic = [], [], [], [], [], []
    arrays = _Arrays()
    vertices = paths = 0
    for set_path in _targets(mesh_prim, "groove:sets"):
        gset = stage.GetPrimAtPath(set_path)
        limits.check("paths_per_set", array_length(gset, "curveVertexCounts", time), gset,
                     "curveVertexCounts")
        vertices += array_length(gset, "points", time)
        limits.check("path_vertices", vertices, gset, "points")
        budget.add(array_length(gset, "points") * BYTES_PER_PATH_VERTEX,
                   "the set's groove paths", prim=str(gset.GetPath()), prop="points")
        counts = read_array(gset, "curveVertexCounts", np.int64, time=time)
        if len(counts) == 0:
            continue
        points = read_array(gset, "points", np.float64, 2, time)
        prof_paths = _targets(gset, "profiles")
        prof_ids = np.array([profiles.index_of(p) for p in prof_paths], dtype=np.int32)
        idx = read_array(gset, "profileIndices", np.int64, time=time)
        if len(idx) == 0:
            idx = np.zeros(len(counts), np.int64)
        elif len(idx) == 1:
            idx = np.full(len(counts), idx[0])
        scales = read_array(gset, "scales", np.float64, time=time)
        if len(scales) == 0:
            scales = np.ones(len(points))
        is_cubic = gset.GetAttribute("type").Get(time) == "bezier"
        is_periodic = gset.GetAttribute("wrap").Get(time) == "periodic"
        arrays.add(gset, paths, prof_ids, int(prof_ids[idx[0]]), budget, time)
        paths += len(counts)
        path_points.append(points)
        path_counts.append(counts)
        path_profiles.append(prof_ids[idx])
        path_scales.append(scales)
        cubic.append(np.full(len(counts), is_cubic, np.int32))
        periodic.append(np.full(len(counts), is_periodic, np.int32))
    if not path_counts:
        return None
    grid_attr = mesh_prim.GetAttribute("groove:gridResolution")
    grid = tuple(grid_attr.Get()) if grid_attr and grid_attr.HasValue() else (0, 0)
    budget.add(float(grid[0]) * float(grid[1]) * BYTES_PER_GRID_CELL,
               f"a {grid[0]}x{grid[1]} groove grid", prim=str(mesh_prim.GetPath()),
               prop="groove:gridResolution")
    wrap_attr = mesh_prim.GetAttribute("groove:uvWrap")
    return GrooveSurfaceData(
        profile_points=np.concatenate(profiles.points),
        profile_counts=np.array(profiles.counts, np.int32),
        facet_materials=np.concatenate(profiles.facet_materials).astype(np.int32),
        path_points=np.concatenate(path_points),
        path_counts=np.concatenate(path_counts).astype(np.int32),
        path_profiles=np.concatenate(path_profiles).astype(np.int32),
        path_scales=np.concatenate(path_scales),
        path_cubic=np.concatenate(cubic),
        path_periodic=np.concatenate(periodic),
        grid=(int(grid[0]), int(grid[1])),
        repeat=bool(wrap_attr and wrap_attr.Get() == "repeat"),
        surface_material=surface_material, **arrays.fields())


def add_groove_surface(core, data: GrooveSurfaceData, prim_path: str, uv_triangles) -> int:
    """Hand one surface's grooves to the core; returns its surface index.
    uv_triangles: the base mesh's corner UVs (T, 3, 2), whose border tells
    which path ends are none (groove_borders.py)."""
    open_ends = open_path_ends(data, uv_triangles)
    try:
        return _core.add_groove_surface(
            core, data.profile_points, data.profile_counts, data.facet_materials,
            data.path_points, data.path_counts, data.path_profiles, data.path_scales,
            data.path_cubic, data.path_periodic, grid=data.grid, repeat=data.repeat,
            surface_material=data.surface_material, array_templates=data.array_templates,
            array_counts=data.array_counts, array_directions=data.array_directions,
            array_pitches=data.array_pitches, array_phases=data.array_phases,
            copy_scales=data.copy_scales, copy_profiles=data.copy_profiles,
            path_open_ends=open_ends, uv_border=uv_border(uv_triangles))
    except ValueError as e:
        raise FurrowError(str(e), prim=prim_path, prop="groove:sets") from None
