"""material:binding -> UsdPreviewSurface parameters for the render core.

Only authored input values are read; an input connected to another shader
(a texture, say) falls back to the input's authored value or the spec's
default, since the core evaluates constant-parameter materials.
"""
from pxr import UsdShade

from .. import _core

# UsdPreviewSurface inputs and their spec defaults.
_DEFAULTS = {
    "diffuseColor": (0.18, 0.18, 0.18),
    "emissiveColor": (0.0, 0.0, 0.0),
    "specularColor": (0.0, 0.0, 0.0),
    "useSpecularWorkflow": 0,
    "roughness": 0.5,
    "metallic": 0.0,
    "ior": 1.5,
    "opacity": 1.0,
}


def _surface_shader(material: UsdShade.Material):
    shader = material.ComputeSurfaceSource()[0]
    if shader and shader.GetIdAttr().Get() == "UsdPreviewSurface":
        return shader
    return None


def _value(shader, name):
    inp = shader.GetInput(name) if shader else None
    if inp:
        v = inp.Get()
        if v is not None:
            return v
    return _DEFAULTS[name]


def preview_surface(material: UsdShade.Material) -> "_core.PreviewSurface":
    """The core's PreviewSurface for a Material prim (defaults if none)."""
    shader = _surface_shader(material) if material else None
    p = _core.PreviewSurface()
    p.diffuse_color = list(_value(shader, "diffuseColor"))
    p.emissive_color = list(_value(shader, "emissiveColor"))
    p.specular_color = list(_value(shader, "specularColor"))
    p.use_specular_workflow = bool(_value(shader, "useSpecularWorkflow"))
    p.roughness = float(_value(shader, "roughness"))
    p.metallic = float(_value(shader, "metallic"))
    p.ior = float(_value(shader, "ior"))
    p.opacity = float(_value(shader, "opacity"))
    return p


class MaterialTable:
    """Material prims -> core material indices, each translated once."""

    def __init__(self, core_scene):
        self._core = core_scene
        self._ids = {}
        self.any_emissive = False  # some translated material emits light

    def index_of(self, material: UsdShade.Material) -> int:
        if not material:
            return -1
        key = str(material.GetPath())
        if key not in self._ids:
            surface = preview_surface(material)
            self.any_emissive |= max(surface.emissive_color) > 0
            self._ids[key] = self._core.add_material(surface)
        return self._ids[key]

    def bound_to(self, prim) -> int:
        material, _ = UsdShade.MaterialBindingAPI(prim).ComputeBoundMaterial()
        return self.index_of(material)
