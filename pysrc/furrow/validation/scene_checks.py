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
from pxr import Usd, UsdGeom, UsdLux

from ..contract import MAX_GRID_PER_SIDE, MAX_PIXELS_PER_SIDE, range_text
from ..errors import FurrowError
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
            if value is not None and not np.isfinite(np.asarray(value, np.float64)).all():
                return [Finding(op.GetName(), f"is {show(np.asarray(value, np.float64))}"
                                              f"{_at(time)}; allowed: finite values")]
    for time in times:
        if not _finite_matrix(xf.GetLocalTransformation(time)):
            return [Finding("xformOpOrder", f"the ops compose to a non-finite transform"
                                            f"{_at(time)}; allowed: finite values")]
    return []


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
                "projection")


def camera_findings(prim: Usd.Prim, times) -> list:
    """focalLength and apertures finite and > 0, offsets finite, projection
    perspective or orthographic, clippingRange finite with 0 <= near < far,
    an invertible world transform."""
    findings = (_scalar(prim, "focalLength", times, 0, INF, lo_open=True)
                + _scalar(prim, "horizontalAperture", times, 0, INF, lo_open=True)
                + _scalar(prim, "verticalAperture", times, 0, INF, lo_open=True)
                + _scalar(prim, "horizontalApertureOffset", times, -INF, INF)
                + _scalar(prim, "verticalApertureOffset", times, -INF, INF))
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
    return findings + world_transform_findings(prim, times)


# --- lights ----------------------------------------------------------------

LIGHT_ATTRS = ("inputs:intensity", "inputs:exposure", "inputs:color", "inputs:diffuse",
               "inputs:specular", "inputs:angle", "inputs:radius")
# 2^128 is already beyond float: no finite emission needs a larger exposure.
EXPOSURE_RANGE = (-128.0, 128.0)


def light_findings(prim: Usd.Prim, times) -> list:
    """intensity, diffuse, specular finite and >= 0, exposure in [-128, 128],
    color components finite and >= 0, their emission intensity * 2^exposure *
    color within float range, DistantLight angle in [0, 180] degrees,
    SphereLight radius >= 0, an invertible world transform."""
    findings = (_scalar(prim, "inputs:intensity", times, 0, INF)
                + _scalar(prim, "inputs:exposure", times, *EXPOSURE_RANGE)
                + _components(prim, "inputs:color", times, 0, INF)
                + _scalar(prim, "inputs:diffuse", times, 0, INF)
                + _scalar(prim, "inputs:specular", times, 0, INF))
    if prim.IsA(UsdLux.DistantLight):
        findings += _scalar(prim, "inputs:angle", times, 0, 180)
    if prim.IsA(UsdLux.SphereLight):
        findings += _scalar(prim, "inputs:radius", times, 0, INF)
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
    "inputs:opacity": (0, 1), "inputs:ior": (0, INF),
}


def preview_surface_findings(prim: Usd.Prim, times) -> list:
    """A UsdPreviewSurface's colors finite and >= 0, roughness, metallic and
    opacity in [0, 1], ior finite and >= 0 (other shaders are not read)."""
    if prim.GetAttribute("info:id").Get() != "UsdPreviewSurface":
        return []
    return [f for name, (lo, hi) in PREVIEW_SURFACE_RANGES.items()
            for f in _components(prim, name, times, lo, hi)]


# --- render settings, groove grid --------------------------------------------

def resolution_findings(prim: Usd.Prim, times) -> list:
    """UsdRenderSettings resolution: both sides in [1, 65536] pixels."""
    return _components(prim, "resolution", times, 1, MAX_PIXELS_PER_SIDE)


def grid_findings(prim: Usd.Prim, times) -> list:
    """groove:gridResolution: both in [0, 65536] cells (0 = automatic)."""
    return _components(prim, "groove:gridResolution", times, 0, MAX_GRID_PER_SIDE)
