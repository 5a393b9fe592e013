"""Author furrow grooves (schemas/schema.usda) from Python.

Grooves follow the representation of the paper, section 3: each groove is a
path in the UV texture space of a mesh that sweeps a polyline cross-section
(a GrooveProfile) lying in the (B, W) plane of the path frame, optionally
scaled along the path and with a material per facet. Every length handled
here is in UV units of the mesh's texture primvar (groove:uvPrimvar).

Functions validate all their inputs before authoring anything, and raise
ValueError with a message "<prim or file>: <reason>" on bad data.

Typical use, keeping a published asset untouched::

    stage = author_over("asset.usda", "asset_grooves.usda")
    profile = define_profile(stage, "/Grooves/vProfile", [(-0.01, 0), (0, -0.005), (0.01, 0)])
    grooves = define_groove_set(stage, "/Grooves/lines", [[(0, 0.5), (1, 0.5)]], [profile])
    apply_groove_surface(stage.GetPrimAtPath("/Asset/plane"), [grooves])
    save_layer(stage.GetRootLayer())
"""
from __future__ import annotations

import contextlib
import dataclasses
import errno
import math
import os
import uuid
from typing import Iterator, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt
from pxr import Gf, Sdf, Tf, Usd, UsdGeom, UsdShade, Vt

PrimRef = Union[Usd.Prim, Sdf.Path, str]

CURVE_TYPES = ("linear", "bezier")
WRAPS = ("nonperiodic", "periodic")
UV_WRAPS = ("none", "repeat")

# Root-layer metadata that describes the asset's layer, not the composed stage.
_LAYER_ONLY_METADATA = {
    "documentation", "customLayerData", "owner", "sessionOwner", "hasOwnedSubLayers",
}
_INT32_MAX = 2**31 - 1
_TEXCOORD = Sdf.ValueTypeNames.TexCoord2fArray.type  # float2[] values (texCoord2f[], float2[])

__all__ = [
    "CURVE_TYPES", "GrooveArray", "UV_WRAPS", "WRAPS", "apply_groove_surface", "author_over",
    "define_groove_set", "define_profile", "edit_target", "save_layer",
]


# --------------------------------------------------------------------------
# Public API
# --------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class GrooveArray:
    """A procedural groove array (GrooveSet groove:array:*): copy k of the
    set's one template path is the template translated by
    (phase + k * pitch) along the unit `direction`.

    count: copies, >= 1. pitch: UV distance between copies, > 0.
    direction: UV (u, v), non-zero (normalised). phase: UV offset of copy 0.
    scales: None, or one factor >= 0 per copy on the template's scales.
    profile_indices: None (the template's profile), or one index per copy.
    """

    count: int
    pitch: float
    direction: tuple = (0.0, 1.0)
    phase: float = 0.0
    scales: Optional[Sequence[float]] = None
    profile_indices: Optional[Sequence[int]] = None

    def offsets(self) -> np.ndarray:
        """(count, 2) UV translation of each copy, in float64 (the renderer's
        own: the template is stored once in float32, the offsets in double)."""
        d = np.asarray(self.direction, np.float64)
        u = self.phase + np.arange(self.count) * float(self.pitch)
        return u[:, None] * (d / math.hypot(*d))[None, :]

    def copies(self, template: npt.ArrayLike) -> list:
        """The copies as explicit (N, 2) paths of the template's float32 vertices."""
        base = np.asarray(template, np.float32).astype(np.float64)
        return [base + o for o in self.offsets()]


def define_profile(
    stage: Usd.Stage,
    path: PrimRef,
    points: npt.ArrayLike,
    materials: Sequence[PrimRef] = (),
    facet_material_indices: Optional[npt.ArrayLike] = None,
) -> Usd.Prim:
    """Define a GrooveProfile: a groove cross-section (paper section 3, fig. 3).

    Args:
        stage: stage to author into (its current edit target).
        path: absolute prim path of the profile.
        points: (N, 2) cross-section vertices (b, w) in UV units; b is the
            signed offset along B (positive = left of the direction of
            travel), w the height along the surface normal (negative = into
            the surface). N >= 2, points[0].w == points[-1].w == 0 exactly,
            b non-decreasing (equal b values make vertical walls).
        materials: UsdShade Material prims (or their paths) that facets may
            use; they must exist on the stage.
        facet_material_indices: one index per facet (N - 1) into
            `materials`, -1 for the grooved surface's own material. None =
            every facet uses the surface's material.

    Returns:
        The GrooveProfile prim. Every attribute is authored, so redefining an
        existing profile (for instance over a published asset) replaces it.
    """
    prim_path = _prim_path(path)
    pts = _profile_points(points, prim_path)
    targets = _targets(stage, materials, UsdShade.Material, "Material", prim_path, "materials")
    indices = _facet_indices(facet_material_indices, len(pts) - 1, len(targets), prim_path)
    prim = _define(stage, prim_path, "GrooveProfile")
    prim.GetAttribute("points").Set(Vt.Vec2fArray.FromNumpy(pts))
    prim.GetRelationship("materials").SetTargets(targets)
    prim.GetAttribute("facetMaterialIndices").Set(Vt.IntArray.FromNumpy(indices))
    return prim


def define_groove_set(
    stage: Usd.Stage,
    path: PrimRef,
    paths: Sequence[npt.ArrayLike],
    profiles: Sequence[PrimRef],
    *,
    type: str = "linear",  # noqa: A002 - the schema attribute's name
    wrap: str = "nonperiodic",
    profile_indices: Optional[Union[int, npt.ArrayLike]] = None,
    scales: Optional[Sequence[Union[float, npt.ArrayLike]]] = None,
    array: Optional[GrooveArray] = None,
) -> Usd.Prim:
    """Define a GrooveSet: groove paths in UV space (paper section 3, fig. 2a).

    Args:
        stage: stage to author into (its current edit target).
        path: absolute prim path of the groove set.
        paths: one (N_i, 2) array of (u, v) vertices in UV units per groove
            path; curveVertexCounts and points are computed from them.
            linear: N_i >= 2. bezier: cubic segments sharing end vertices,
            N_i = 3n+1 (nonperiodic) or 3n (periodic), n >= 1.
        profiles: GrooveProfile prims (or their paths) on the stage, >= 1.
        type: "linear" (polylines) or "bezier" (cubic Bezier).
        wrap: "nonperiodic" (open paths with two ends) or "periodic"
            (closed loops).
        profile_indices: per path index into `profiles`; a single int applies
            to every path; None = every path uses profile 0.
        scales: cross-section scale (the paper's perturbation f(t),
            unitless, >= 0), one entry per path: a number (constant along
            that path) or an (N_i,) array with one value per vertex.
            None = 1 everywhere.
        array: a GrooveArray: `paths` is then its one template path, drawn
            array.count times (groove:array:*).

    Returns:
        The GrooveSet prim, with every attribute authored.
    """
    prim_path = _prim_path(path)
    _check_token(type, CURVE_TYPES, "type", prim_path)
    _check_token(wrap, WRAPS, "wrap", prim_path)
    arrays = [_float2_array(p, prim_path, f"paths[{i}]") for i, p in enumerate(paths)]
    if not arrays:
        raise _error(prim_path, "paths is empty; a groove set needs at least one path")
    counts = np.array([len(a) for a in arrays], dtype=np.int64)
    _check_vertex_counts(counts, type, wrap, prim_path)
    targets = _targets(stage, profiles, "GrooveProfile", "GrooveProfile", prim_path, "profiles")
    if not targets:
        raise _error(prim_path, "profiles is empty; a groove set needs at least one GrooveProfile")
    indices = _profile_indices(profile_indices, len(arrays), len(targets), prim_path)
    scale_values = _scales(scales, counts, prim_path)

    prim = _define(stage, prim_path, "GrooveSet")
    prim.GetAttribute("curveVertexCounts").Set(Vt.IntArray.FromNumpy(counts.astype(np.int32)))
    prim.GetAttribute("points").Set(Vt.Vec2fArray.FromNumpy(np.concatenate(arrays)))
    prim.GetAttribute("type").Set(type)
    prim.GetAttribute("wrap").Set(wrap)
    prim.GetRelationship("profiles").SetTargets(targets)
    prim.GetAttribute("profileIndices").Set(Vt.IntArray.FromNumpy(indices))
    prim.GetAttribute("scales").Set(Vt.FloatArray.FromNumpy(scale_values))
    if array is not None:
        _author_array(prim, array, len(arrays), len(targets))
    return prim


def apply_groove_surface(
    mesh_prim: Union[Usd.Prim, UsdGeom.Mesh],
    groove_sets: Sequence[PrimRef],
    *,
    uv_primvar: str = "st",
    grid_resolution: Sequence[int] = (0, 0),
    uv_wrap: str = "none",
    append: bool = False,
) -> None:
    """Apply GrooveSurfaceAPI to a mesh and point it at its groove sets.

    Args:
        mesh_prim: a UsdGeomMesh prim (ValueError otherwise).
        groove_sets: GrooveSet prims (or their paths) on the mesh's stage.
        uv_primvar: name of the mesh's texCoord2f primvar that defines UV
            space; it must exist on the mesh.
        grid_resolution: cells (nu, nv) of the acceleration grid over the
            paths (paper section 4.1); (0, 0) = automatic. Both 0 or both > 0.
        uv_wrap: "none" (unbounded UV) or "repeat" (the pattern repeats with
            period 1 in u and v, paper section 4.1).
        append: False sets groove:sets to exactly `groove_sets`; True appends
            them (a list-op append, so sets authored in weaker layers, e.g.
            the published asset, are kept).
    """
    if isinstance(mesh_prim, Usd.SchemaBase):
        mesh_prim = mesh_prim.GetPrim()
    if not isinstance(mesh_prim, Usd.Prim) or not mesh_prim.IsValid():
        raise ValueError(f"{mesh_prim!r}: not a valid prim")
    owner = mesh_prim.GetPath()
    require_mesh(mesh_prim)
    targets = _targets(mesh_prim.GetStage(), groove_sets, "GrooveSet", "GrooveSet", owner, "groove:sets")
    check_uv_primvar(mesh_prim, uv_primvar)
    grid = _grid_resolution(grid_resolution, owner)
    _check_token(uv_wrap, UV_WRAPS, "groove:uvWrap", owner)

    mesh_prim.ApplyAPI("GrooveSurfaceAPI")
    rel = mesh_prim.GetRelationship("groove:sets")
    if append:
        for target in targets:
            rel.AddTarget(target, Usd.ListPositionBackOfAppendList)
    else:
        rel.SetTargets(targets)
    mesh_prim.GetAttribute("groove:uvPrimvar").Set(uv_primvar)
    mesh_prim.GetAttribute("groove:gridResolution").Set(grid)
    mesh_prim.GetAttribute("groove:uvWrap").Set(uv_wrap)


def author_over(asset_path: Union[str, os.PathLike],
                out_layer_path: Union[str, os.PathLike]) -> Usd.Stage:
    """Open a stage that authors into a new layer over a published asset.

    The new layer (at out_layer_path, in memory until save_layer) sublayers
    the asset through a relative path and copies its stage metadata
    (defaultPrim, upAxis, metersPerUnit, time codes...), so opening the new
    file shows the asset plus whatever is authored here. The asset and the
    layers it uses are never edited or written. An existing file at
    out_layer_path is replaced when the layer is saved.

    Returns:
        A stage whose root layer and edit target is the new layer.

    Raises:
        OSError: the asset cannot be read (with .filename and .strerror).
        ValueError: out_layer_path is one of the asset's layers, or its
            extension is not a USD format.
    """
    asset = _open_asset(os.fspath(asset_path))
    out = os.path.abspath(os.fspath(out_layer_path))
    if Sdf.FileFormat.FindByExtension(out) is None:
        raise ValueError(f"{out_layer_path}: not a USD layer file name (use .usda, .usdc or .usd)")
    asset_stage = _open_stage(asset, os.fspath(asset_path))  # kept open: its layers are reused below
    asset_layers = {os.path.realpath(layer.realPath)
                    for layer in asset_stage.GetUsedLayers() if layer.realPath}
    if os.path.realpath(out) in asset_layers:
        raise ValueError(f"{out_layer_path}: is a layer of the asset {asset_path}; "
                         "refusing to overwrite it, choose a new file")

    layer = Sdf.Layer.Find(out)  # still open from an earlier call: start afresh
    if layer:
        layer.Clear()
    else:
        layer = Sdf.Layer.New(Sdf.FileFormat.FindByExtension(out), out)
    _copy_stage_metadata(asset, layer)
    layer.subLayerPaths.append(_relative_asset_path(asset.realPath, out))
    return Usd.Stage.Open(layer)  # the root layer is the default edit target


@contextlib.contextmanager
def edit_target(stage: Usd.Stage, layer: Union[Sdf.Layer, str]) -> Iterator[Sdf.Layer]:
    """Author into `layer` of `stage` inside a with-block, then restore.

    `layer` is an Sdf.Layer or an identifier / file path of a layer in the
    stage's local layer stack (root layer, its sublayers, session layer).
    Yields the layer.
    """
    resolved = _local_layer(stage, layer)
    with Usd.EditContext(stage, Usd.EditTarget(resolved)):
        yield resolved


def save_layer(layer: Sdf.Layer) -> None:
    """Write `layer` to its own file atomically.

    The layer is exported to a temporary file in the same directory, flushed
    to disk and renamed over the destination (os.replace), so a failure at
    any point leaves the destination as it was and no partial file behind.
    Use this rather than Usd.Stage.Save, which saves every dirty layer.

    Raises:
        ValueError: the layer is anonymous (has no file).
        OSError: the file cannot be written (with .filename).
    """
    if layer.anonymous or not layer.realPath:
        raise ValueError(f"{layer.identifier}: anonymous layer has no file to save to")
    target = os.path.abspath(layer.realPath)
    directory, name = os.path.split(target)
    if not os.path.isdir(directory):
        raise FileNotFoundError(errno.ENOENT, "directory does not exist", target)
    stem, ext = os.path.splitext(name)
    tmp = os.path.join(directory, f".{stem}.{uuid.uuid4().hex}.tmp{ext}")
    try:
        _export_synced(layer, tmp, target)
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.remove(tmp)
        raise


# --------------------------------------------------------------------------
# Layers and prims
# --------------------------------------------------------------------------

def _open_asset(asset_path: str) -> Sdf.Layer:
    """Open the asset's root layer, turning USD errors into OSError."""
    try:
        layer = Sdf.Layer.FindOrOpen(asset_path)
    except Tf.ErrorException as exc:
        raise OSError(errno.EIO, f"cannot read USD layer: {_tf_message(exc)}", asset_path) from exc
    if layer is None:
        raise FileNotFoundError(errno.ENOENT, "cannot open: no such USD file", asset_path)
    return layer


def _open_stage(root: Sdf.Layer, asset_path: str) -> Usd.Stage:
    try:
        return Usd.Stage.Open(root)
    except Tf.ErrorException as exc:
        raise OSError(errno.EIO, f"cannot compose USD stage: {_tf_message(exc)}", asset_path) from exc


def _copy_stage_metadata(source: Sdf.Layer, dest: Sdf.Layer) -> None:
    """Stage metadata is read from the root layer only: carry it over."""
    src, dst = source.pseudoRoot, dest.pseudoRoot
    for key in src.GetMetaDataInfoKeys():
        if key not in _LAYER_ONLY_METADATA and src.HasInfo(key):
            dst.SetInfo(key, src.GetInfo(key))


def _relative_asset_path(target: str, from_layer: str) -> str:
    """Anchored asset path from the directory of `from_layer` to `target`."""
    try:
        rel = os.path.relpath(target, os.path.dirname(from_layer))
    except ValueError:  # different drives (Windows): keep it absolute
        return target
    rel = rel.replace(os.sep, "/")
    return rel if rel.startswith("../") else "./" + rel


def _local_layer(stage: Usd.Stage, layer: Union[Sdf.Layer, str]) -> Sdf.Layer:
    stack = stage.GetLayerStack(includeSessionLayers=True)
    if isinstance(layer, Sdf.Layer):
        found = layer if layer in stack else None
    else:
        wanted = os.path.realpath(layer)
        found = next((l for l in stack if l.identifier == layer
                      or (l.realPath and os.path.realpath(l.realPath) == wanted)), None)
    if found is None:
        name = layer.identifier if isinstance(layer, Sdf.Layer) else layer
        raise ValueError(f"{name}: not in the local layer stack of stage "
                         f"{stage.GetRootLayer().identifier} (root layer, sublayers, session layer)")
    return found


def _export_synced(layer: Sdf.Layer, tmp: str, target: str) -> None:
    try:
        ok = layer.Export(tmp)
    except Tf.ErrorException as exc:
        raise OSError(errno.EIO, f"cannot write layer: {_tf_message(exc)}", target) from exc
    if not ok:
        raise OSError(errno.EIO, "cannot write layer", target)
    with open(tmp, "rb") as written:
        os.fsync(written.fileno())


def _define(stage: Usd.Stage, path: Sdf.Path, type_name: str) -> Usd.Prim:
    """Define a typed prim; missing ancestors become Scopes.

    Refuses to retype an existing prim of another type (e.g. the mesh).
    """
    existing = stage.GetPrimAtPath(path)
    if existing and existing.GetTypeName() not in ("", type_name):
        raise _error(path, f"already exists as a {existing.GetTypeName()}; choose another path")
    for ancestor in reversed(path.GetParentPath().GetPrefixes()):
        if not stage.GetPrimAtPath(ancestor):
            UsdGeom.Scope.Define(stage, ancestor)
    return stage.DefinePrim(path, type_name)


def _prim_path(path: PrimRef) -> Sdf.Path:
    """An absolute prim path from a prim, Sdf.Path or string."""
    if isinstance(path, Usd.Prim):
        return path.GetPath()
    text = str(path)
    valid = Sdf.Path.IsValidPathString(text)
    if not valid:
        raise ValueError(f"{text!r}: not a valid prim path ({valid.errorMessage})")
    sdf_path = Sdf.Path(text)
    if not (sdf_path.IsAbsolutePath() and sdf_path.IsPrimPath()):
        raise ValueError(f"{text}: not an absolute prim path")
    return sdf_path


def _targets(stage: Usd.Stage, refs: Sequence[PrimRef], kind, kind_name: str,
             owner: Sdf.Path, what: str) -> list:
    """Paths of existing prims of type `kind` (schema class or type name)."""
    paths = []
    for ref in refs:
        target = _prim_path(ref)
        prim = stage.GetPrimAtPath(target)
        if not prim:
            raise _error(owner, f"{what}: {target} does not exist on the stage")
        if not prim.IsA(kind):
            raise _error(owner, f"{what}: {target} is a {prim.GetTypeName() or 'typeless prim'}, "
                                f"not a {kind_name}")
        paths.append(target)
    return paths


def _tf_message(exc: Tf.ErrorException) -> str:
    """The first message of a Tf error, without source file and line."""
    for chunk in str(exc).split("Error in ")[1:]:
        _, sep, message = chunk.partition(" : '")
        if sep:
            return message.strip().rstrip("'").strip()
    return " ".join(str(exc).split())


# --------------------------------------------------------------------------
# Validation
# --------------------------------------------------------------------------

def _error(owner, message: str) -> ValueError:
    return ValueError(f"{owner}: {message}")


def _check_token(value: str, allowed: Sequence[str], what: str, owner: Sdf.Path) -> None:
    if value not in allowed:
        raise _error(owner, f"{what} must be one of {', '.join(allowed)}; got {value!r}")


def _finite_float32(arr: np.ndarray, owner, what: str) -> np.ndarray:
    with np.errstate(over="ignore", invalid="ignore"):
        out = arr.astype(np.float32)
    bad = ~np.isfinite(out)
    bad = bad.any(axis=1) if bad.ndim > 1 else bad
    if bad.any():
        raise _error(owner, f"{what}[{np.flatnonzero(bad)[0]}] is not finite "
                            "(NaN, infinity or beyond float32 range)")
    return out


def _float2_array(values: npt.ArrayLike, owner, what: str) -> np.ndarray:
    """Validate an (N, 2) array of finite numbers; returns float32."""
    try:
        arr = np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise _error(owner, f"{what} must be an (N, 2) array of numbers") from exc
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise _error(owner, f"{what} must have shape (N, 2), got {arr.shape}")
    return _finite_float32(arr, owner, what)


def _int_array(values: npt.ArrayLike, owner, what: str) -> np.ndarray:
    """Validate a 1-D sequence of integers (a single int becomes one item)."""
    arr = np.asarray(values)
    arr = arr.reshape(1) if arr.ndim == 0 else arr
    if arr.ndim != 1 or (arr.size and not np.issubdtype(arr.dtype, np.integer)):
        raise _error(owner, f"{what} must be integers, got {values!r}")
    return arr.astype(np.int64)


def _check_range(arr: np.ndarray, lo: int, hi: int, owner, what: str) -> np.ndarray:
    """Check lo <= arr <= hi; returns int32."""
    bad = (arr < lo) | (arr > hi)
    if bad.any():
        i = np.flatnonzero(bad)[0]
        raise _error(owner, f"{what}[{i}] = {arr[i]} is out of range [{lo}, {hi}]")
    return arr.astype(np.int32)


def _profile_points(points: npt.ArrayLike, owner: Sdf.Path) -> np.ndarray:
    pts = _float2_array(points, owner, "points")
    if len(pts) < 2:
        raise _error(owner, f"points needs at least 2 cross-section vertices, got {len(pts)}")
    for i in (0, len(pts) - 1):
        if pts[i, 1] != 0:
            raise _error(owner, f"points[{i}].w = {pts[i, 1]:g}; the first and last "
                                "cross-section vertices must lie on the surface (w = 0)")
    decreasing = np.flatnonzero(np.diff(pts[:, 0]) < 0)
    if decreasing.size:
        i = decreasing[0] + 1
        raise _error(owner, f"points[{i}].b = {pts[i, 0]:g} is less than points[{i - 1}].b = "
                            f"{pts[i - 1, 0]:g}; b must be non-decreasing")
    return pts


def _facet_indices(indices: Optional[npt.ArrayLike], facets: int, materials: int,
                   owner: Sdf.Path) -> np.ndarray:
    if indices is None:
        return np.empty(0, dtype=np.int32)
    arr = _int_array(indices, owner, "facetMaterialIndices")
    if len(arr) != facets:
        raise _error(owner, f"facetMaterialIndices has {len(arr)} entries; the profile has "
                            f"{facets} facets (one entry per facet)")
    return _check_range(arr, -1, materials - 1, owner, "facetMaterialIndices")


def _check_vertex_counts(counts: np.ndarray, curve_type: str, wrap: str, owner: Sdf.Path) -> None:
    if curve_type == "linear":
        bad, need = counts < 2, "at least 2"
    elif wrap == "nonperiodic":
        bad, need = (counts < 4) | ((counts - 1) % 3 != 0), "3n+1 (n >= 1: 4, 7, 10, ...)"
    else:
        bad, need = (counts < 3) | (counts % 3 != 0), "3n (n >= 1: 3, 6, 9, ...)"
    if bad.any():
        i = np.flatnonzero(bad)[0]
        raise _error(owner, f"paths[{i}] has {counts[i]} vertices; "
                            f"a {wrap} {curve_type} path needs {need}")


def _profile_indices(indices, paths: int, profiles: int, owner: Sdf.Path) -> np.ndarray:
    if indices is None:
        return np.empty(0, dtype=np.int32)
    arr = _int_array(indices, owner, "profileIndices")
    if len(arr) not in (1, paths):
        raise _error(owner, f"profileIndices has {len(arr)} entries; "
                            f"give one per path ({paths}) or one for all")
    return _check_range(arr, 0, profiles - 1, owner, "profileIndices")


def _scales(scales, counts: np.ndarray, owner: Sdf.Path) -> np.ndarray:
    if scales is None:
        return np.empty(0, dtype=np.float32)
    if len(scales) != len(counts):
        raise _error(owner, f"scales has {len(scales)} entries; give one per path ({len(counts)}), "
                            "each a number or one value per vertex")
    per_path = []
    for i, (value, n) in enumerate(zip(scales, counts)):
        try:
            per_path.append(np.broadcast_to(np.asarray(value, dtype=np.float64), (n,)))
        except (TypeError, ValueError) as exc:
            raise _error(owner, f"scales[{i}] must be a number or {n} numbers (one per vertex)") from exc
    values = _finite_float32(np.concatenate(per_path), owner, "scales (per vertex)")
    negative = np.flatnonzero(values < 0)
    if negative.size:
        i = negative[0]
        raise _error(owner, f"scales (per vertex)[{i}] = {values[i]:g}; scales must be >= 0")
    return values


def _author_array(prim: Usd.Prim, array: GrooveArray, paths: int, profiles: int) -> None:
    """Check and author groove:array:* (validation's furrow:Array* rules)."""
    owner = prim.GetPath()
    if paths != 1:
        raise _error(owner, f"an array set has exactly 1 template path; got {paths}")
    count = _check_range(_int_array(array.count, owner, "array count"), 1, _INT32_MAX, owner,
                         "array count")[0]
    pitch = float(array.pitch)
    if not (math.isfinite(pitch) and pitch > 0):
        raise _error(owner, f"array pitch must be finite and > 0; got {pitch:g}")
    direction = _float2_array([array.direction], owner, "array direction")[0]
    if not math.hypot(*direction) > 0:
        raise _error(owner, "array direction must be non-zero")
    phase = _finite_float32(np.array([array.phase], np.float64), owner, "array phase")[0]
    prim.GetAttribute("groove:array:count").Set(int(count))
    prim.GetAttribute("groove:array:pitch").Set(pitch)
    prim.GetAttribute("groove:array:direction").Set(Gf.Vec2f(*map(float, direction)))
    prim.GetAttribute("groove:array:phase").Set(float(phase))
    if array.scales is not None:
        values = _finite_float32(np.asarray(array.scales, np.float64).reshape(-1), owner,
                                 "array scales")
        if len(values) != count or (values < 0).any():
            raise _error(owner, f"array scales needs {count} values >= 0 (one per copy)")
        prim.GetAttribute("groove:array:scales").Set(Vt.FloatArray.FromNumpy(values))
    if array.profile_indices is not None:
        indices = _int_array(array.profile_indices, owner, "array profile indices")
        if len(indices) != count:
            raise _error(owner, f"array profile indices needs {count} entries (one per copy)")
        prim.GetAttribute("groove:array:profileIndices").Set(Vt.IntArray.FromNumpy(
            _check_range(indices, 0, profiles - 1, owner, "array profile indices")))


def texcoord_primvars(mesh_prim: Usd.Prim) -> list:
    """Names of the mesh's primvars that can be its UV space (float2[]
    values: texCoord2f[] or float2[]), in property order."""
    return [pv.GetPrimvarName() for pv in UsdGeom.PrimvarsAPI(mesh_prim).GetPrimvars()
            if pv.GetTypeName().type == _TEXCOORD]


def require_mesh(prim: Usd.Prim) -> None:
    """ValueError unless the prim is a UsdGeomMesh (what grooves apply to)."""
    if not prim.IsA(UsdGeom.Mesh):
        kind = prim.GetTypeName() or "typeless prim"
        raise _error(prim.GetPath(), f"is a {kind}, not a Mesh; GrooveSurfaceAPI applies to "
                                     "UsdGeomMesh only")


def check_uv_primvar(mesh_prim: Usd.Prim, name: str) -> None:
    owner = mesh_prim.GetPath()
    if not isinstance(name, str) or not Sdf.Path.IsValidNamespacedIdentifier(name):
        raise _error(owner, f"groove:uvPrimvar {name!r} is not a valid primvar name")
    primvar = UsdGeom.PrimvarsAPI(mesh_prim).GetPrimvar(name)
    if not primvar.IsDefined():
        names = texcoord_primvars(mesh_prim)
        have = (f"its texture-coordinate primvars are {', '.join(names)}: choose one "
                f"(furrow author --uv-primvar NAME)") if names else (
            "it has no texture-coordinate primvar (texCoord2f[] or float2[]): author one, "
            "e.g. primvars:st")
        raise _error(owner, f"has no primvar primvars:{name} for groove:uvPrimvar; {have}")
    if primvar.GetTypeName().type != _TEXCOORD:
        raise _error(owner, f"primvars:{name} is {primvar.GetTypeName()}, not texCoord2f[]")


def _grid_resolution(value: Sequence[int], owner: Sdf.Path) -> Gf.Vec2i:
    arr = np.asarray(value)
    ok = (arr.shape == (2,) and np.issubdtype(arr.dtype, np.integer)
          and (arr >= 0).all() and (arr <= _INT32_MAX).all() and (arr.all() or not arr.any()))
    if not ok:
        raise _error(owner, f"groove:gridResolution must be two integers (nu, nv), both > 0 "
                            f"or (0, 0) for automatic; got {value!r}")
    return Gf.Vec2i(int(arr[0]), int(arr[1]))
