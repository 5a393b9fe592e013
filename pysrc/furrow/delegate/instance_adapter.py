"""Native instances and UsdGeomPointInstancers -> prototypes stored once in
the core plus one transform per placement (Embree instancing).

A prototype is the gathered contents of a subtree (its gprims with
transforms relative to the subtree's root, and any instances nested in it).
Native instances of one USD prototype share a core prototype when their
instance proxies resolve to the same materials (bindings above an instance
may differ between instances); PointInstancer prototypes are keyed by path.
Nesting (an instancer in a prototype, an instance in an instancer's
prototype) is flattened into placements of the innermost prototypes, since
Embree here supports one instancing level: prototypes are still stored once.
"""
from dataclasses import dataclass, field
from typing import Optional

import numpy as np
from pxr import UsdGeom, UsdShade


@dataclass
class Group:
    """What a subtree holds: gprims (prim, 4x4 to the root) and placements
    (Proto, (N, 4, 4) matrices to the root)."""
    gprims: list = field(default_factory=list)
    placements: list = field(default_factory=list)


@dataclass
class Proto:
    core_id: Optional[int]  # the core prototype of its own gprims, None if it has none
    placements: list        # nested (Proto, (K, 4, 4) to this prototype's root)


def as_matrix(m) -> np.ndarray:
    return np.array(m, dtype=np.float64).reshape(4, 4)


def binding_key(prim) -> tuple:
    """The materials a mesh resolves to (its own and its GeomSubsets')."""
    api = UsdShade.MaterialBindingAPI(prim)
    key = [str(api.ComputeBoundMaterial()[0].GetPath())]
    for subset in api.GetMaterialBindSubsets():
        key.append(str(UsdShade.MaterialBindingAPI(subset.GetPrim()).ComputeBoundMaterial()[0]
                       .GetPath()))
    return tuple(key)


def instancer_placements(prim, time):
    """[(prototype prim, (N, 4, 4) matrices to the instancer)] of a
    PointInstancer at `time`: positions, orientations, scales, velocities
    (extrapolated from the nearest sample), the prototypes' own transforms;
    invisibleIds and inactive ids masked out."""
    pi = UsdGeom.PointInstancer(prim)
    xforms = pi.ComputeInstanceTransformsAtTime(
        time, time, UsdGeom.PointInstancer.IncludeProtoXform, UsdGeom.PointInstancer.IgnoreMask)
    ids = np.asarray(pi.GetProtoIndicesAttr().Get(time) or [], np.int64)
    if xforms is None or len(ids) == 0:
        return []
    mats = np.array(xforms, dtype=np.float64).reshape(-1, 4, 4)
    mask = np.asarray(pi.ComputeMaskAtTime(time) or [True] * len(ids), bool)
    n = min(len(ids), len(mats), len(mask))
    ids, mats, mask = ids[:n], mats[:n], mask[:n]
    stage = prim.GetStage()
    out = []
    for j, target in enumerate(pi.GetPrototypesRel().GetForwardedTargets()):
        sel = (ids == j) & mask
        proto = stage.GetPrimAtPath(target)
        if sel.any() and proto:
            out.append((proto, mats[sel]))
    return out


def compose(local: np.ndarray, to_parent: np.ndarray) -> np.ndarray:
    """(N, 4, 4) row-vector matrices followed by (K, 4, 4) ones: (N K, 4, 4)."""
    return np.einsum("nij,kjl->knil", local, to_parent).reshape(-1, 4, 4)


def merged_placements(placements: list) -> list:
    """Consecutive placements of one prototype without nested placements as
    one: the core receives the same instances in the same order, in one
    add_instances call instead of one per instance."""
    out = []
    for proto, mats in placements:
        if out and out[-1][0] is proto and not proto.placements:
            out[-1][1].append(mats)
        else:
            out.append((proto, [mats]))
    return [(proto, mats[0] if len(mats) == 1 else np.concatenate(mats)) for proto, mats in out]
