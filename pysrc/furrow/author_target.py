"""What `furrow author` engraves on a real asset's mesh: the prim to author
on when the mesh is an instance proxy, the mesh's texture coordinates, and
its UV-to-world scale for lengths given in scene units (--units world).
(The texture coordinates are checked by authoring.check_uv_primvar.)

Instance proxies are read-only and the opinions of an instance's
descendants in the stage's layers are ignored, so grooves on an instanced
mesh are authored on its prototype's source: the prim of the stage that the
instance's one arc (a reference, inherit or specialize to a prim of the
stage's own layers) brings in. Every instance of that source gets the
grooves. Their GrooveSet must then be defined inside the source prim, since
relationship targets outside a referenced prim do not reach its instances.
When the source is not such a prim (an external file's, variants, several
arcs), authoring is refused with the two ways that work.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional

import numpy as np
from pxr import Pcp, Sdf, Usd, UsdGeom

from .delegate.mesh_adapter import translate_mesh

# Larger spread of the local UV-to-world scale over a mesh than this factor
# is reported by --units world (the grooves' world sizes spread as much).
UNIFORM_SCALE_SPREAD = 1.01

_SOURCE_ARCS = (Pcp.ArcTypeReference, Pcp.ArcTypeInherit, Pcp.ArcTypeSpecialize)


@dataclass
class Target:
    mesh: Usd.Prim                  # the prim to author GrooveSurfaceAPI on
    scope: Optional[Sdf.Path]       # grooves must be defined under it (None: anywhere)
    instance: Optional[Usd.Prim]    # the instance whose proxy was named, if any


def resolve_target(prim: Usd.Prim) -> Target:
    """The prim to author on for `prim`; ValueError (one line) when an
    instance proxy has no well-defined source in the stage."""
    if not prim.IsInstanceProxy():
        return Target(prim, None, None)
    instance = prim.GetParent()
    while not instance.IsInstance():
        instance = instance.GetParent()
    relative = prim.GetPath().MakeRelativePath(instance.GetPath())
    source_root = _source_root(instance)
    source = source_root and prim.GetStage().GetPrimAtPath(source_root.AppendPath(relative))
    if not source or source.IsInstanceProxy():
        raise ValueError(
            f"{prim.GetPath()}: is an instance proxy of {instance.GetPath()} (read-only) and its "
            f"prototype has no single source prim in this stage's layers; set instanceable = "
            f"false on {instance.GetPath()}, or engrave the asset that {instance.GetPath()} "
            f"references")
    return Target(source, source_root, instance)


def _source_root(instance: Usd.Prim) -> Optional[Sdf.Path]:
    """The stage prim that the instance's only arc with opinions brings in,
    when that arc is a reference, inherit or specialize into the stage's own
    layers; else None."""
    query = Usd.PrimCompositionQuery.GetDirectRootLayerArcs(instance)
    arcs = [a for a in query.GetCompositionArcs()
            if a.GetArcType() != Pcp.ArcTypeRoot and a.HasSpecs()]
    if len(arcs) != 1 or arcs[0].GetArcType() not in _SOURCE_ARCS:
        return None
    layer = arcs[0].GetTargetLayer()
    if layer is None or not instance.GetStage().HasLocalLayer(layer):
        return None
    return arcs[0].GetTargetPrimPath()


def check_scope(target: Target, what: str, path: Optional[Sdf.Path]) -> None:
    """Refuse a prim (--root, --material) outside the source an instance's
    grooves must live in."""
    if target.scope is None or path is None or path.HasPrefix(target.scope):
        return
    raise ValueError(
        f"{path}: {what} is outside {target.scope}, the source of instance "
        f"{target.instance.GetPath()}: relationship targets outside a referenced prim do not "
        f"reach its instances; give one under {target.scope}")


@dataclass
class UvScale:
    value: float  # scene units per UV unit: sqrt(world area / UV area)
    lo: float     # the smallest and largest local scale over the mesh
    hi: float

    @property
    def uniform(self) -> bool:
        return self.hi <= self.lo * UNIFORM_SCALE_SPREAD


def uv_to_world_scale(mesh: Usd.Prim, uv_primvar: str,
                      time=Usd.TimeCode.EarliestTime()) -> UvScale:
    """The mesh's UV-to-world scale in the world (docs/conventions.md: the
    local s = sqrt(|dP/du x dP/dv|), per triangle as the core computes it),
    combined over the triangles by UV area: sqrt(sum s^2 a / sum a), i.e.
    sqrt(world area / UV area). ValueError when no triangle has UV area."""
    from . import _core  # here: the core loads in ~0.3 s and only --units world needs it
    data = translate_mesh(UsdGeom.Mesh(mesh), time, UsdGeom.XformCache(time), uv_primvar)
    scales = np.zeros(0)
    if len(data.uvs) and len(data.indices):
        scales = _core.uv_to_world_scales(data.points, data.indices, data.uvs)
    uv = data.uvs.astype(np.float64) if len(scales) else np.zeros((0, 3, 2))
    e1, e2 = uv[:, 1] - uv[:, 0], uv[:, 2] - uv[:, 0]
    area = 0.5 * np.abs(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])
    valid = (scales > 0) & (area > 0)
    if not valid.any():
        raise ValueError(f"{mesh.GetPath()}: no triangle has area in primvars:{uv_primvar}, so "
                         f"--units world has no UV-to-world scale to convert with; use --units uv")
    s, area = scales[valid], area[valid]
    return UvScale(math.sqrt(float(np.sum(s * s * area) / np.sum(area))), float(s.min()),
                   float(s.max()))
