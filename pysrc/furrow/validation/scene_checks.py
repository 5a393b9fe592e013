"""Range checks of what the renderer reads besides groove data: cameras,
lights, transforms and render settings (docs/input-contract.md).

Each check takes the times to read at. The validators (rules.py) check the
default value and every authored time sample; the scene delegate checks
the one time it renders, so `furrow validate` and `furrow render` apply
the same ranges. Messages follow one form: "is VALUE (at time T); allowed
RANGE".
"""
import math

import numpy as np
from pxr import Gf, Sdf, Usd, UsdGeom, UsdLux

from ..contract import (COMPRESSION_ATTR, EXR_COMPRESSIONS, MAX_GRID_PER_SIDE,
                        MAX_PIXELS_PER_SIDE, SECTION5_ATTR, SECTION5_FOOTPRINTS, range_text)
from ..errors import FurrowError
from ..pixel_filter import FILTER_ATTR, FILTERS, MAX_WIDTH, WIDTH_ATTR
from .checks import show
from .finding import Finding

INF = math.inf
FLOAT_MAX = float(np.finfo(np.float32).max)  # the core stores radiance as float


def _at(time) -> str:
    if time.IsDefault():
        return ""
    return " at the earliest time" if time.IsEarliestTime() else f" at time {time.GetValue():g}"


def refuse(prim: Usd.Prim, findings: list) -> None:
    """Raise the first finding as a FurrowError naming the prim (the render's
    check at its own time; the file is added by the caller)."""
    if findings:
        raise FurrowError(findings[0].message, prim=str(prim.GetPath()),
                          prop=findings[0].property)


def stage_times(prim: Usd.Prim, attr_names) -> list:
    """Default time plus every time sample of the named attributes and of
    the prim's own xformOps: where the prim's values can change."""
    times = set()
    for name in attr_names:
        attr = prim.GetAttribute(name)
        if attr:
            times.update(attr.GetTimeSamples())
    if prim.IsA(UsdGeom.Xformable):  # the union over its ordered xformOps, in one call
        times.update(UsdGeom.Xformable(prim).GetTimeSamples())
    return [Usd.TimeCode.Default()] + [Usd.TimeCode(t) for t in sorted(times)]


def _scalar(prim, name, times, lo, hi, lo_open=False) -> list:
    """A finding when attribute `name` is non-finite or outside [lo, hi]
    ((lo, hi] if lo_open) at one of `times` (the first such time)."""
    attr = prim.GetAttribute(name)
    if not attr:
        return []
    for time in times:
        value = attr.Get(time)
        if value is None:
            continue
        if isinstance(value, str) or not np.isscalar(value):
            return [Finding(name, f"holds {attr.GetTypeName()} {value!r}{_at(time)}; "
                                  "expected a number")]
        value = float(value)
        inside = (value > lo if lo_open else value >= lo) and value <= hi
        if not (math.isfinite(value) and inside):
            return [Finding(name, f"is {show(value)}{_at(time)}; allowed range "
                                  f"{range_text(lo, hi, lo_open)}")]
    return []


def _components(prim, name, times, lo, hi) -> list:
    """As _scalar for every component of a vector attribute (color, range)."""
    attr = prim.GetAttribute(name)
    if not attr:
        return []
    for time in times:
        value = attr.Get(time)
        if value is None:
            continue
        try:
            v = np.asarray(value, np.float64).reshape(-1)
        except (TypeError, ValueError):
            return [Finding(name, f"holds {attr.GetTypeName()} {value!r}{_at(time)}; "
                                  "expected numbers")]
        if not (np.isfinite(v).all() and (v >= lo).all() and (v <= hi).all()):
            return [Finding(name, f"is {show(v)}{_at(time)}; allowed: every component in "
                                  f"{range_text(lo, hi)}")]
    return []


_QUATERNIONS = (Gf.Quatd, Gf.Quatf, Gf.Quath)


def _numbers(value) -> np.ndarray:
    """An xformOp value as float64 numbers; an orient op's quaternion (which
    numpy cannot take) as its real and imaginary parts."""
    if isinstance(value, _QUATERNIONS):
        return np.array([value.GetReal(), *value.GetImaginary()], np.float64)
    return np.asarray(value, np.float64)


def _finite_matrix(m) -> bool:
    return bool(np.isfinite(np.array(m, np.float64)).all())


def transform_findings(prim: Usd.Prim) -> list:
    """local_transform_findings at the default time and every time sample
    of the prim's xformOps (stage_times, reading the ops once for both: this
    runs on every Xformable prim)."""
    xf = UsdGeom.Xformable(prim)
    ops = xf.GetOrderedXformOps()
    samples = set()
    for op in ops:
        samples.update(op.GetTimeSamples())
    times = [Usd.TimeCode.Default()] + [Usd.TimeCode(t) for t in sorted(samples)]
    return local_transform_findings(prim, times, xf, ops)


def local_transform_findings(prim: Usd.Prim, times, xf=None, ops=None) -> list:
    """Every xformOp of the prim holds finite values, and so does their
    product (xf, ops: the prim's Xformable and ordered ops, when read)."""
    xf = xf or UsdGeom.Xformable(prim)
    for op in xf.GetOrderedXformOps() if ops is None else ops:
        for time in times:
            value = op.Get(time)
            if value is not None and not np.isfinite(_numbers(value)).all():
                return [Finding(op.GetName(), f"is {show(_numbers(value))}"
                                              f"{_at(time)}; allowed: finite values")]
    for time in times:
        if not _finite_matrix(xf.GetLocalTransformation(time)):
            return [Finding("xformOpOrder", f"the ops compose to a non-finite transform"
                                            f"{_at(time)}; allowed: finite values")]
    return []


def surely_finite_transforms(prims: list) -> np.ndarray:
    """For each Xformable prim, True when transform_findings(prim) is
    certainly []: its xformOps have no time samples and their values at
    the default time and their product are finite. The values are read as
    transform_findings reads them and tested in one numpy call per value
    type (10,000 instances: 10,000 matrices at once); False (a time
    sample, a value numpy cannot take, a non-finite number, an error)
    leaves the prim to transform_findings, which names what it finds."""
    sure = np.zeros(len(prims), bool)
    default = Usd.TimeCode.Default()
    by_type = {}  # value type -> ([values], [prim numbers])
    for k, prim in enumerate(prims):
        try:
            xf = UsdGeom.Xformable(prim)
            ops = xf.GetOrderedXformOps()
            if any(op.GetNumTimeSamples() for op in ops):
                continue
            values = [op.Get(default) for op in ops]
            values.append(xf.GetLocalTransformation(default))
        except Exception:  # transform_findings reports it
            continue
        sure[k] = True
        for value in values:
            if value is not None:
                held = by_type.setdefault(type(value), ([], []))
                held[0].append(_numbers(value) if isinstance(value, _QUATERNIONS) else value)
                held[1].append(k)
    for values, owners in by_type.values():
        try:
            array = np.asarray(values, np.float64).reshape(len(values), -1)
            finite = np.isfinite(array).all(axis=1)
        except (TypeError, ValueError):  # e.g. a string: checked one by one
            finite = np.zeros(len(values), bool)
        sure[np.asarray(owners)[~finite]] = False
    return sure


def world_transform_findings(prim: Usd.Prim, times) -> list:
    """The prim's world transform is finite and invertible (a camera or a
    light needs a frame). A non-finite op is reported on the prim that has
    it (local_transform_findings), so only an overflowing product of finite
    transforms is reported here."""
    xf = UsdGeom.Xformable(prim)
    for time in times:
        m = np.array(xf.ComputeLocalToWorldTransform(time), np.float64)
        if not np.isfinite(m).all():
            chain = [p for p in _self_and_ancestors(prim) if p.IsA(UsdGeom.Xformable)]
            if all(_finite_matrix(UsdGeom.Xformable(p).GetLocalTransformation(time))
                   for p in chain):
                return [Finding(None, f"the world transform{_at(time)} overflows to "
                                      "non-finite values; allowed: finite values")]
            return []
        with np.errstate(over="ignore", invalid="ignore"):  # a huge transform: det = inf
            det = float(np.linalg.det(m[:3, :3]))
        if not (math.isfinite(det) and det != 0):
            return [Finding(None, f"the world transform{_at(time)} is singular (determinant "
                                  f"{show(det)}); allowed: an invertible transform")]
    return []


def _self_and_ancestors(prim):
    while prim and not prim.IsPseudoRoot():
        yield prim
        prim = prim.GetParent()


# --- cameras ---------------------------------------------------------------

CAMERA_ATTRS = ("focalLength", "horizontalAperture", "verticalAperture",
                "horizontalApertureOffset", "verticalApertureOffset", "clippingRange",
                "projection", "exposure", "exposure:iso", "exposure:time", "exposure:fStop",
                "exposure:responsivity", "fStop", "focusDistance", "shutter:open",
                "shutter:close")


def camera_findings(prim: Usd.Prim, times) -> list:
    """focalLength and apertures finite and > 0, offsets finite, projection
    perspective or orthographic, clippingRange finite with 0 <= near < far,
    fStop and focusDistance finite and >= 0 (fStop 0: no depth of field),
    shutter:open and shutter:close finite, the exposure (exposure_findings),
    an invertible world transform."""
    findings = (_scalar(prim, "focalLength", times, 0, INF, lo_open=True)
                + _scalar(prim, "horizontalAperture", times, 0, INF, lo_open=True)
                + _scalar(prim, "verticalAperture", times, 0, INF, lo_open=True)
                + _scalar(prim, "horizontalApertureOffset", times, -INF, INF)
                + _scalar(prim, "verticalApertureOffset", times, -INF, INF)
                + _scalar(prim, "fStop", times, 0, INF)
                + _scalar(prim, "focusDistance", times, 0, INF)
                + _scalar(prim, "shutter:open", times, -INF, INF)
                + _scalar(prim, "shutter:close", times, -INF, INF))
    projection = prim.GetAttribute("projection")
    for time in times if projection else ():
        value = projection.Get(time)
        if value not in (UsdGeom.Tokens.perspective, UsdGeom.Tokens.orthographic):
            findings.append(Finding("projection", f"is '{value}'{_at(time)}; allowed: "
                                                  "perspective, orthographic"))
            break
    clip = prim.GetAttribute("clippingRange")
    for time in times if clip else ():
        value = clip.Get(time)
        if value is None:
            continue
        near, far = float(value[0]), float(value[1])
        if not (math.isfinite(near) and math.isfinite(far) and 0 <= near < far):
            findings.append(Finding("clippingRange", f"is ({show(near)}, {show(far)})"
                                                     f"{_at(time)}; allowed: finite "
                                                     "0 <= near < far"))
            break
    return findings + exposure_findings(prim, times) + world_transform_findings(prim, times)


def exposure_findings(prim: Usd.Prim, times) -> list:
    """UsdGeomCamera's exposure: the image is scaled by
    ComputeLinearExposureScale = time * iso / 100 * 2^exposure * responsivity
    / fStop^2, so exposure is bounded as a light's, iso, time and
    responsivity are finite and >= 0 (0 renders black, with a warning),
    exposure:fStop finite and > 0, and their product finite (a NaN or
    infinite scale would reach every pixel)."""
    findings = (_scalar(prim, "exposure", times, *EXPOSURE_RANGE)
                + _scalar(prim, "exposure:iso", times, 0, INF)
                + _scalar(prim, "exposure:time", times, 0, INF)
                + _scalar(prim, "exposure:fStop", times, 0, INF, lo_open=True)
                + _scalar(prim, "exposure:responsivity", times, 0, INF))
    if findings:
        return findings
    camera = UsdGeom.Camera(prim)
    for time in times:
        scale = camera.ComputeLinearExposureScale(time)
        if not math.isfinite(scale):
            return [Finding("exposure", f"gives a linear exposure scale of {show(scale)}"
                                        f"{_at(time)} (time * iso / 100 * 2^exposure * "
                                        "responsivity / fStop^2); allowed: finite")]
    return []


# --- lights ----------------------------------------------------------------

LIGHT_ATTRS = ("inputs:intensity", "inputs:exposure", "inputs:color", "inputs:diffuse",
               "inputs:specular", "inputs:colorTemperature", "inputs:angle", "inputs:radius",
               "inputs:width", "inputs:height", "inputs:length", "inputs:shaping:cone:angle",
               "inputs:shaping:cone:softness", "inputs:shaping:focus",
               "inputs:shaping:focusTint")
# The sizes of the area lights: > 0, since a zero area would divide their
# normalized emission by 0 and emits nothing otherwise.
_AREA_SIZES = ((UsdLux.RectLight, ("inputs:width", "inputs:height")),
               (UsdLux.DiskLight, ("inputs:radius",)),
               (UsdLux.CylinderLight, ("inputs:radius", "inputs:length")))
# 2^128 is already beyond float: no finite emission needs a larger exposure.
EXPOSURE_RANGE = (-128.0, 128.0)


def light_findings(prim: Usd.Prim, times) -> list:
    """intensity, diffuse, specular finite and >= 0, exposure in [-128, 128],
    color components finite and >= 0, their emission intensity * 2^exposure *
    color within float range, colorTemperature finite and >= 0 (UsdLux clamps
    it to its table's 1000-10000 K; a NaN crashes UsdLux's lookup), a
    DistantLight's angle in [0, 180] degrees, a SphereLight's radius >= 0,
    the sizes of rect, disk and cylinder lights finite and > 0, ShapingAPI's
    cone angle in [0, 180] degrees, softness >= 0, focus finite and focus
    tint finite and >= 0, an invertible world transform."""
    findings = (_scalar(prim, "inputs:intensity", times, 0, INF)
                + _scalar(prim, "inputs:exposure", times, *EXPOSURE_RANGE)
                + _components(prim, "inputs:color", times, 0, INF)
                + _scalar(prim, "inputs:diffuse", times, 0, INF)
                + _scalar(prim, "inputs:specular", times, 0, INF)
                + _scalar(prim, "inputs:colorTemperature", times, 0, INF))
    if prim.IsA(UsdLux.DistantLight):
        findings += _scalar(prim, "inputs:angle", times, 0, 180)
    if prim.IsA(UsdLux.SphereLight):
        findings += _scalar(prim, "inputs:radius", times, 0, INF)
    for schema, names in _AREA_SIZES:
        if prim.IsA(schema):
            findings += [f for name in names
                         for f in _scalar(prim, name, times, 0, INF, lo_open=True)]
    if prim.HasAPI(UsdLux.ShapingAPI):
        findings += (_scalar(prim, "inputs:shaping:cone:angle", times, 0, 180)
                     + _scalar(prim, "inputs:shaping:cone:softness", times, 0, INF)
                     + _scalar(prim, "inputs:shaping:focus", times, -INF, INF)
                     + _components(prim, "inputs:shaping:focusTint", times, 0, INF))
    if not findings:
        findings = _emission_range(prim, times)
    return findings + world_transform_findings(prim, times)


def light_emission(light: UsdLux.LightAPI, time) -> np.ndarray:
    """intensity * 2^exposure * color, with UsdLux's fallbacks (in float64)."""
    color = light.GetColorAttr().Get(time)
    intensity = light.GetIntensityAttr().Get(time)
    exposure = light.GetExposureAttr().Get(time)
    return ((1.0 if intensity is None else float(intensity)) * 2.0 ** float(exposure or 0.0)
            * np.array((1, 1, 1) if color is None else color, np.float64))


def _emission_range(prim, times) -> list:
    light = UsdLux.LightAPI(prim)
    for time in times:
        peak = float(light_emission(light, time).max())
        if peak > FLOAT_MAX:
            return [Finding("inputs:exposure", f"gives intensity * 2^exposure * color = "
                                               f"{show(peak)}{_at(time)}; allowed: at most "
                                               f"{show(FLOAT_MAX)} (float range)")]
    return []


# --- materials ---------------------------------------------------------------

# UsdPreviewSurface inputs the core reads (material_adapter.py) and their ranges.
PREVIEW_SURFACE_RANGES = {
    "inputs:diffuseColor": (0, INF), "inputs:emissiveColor": (0, INF),
    "inputs:specularColor": (0, INF), "inputs:roughness": (0, 1), "inputs:metallic": (0, 1),
    "inputs:opacity": (0, 1), "inputs:opacityThreshold": (0, 1), "inputs:ior": (0, INF),
    "inputs:normal": (-INF, INF), "inputs:useSpecularWorkflow": (0, 1),
}


def preview_surface_findings(prim: Usd.Prim, times) -> list:
    """A UsdPreviewSurface's colors finite and >= 0, roughness, metallic,
    opacity and opacityThreshold in [0, 1], ior finite and >= 0, normal
    finite, useSpecularWorkflow 0 or 1 (other shaders are not read)."""
    if prim.GetAttribute("info:id").Get() != "UsdPreviewSurface":
        return []
    return [f for name, (lo, hi) in PREVIEW_SURFACE_RANGES.items()
            for f in _components(prim, name, times, lo, hi)]


# --- implicit gprims and point instancers ------------------------------------

# The size attributes of UsdGeom Cube, Sphere, Cylinder(_1), Cone, Capsule(_1)
# and Plane that gprim_adapter.py tessellates from.
GPRIM_SIZES = ("size", "radius", "radiusTop", "radiusBottom", "height", "width", "length")
GPRIM_TYPES = ("Cube", "Sphere", "Cylinder", "Cylinder_1", "Cone", "Capsule", "Capsule_1",
               "Plane")


def gprim_findings(prim: Usd.Prim, times) -> list:
    """Every size attribute finite and >= 0 (0: an empty surface), axis one
    of X, Y, Z."""
    findings = [f for name in GPRIM_SIZES for f in _scalar(prim, name, times, 0, INF)]
    return findings + _token(prim, "axis", times)


# Per-instance arrays of a PointInstancer: each empty or one entry per
# protoIndices entry (UsdGeomPointInstancer's rule), every component finite.
INSTANCER_ARRAYS = ("positions", "orientations", "orientationsf", "scales", "velocities",
                    "accelerations", "angularVelocities")


def point_instancer_findings(prim: Usd.Prim, times) -> list:
    """protoIndices within the prototypes, the per-instance arrays finite
    and as long as protoIndices (or empty; positions required)."""
    count = len(UsdGeom.PointInstancer(prim).GetPrototypesRel().GetForwardedTargets())
    ids_attr = prim.GetAttribute("protoIndices")
    for time in times:
        ids = ids_attr.Get(time) if ids_attr else None
        n = 0 if ids is None else len(ids)
        if n and not (0 <= min(ids) and max(ids) < count):
            bad = next(i for i in ids if not 0 <= i < count)
            return [Finding("protoIndices", f"holds {bad}{_at(time)}; allowed: "
                                            f"[0, {count}) (the prototypes' indices)")]
        for name in INSTANCER_ARRAYS:
            attr = prim.GetAttribute(name)
            value = attr.Get(time) if attr else None
            size = 0 if value is None else len(value)
            if (size or name == "positions") and size != n:
                return [Finding(name, f"has {size} entries{_at(time)} for {n} protoIndices; "
                                      "allowed: one per instance" + ("" if name == "positions"
                                                                      else " or none"))]
            if size and not np.isfinite(np.asarray(value, np.float64)).all():
                return [Finding(name, f"holds a non-finite value{_at(time)}; allowed: finite")]
    return []


# --- meshes --------------------------------------------------------------------

MESH_ATTRS = ("points", "faceVertexCounts", "faceVertexIndices", "normals", "creaseIndices",
              "creaseLengths", "creaseSharpnesses", "cornerIndices", "cornerSharpnesses",
              "holeIndices", "subdivisionScheme", "interpolateBoundary",
              "faceVaryingLinearInterpolation", "triangleSubdivisionRule")


def _array(prim, name, time):
    """The attribute's numbers, or None (unauthored, or of a foreign type,
    which the mesh adapter reports with the type it found)."""
    attr = prim.GetAttribute(name)
    value = attr.Get(time) if attr else None
    if value is None or isinstance(value, str):
        return None
    try:
        return np.asarray(value, np.float64).reshape(-1) if name != "points" else \
            np.asarray(value, np.float64)
    except (TypeError, ValueError):
        return None


def _indices_in(name, values, count, what, time) -> list:
    """A finding when an index array holds a value outside [0, count)."""
    if values is None or not len(values) or (values.min() >= 0 and values.max() < count):
        return []
    bad = values[(values < 0) | (values >= count)][0]
    return [Finding(name, f"holds {show(bad)}{_at(time)}; allowed: [0, {count}) ({what})")]


def mesh_findings(prim: Usd.Prim, times) -> list:
    """A UsdGeomMesh's topology and data as the renderer reads them: points
    and normals finite; faceVertexCounts >= 0 (faces of fewer than 3 are
    skipped) summing to faceVertexIndices' length, whose entries index the
    points; creases, corners and holes consistent and in range with finite
    sharpnesses >= 0; the subdivision tokens among the schema's; the primvars
    the renderer reads (_READ_PRIMVARS) finite with indices in range."""
    for time in times:
        points = _array(prim, "points", time)
        if points is None:
            continue
        findings = []
        if not np.isfinite(points).all():
            return [Finding("points", f"holds a non-finite coordinate{_at(time)}; allowed: "
                                      "finite")]
        counts = _array(prim, "faceVertexCounts", time)
        fvi = _array(prim, "faceVertexIndices", time)
        counts = np.zeros(0) if counts is None else counts
        fvi = np.zeros(0) if fvi is None else fvi
        if len(counts) and counts.min() < 0:  # faces of 0-2 vertices are skipped, as Storm does
            return [Finding("faceVertexCounts", f"holds {show(counts.min())}{_at(time)}; "
                                                "allowed: >= 0 vertices per face")]
        if counts.sum() != len(fvi):
            return [Finding("faceVertexCounts", f"sums to {show(counts.sum())}{_at(time)} for "
                                                f"{len(fvi)} faceVertexIndices; allowed: equal")]
        findings += _indices_in("faceVertexIndices", fvi, len(points), "the points", time)
        normals = _array(prim, "normals", time)
        if normals is not None and not np.isfinite(normals).all():
            findings.append(Finding("normals", f"holds a non-finite value{_at(time)}; "
                                               "allowed: finite"))
        findings += _subdivision_findings(prim, time, len(points), len(counts))
        findings += _primvar_findings(prim, time)
        if findings:
            return findings
    return [f for name in MESH_ATTRS[10:] for f in _token(prim, name, times)]


def _subdivision_findings(prim, time, n_points, n_faces) -> list:
    crease_idx, lengths = _array(prim, "creaseIndices", time), _array(prim, "creaseLengths", time)
    sharp = _array(prim, "creaseSharpnesses", time)
    findings = _indices_in("creaseIndices", crease_idx, n_points, "the points", time)
    n_idx = 0 if crease_idx is None else len(crease_idx)
    if (0 if lengths is None else lengths.sum()) != n_idx or (lengths is not None and len(lengths)
                                                              and lengths.min() < 2):
        findings.append(Finding("creaseLengths", f"does not split the {n_idx} creaseIndices "
                                                 f"into creases of >= 2 points{_at(time)}"))
    n_creases = 0 if lengths is None else len(lengths)
    n_sharp = 0 if sharp is None else len(sharp)
    if n_sharp not in (n_creases, n_idx - n_creases):
        findings.append(Finding("creaseSharpnesses", f"has {n_sharp} values{_at(time)} for "
                                                     f"{n_creases} creases; allowed: one per "
                                                     "crease or one per crease edge"))
    corners, corner_w = _array(prim, "cornerIndices", time), _array(prim, "cornerSharpnesses", time)
    findings += _indices_in("cornerIndices", corners, n_points, "the points", time)
    if (0 if corners is None else len(corners)) != (0 if corner_w is None else len(corner_w)):
        findings.append(Finding("cornerSharpnesses", f"needs one value per corner{_at(time)}"))
    for name, w in (("creaseSharpnesses", sharp), ("cornerSharpnesses", corner_w)):
        if w is not None and len(w) and not (np.isfinite(w).all() and w.min() >= 0):
            findings.append(Finding(name, f"holds {show(w[~(np.isfinite(w) & (w >= 0))][0])}"
                                          f"{_at(time)}; allowed: finite and >= 0"))
    return findings + _indices_in("holeIndices", _array(prim, "holeIndices", time), n_faces,
                                  "the faces", time)


# Primvars the renderer reads: normals, displayColor/Opacity and texture
# coordinates (any texCoord or float2 primvar can be a material's st).
# Others are the pipeline's own data and are not judged.
_READ_PRIMVARS = ("primvars:normals", "primvars:displayColor", "primvars:displayOpacity")


def _primvar_findings(prim, time) -> list:
    for pv in UsdGeom.PrimvarsAPI(prim).GetPrimvarsWithAuthoredValues():
        scalar = pv.GetTypeName().scalarType
        if pv.GetAttr().GetName() not in _READ_PRIMVARS and \
                scalar.role != "TextureCoordinate" and scalar != Sdf.ValueTypeNames.Float2:
            continue
        found = primvar_findings(pv, time)
        if found:
            return found
    return []


def primvar_findings(pv: UsdGeom.Primvar, time) -> list:
    """One primvar at `time`: its values finite, its indices (if indexed)
    within them. Also the mesh adapter's check before ComputeFlattened,
    which prints a multi-line warning and returns None on a bad index."""
    name = pv.GetAttr().GetName()
    value = pv.Get(time)
    if value is None or isinstance(value, str):
        return []
    try:
        values = np.asarray(value, np.float64)
    except (TypeError, ValueError):  # tokens, strings, asset paths
        return []
    if values.size and not np.isfinite(values).all():
        return [Finding(name, f"holds a non-finite value{_at(time)}; allowed: finite")]
    if pv.IsIndexed():
        idx = np.asarray(pv.GetIndices(time), np.float64)
        count = len(values) if values.ndim else 1
        return _indices_in(name + ":indices", idx, count, "its values", time)
    return []


# --- render settings, groove grid --------------------------------------------

def resolution_findings(prim: Usd.Prim, times) -> list:
    """UsdRenderSettingsBase resolution: both sides in [1, 65536] pixels."""
    return _components(prim, "resolution", times, 1, MAX_PIXELS_PER_SIDE)


RENDER_SETTINGS_ATTRS = ("pixelAspectRatio", "dataWindowNDC", "aspectRatioConformPolicy",
                         COMPRESSION_ATTR)


def render_settings_findings(prim: Usd.Prim, times) -> list:
    """UsdRenderSettingsBase (settings and products): pixelAspectRatio
    finite and > 0, dataWindowNDC finite with xmin < xmax and ymin < ymax
    (it may reach beyond [0, 1]: overscan), aspectRatioConformPolicy one of
    the schema's allowed tokens."""
    findings = _scalar(prim, "pixelAspectRatio", times, 0, INF, lo_open=True)
    findings += _components(prim, "dataWindowNDC", times, -INF, INF)
    window = prim.GetAttribute("dataWindowNDC")
    for time in times if window and not findings else ():
        value = window.Get(time)
        if value is not None and not (value[0] < value[2] and value[1] < value[3]):
            findings.append(Finding("dataWindowNDC", f"is {show(np.asarray(value))}"
                                                     f"{_at(time)}; allowed: xmin < xmax and "
                                                     "ymin < ymax (xmin, ymin, xmax, ymax)"))
            break
    return findings + _token(prim, "aspectRatioConformPolicy", times) + \
        _compression_findings(prim, times)


def _compression_findings(prim, times) -> list:
    """driver:parameters:OpenEXR:compression, where authored: one of the
    OpenEXR compressions furrow writes (a string or token)."""
    attr = prim.GetAttribute(COMPRESSION_ATTR)
    for time in times if attr and attr.HasAuthoredValue() else ():
        value = attr.Get(time)
        if not (isinstance(value, str) and value in EXR_COMPRESSIONS):
            what = repr(value) if isinstance(value, str) else f"a {type(value).__name__}"
            return [Finding(COMPRESSION_ATTR, f"is {what}{_at(time)}; allowed (a string): "
                                              f"{', '.join(EXR_COMPRESSIONS)}")]
    return []


def pixel_filter_findings(prim: Usd.Prim, times) -> list:
    """furrow:pixelFilter one of the pixel filters, furrow:pixelFilterWidth
    a number in (0, 16] pixels (pixel_filter.py)."""
    return (_custom_token(prim, FILTER_ATTR, times, FILTERS) or
            _scalar(prim, WIDTH_ATTR, times, 0, MAX_WIDTH, lo_open=True))


def section5_footprint_findings(prim: Usd.Prim, times) -> list:
    """furrow:section5Footprint a token, polygon or segments (contract.py)."""
    return _custom_token(prim, SECTION5_ATTR, times, SECTION5_FOOTPRINTS)


def _custom_token(prim, name, times, allowed) -> list:
    """A finding when the namespaced attribute `name` (no schema gives it
    allowedTokens) holds something other than a token among `allowed`."""
    attr = prim.GetAttribute(name)
    for time in times if attr else ():
        value = attr.Get(time)
        if value is not None and not isinstance(value, str):
            return [Finding(name, f"holds {attr.GetTypeName()} {value!r}{_at(time)}; "
                                  "expected a token")]
        if value is not None and value not in allowed:
            return [Finding(name, f"is '{value}'{_at(time)}; allowed: {', '.join(allowed)}")]
    return []


def _token(prim, name, times) -> list:
    """A finding when a token attribute holds a value outside its schema's
    allowedTokens."""
    attr = prim.GetAttribute(name)
    allowed = list(attr.GetMetadata("allowedTokens") or []) if attr else []
    for time in times if allowed else ():
        value = attr.Get(time)
        if value is not None and value not in allowed:
            return [Finding(name, f"is '{value}'{_at(time)}; allowed: {', '.join(allowed)}")]
    return []


def grid_findings(prim: Usd.Prim, times) -> list:
    """groove:gridResolution: both in [0, 65536] cells (0 = automatic)."""
    return _components(prim, "groove:gridResolution", times, 0, MAX_GRID_PER_SIDE)
