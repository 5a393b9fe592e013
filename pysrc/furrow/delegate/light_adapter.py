"""UsdLux lights -> physical quantities for the render core.

Conventions (docs/conventions.md):
- Every light's emitted luminance is L = intensity * 2^exposure * color
  (times the blackbody colour of colorTemperature when
  enableColorTemperature), times LightAPI inputs:diffuse / inputs:specular
  for the two lobes. With inputs:normalize an area light's L is divided by
  its world surface area (rect w h, disk pi r^2, sphere 4 pi r^2, cylinder
  2 pi r length), so its power does not change with its size.
- DistantLight (emits along its -Z axis): with inputs:normalize = true, or
  angle = 0 (a sharp directional light), L is the irradiance on a surface
  facing the light. Otherwise the light is a disc of angular diameter
  `angle` degrees with luminance L, whose irradiance is L * solid angle
  = L * 2 pi (1 - cos(angle / 2)). angle > 0 casts soft shadows.
- SphereLight: with treatAsPoint = true or radius = 0, L is the radiant
  intensity I of a point light (irradiance I cos / d^2). Otherwise a sphere
  of world radius r and luminance L, sampled by the cone it subtends
  (irradiance L pi r^2 / d^2 on a facing point).
- RectLight (width x height in XY), DiskLight (radius in XY): one-sided,
  emitting along -Z. CylinderLight: radius, length along X, emitting from its
  side. All are sampled by area, with soft shadows.
- DomeLight: uniform L, or a lat-long inputs:texture:file scaled by L,
  mapped as Storm maps it; a textured dome is the visible background.
- ShapingAPI: shaping:cone:angle / softness and shaping:focus on sphere,
  rect, disk and cylinder lights (see cpp/src/scene/lights/light_sample.h).
"""
import math

import numpy as np
from pxr import Gf, Sdf, UsdGeom, UsdLux

from ..validation.scene_checks import light_findings, refuse
from .assets import local_file


def _get(attr, time, default):
    value = attr.Get(time) if attr else None
    return default if value is None else value


def _emission(prim, time):
    """(L rgb, diffuse, specular, normalize) of a LightAPI prim; raises
    FurrowError for values outside furrow:LightValues' ranges."""
    refuse(prim, light_findings(prim, [time]))
    light = UsdLux.LightAPI(prim)
    color = np.array(_get(light.GetColorAttr(), time, (1, 1, 1)), dtype=np.float64)
    if _get(light.GetEnableColorTemperatureAttr(), time, False):
        kelvin = _get(light.GetColorTemperatureAttr(), time, 6500.0)
        color = color * np.array(UsdLux.BlackbodyTemperatureAsRgb(kelvin), np.float64)
    lum = (_get(light.GetIntensityAttr(), time, 1.0) *
           2.0 ** _get(light.GetExposureAttr(), time, 0.0) * color)
    return (lum, float(_get(light.GetDiffuseAttr(), time, 1.0)),
            float(_get(light.GetSpecularAttr(), time, 1.0)),
            bool(_get(light.GetNormalizeAttr(), time, False)))


def _rows(m):
    return [[m[i][j] for j in range(4)] for i in range(4)]


def _uniform_scale(m: Gf.Matrix4d) -> float:
    return abs(m.ExtractRotationMatrix().GetDeterminant()) ** (1 / 3)


def _shaping(prim, time) -> dict:
    if not prim.HasAPI(UsdLux.ShapingAPI):
        return {}
    s = UsdLux.ShapingAPI(prim)
    return {"cone_angle": float(_get(s.GetShapingConeAngleAttr(), time, 90.0)),
            "cone_softness": float(_get(s.GetShapingConeSoftnessAttr(), time, 0.0)),
            "focus": float(_get(s.GetShapingFocusAttr(), time, 0.0))}


def _unsupported(prim, time, ignored, names):
    """Record authored attributes this renderer does not model."""
    for name in names:
        attr = prim.GetAttribute(name)
        if attr and attr.HasAuthoredValue():
            value = attr.Get(time)
            if value not in (None, "", Sdf.AssetPath("")):
                ignored.add(f"{prim.GetTypeName()} {name}", prim)
    if prim.HasAPI(UsdLux.ShadowAPI) and not _get(UsdLux.ShadowAPI(prim).GetShadowEnableAttr(),
                                                  time, True):
        ignored.add(f"{prim.GetTypeName()} inputs:shadow:enable = false", prim)
    if UsdLux.LightAPI(prim).GetFiltersRel().GetTargets():
        ignored.add("light:filters", prim)


def light_emits(prim, time) -> bool:
    """Whether a light can brighten any surface (for the black-image warning)."""
    lum, kd, ks, _ = _emission(prim, time)
    return bool(lum.max() > 0 and max(kd, ks) > 0)


def add_distant_light(core_scene, prim, time, xform_cache, ignored):
    light = UsdLux.DistantLight(prim)
    lum, kd, ks, normalize = _emission(prim, time)
    angle = _get(light.GetAngleAttr(), time, 0.53)
    if not normalize and angle > 0:
        lum = lum * 2 * math.pi * (1 - math.cos(math.radians(angle) / 2))
    m = xform_cache.GetLocalToWorldTransform(prim)
    to_light = m.TransformDir(Gf.Vec3d(0, 0, 1)).GetNormalized()
    core_scene.add_distant_light(list(to_light), list(lum), kd, ks, angle=angle)
    _unsupported(prim, time, ignored, [])


def add_sphere_light(core_scene, prim, time, xform_cache, ignored):
    light = UsdLux.SphereLight(prim)
    lum, kd, ks, normalize = _emission(prim, time)
    m = xform_cache.GetLocalToWorldTransform(prim)
    radius = _get(light.GetRadiusAttr(), time, 0.5) * _uniform_scale(m)
    shaping = _shaping(prim, time)
    if _get(light.GetTreatAsPointAttr(), time, False) or radius == 0:
        core_scene.add_point_light(list(m.Transform(Gf.Vec3d(0, 0, 0))), list(lum), kd, ks,
                                   to_world=_rows(m), **shaping)
    else:
        if normalize:
            lum = lum / (4 * math.pi * radius * radius)
        core_scene.add_sphere_light(_rows(m), list(lum), kd, ks, radius=radius, **shaping)
    _unsupported(prim, time, ignored, [])


def add_rect_light(core_scene, prim, time, xform_cache, ignored):
    light = UsdLux.RectLight(prim)
    lum, kd, ks, normalize = _emission(prim, time)
    m = xform_cache.GetLocalToWorldTransform(prim)
    w, h = _get(light.GetWidthAttr(), time, 1.0), _get(light.GetHeightAttr(), time, 1.0)
    if normalize:
        lum = lum / (w * h * _uniform_scale(m) ** 2)
    core_scene.add_rect_light(_rows(m), list(lum), kd, ks, width=w, height=h,
                              **_shaping(prim, time))
    _unsupported(prim, time, ignored, ["inputs:texture:file"])


def add_disk_light(core_scene, prim, time, xform_cache, ignored):
    light = UsdLux.DiskLight(prim)
    lum, kd, ks, normalize = _emission(prim, time)
    m = xform_cache.GetLocalToWorldTransform(prim)
    r = _get(light.GetRadiusAttr(), time, 0.5)
    if normalize:
        lum = lum / (math.pi * (r * _uniform_scale(m)) ** 2)
    core_scene.add_disk_light(_rows(m), list(lum), kd, ks, radius=r, **_shaping(prim, time))
    _unsupported(prim, time, ignored, [])


def add_cylinder_light(core_scene, prim, time, xform_cache, ignored):
    light = UsdLux.CylinderLight(prim)
    lum, kd, ks, normalize = _emission(prim, time)
    m = xform_cache.GetLocalToWorldTransform(prim)
    r, ln = _get(light.GetRadiusAttr(), time, 0.5), _get(light.GetLengthAttr(), time, 1.0)
    if _get(light.GetTreatAsLineAttr(), time, False):
        ignored.add("CylinderLight treatAsLine (rendered as a cylinder)", prim)
    if normalize:
        lum = lum / (2 * math.pi * r * ln * _uniform_scale(m) ** 2)
    core_scene.add_cylinder_light(_rows(m), list(lum), kd, ks, radius=r, length=ln,
                                  **_shaping(prim, time))
    _unsupported(prim, time, ignored, [])


# Storm's lat-long mapping has +Y at the zenith; a Z-up stage's dome (pole
# axis "scene" or "Z") is turned so that its zenith is +Z.
_Y_TO_Z = Gf.Matrix4d(1, 0, 0, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1)


def add_dome_light(core_scene, prim, time, xform_cache, ignored):
    light = UsdLux.DomeLight(prim)
    lum, kd, ks, _ = _emission(prim, time)
    m = xform_cache.GetLocalToWorldTransform(prim)
    pole = prim.GetAttribute("poleAxis")
    pole = _get(pole, time, "scene") if pole else "scene"
    if pole == "Z" or (pole == "scene" and UsdGeom.GetStageUpAxis(prim.GetStage()) == "Z"):
        m = _Y_TO_Z * m
    texture = ""
    asset = _get(light.GetTextureFileAttr(), time, None)
    if asset and asset.path:
        texture = local_file(asset.resolvedPath)
        if not texture:
            ignored.warn(f"{prim.GetPath()}: dome texture '{asset.path}' not found; "
                         "rendered as a uniform dome")
        fmt = _get(light.GetTextureFormatAttr(), time, "automatic")
        if texture and fmt not in ("automatic", "latlong"):
            ignored.add(f"DomeLight inputs:texture:format {fmt} (read as latlong)", prim)
    core_scene.add_dome_light(_rows(m), list(lum), kd, ks, texture=texture,
                              visible=bool(texture))
    if light.GetPortalsRel().GetTargets():
        ignored.add("DomeLight portals", prim)
    _unsupported(prim, time, ignored, [])


ADAPTERS = {"DistantLight": add_distant_light, "SphereLight": add_sphere_light,
            "RectLight": add_rect_light, "DiskLight": add_disk_light,
            "CylinderLight": add_cylinder_light, "DomeLight": add_dome_light,
            "DomeLight_1": add_dome_light}
