"""UsdLux lights -> physical quantities for the render core.

Conventions (docs/conventions.md):
- Every light's emitted luminance is L = intensity * 2^exposure * color,
  times LightAPI inputs:diffuse / inputs:specular for the two lobes.
- DistantLight (emits along its -Z axis): with inputs:normalize = true, or
  angle = 0 (a sharp directional light), L is the irradiance on a surface
  facing the light. Otherwise the light is a disc of angular diameter
  `angle` degrees with luminance L, whose irradiance is L * solid angle
  = L * 2 pi (1 - cos(angle / 2)). Shadows are sharp (cone axis).
- SphereLight: with treatAsPoint = true or radius = 0, L is the radiant
  intensity I of a point light (irradiance I cos / d^2). Otherwise a sphere
  of world radius r and luminance L has I = L * pi r^2, or with normalize
  (luminance divided by the area 4 pi r^2) I = L / 4; it is shaded as a
  point at its centre (small-radius approximation).
"""
import math

from pxr import Gf, UsdLux

from ..validation.scene_checks import light_emission, light_findings, refuse


def _emission(light: UsdLux.LightAPI, time):
    """Raises FurrowError for values outside furrow:LightValues' ranges."""
    refuse(light.GetPrim(), light_findings(light.GetPrim(), [time]))
    lum = light_emission(light, time)
    diffuse = light.GetDiffuseAttr().Get(time)
    specular = light.GetSpecularAttr().Get(time)
    normalize = bool(light.GetNormalizeAttr().Get(time))
    return lum, (1.0 if diffuse is None else diffuse), (1.0 if specular is None else specular), normalize


# Each adapter adds one light to the core scene and returns whether it emits.
def add_distant_light(core_scene, prim, time, xform_cache) -> bool:
    light = UsdLux.DistantLight(prim)
    lum, kd, ks, normalize = _emission(UsdLux.LightAPI(prim), time)
    angle = light.GetAngleAttr().Get(time) or 0.0
    if not normalize and angle > 0:
        lum = lum * 2 * math.pi * (1 - math.cos(math.radians(angle) / 2))
    m = xform_cache.GetLocalToWorldTransform(prim)
    to_light = m.TransformDir(Gf.Vec3d(0, 0, 1)).GetNormalized()
    core_scene.add_distant_light(list(to_light), list(lum), kd, ks)
    return _emits(lum, kd, ks)


def add_sphere_light(core_scene, prim, time, xform_cache) -> bool:
    light = UsdLux.SphereLight(prim)
    lum, kd, ks, normalize = _emission(UsdLux.LightAPI(prim), time)
    m = xform_cache.GetLocalToWorldTransform(prim)
    # World radius under the transform's (assumed uniform) scale.
    radius = (light.GetRadiusAttr().Get(time) or 0.0) * abs(
        m.ExtractRotationMatrix().GetDeterminant()) ** (1 / 3)
    if not (light.GetTreatAsPointAttr().Get(time) or radius == 0):
        lum = lum / 4 if normalize else lum * math.pi * radius * radius
    position = m.Transform(Gf.Vec3d(0, 0, 0))
    core_scene.add_point_light(list(position), list(lum), kd, ks)
    return _emits(lum, kd, ks)


def _emits(lum, kd, ks) -> bool:
    """Whether a light can brighten any surface (for the black-image warning)."""
    return bool(lum.max() > 0 and max(kd, ks) > 0)


ADAPTERS = {"DistantLight": add_distant_light, "SphereLight": add_sphere_light}
