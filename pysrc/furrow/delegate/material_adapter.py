"""material:binding -> UsdPreviewSurface parameters for the render core.

Bindings are resolved as USD resolves them (UsdShadeMaterialBindingAPI
ComputeBoundMaterial: purposes, collections, inheritance; GeomSubsets of
familyName materialBind give per-face materials). Each UsdPreviewSurface
input is either its authored value (else the spec default) or, when
connected (through node graphs), one of:
- UsdUVTexture: file, st (UsdPrimvarReader_float2's varname, optionally
  through UsdTransform2d), wrapS/wrapT, scale, bias, fallback,
  sourceColorSpace (auto: sRGB for 8-bit formats by file extension), the
  output channel(s) r, g, b, a or rgb. A file that cannot be found is warned
  about and the fallback stands.
- UsdPrimvarReader_float/float3 of displayColor: the mesh's displayColor.
Anything else connected, and inputs the renderer does not model, are listed
as ignored. A mesh without a binding is shaded with its displayColor (as
Storm does), else a grey 0.18.
"""
import math
import os

import numpy as np
from pxr import Sdf, UsdShade

from .. import _core
from .assets import local_file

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
    "opacityThreshold": 0.0,
}
# Inputs that may be connected to a texture or primvar reader.
_TEXTURABLE = ("diffuseColor", "emissiveColor", "specularColor", "roughness", "metallic",
               "opacity", "normal")
# Inputs authored away from their default that the renderer does not model.
_UNMODELLED = {"clearcoat": 0.0, "displacement": 0.0, "occlusion": 1.0}
_WRAP = {"black": 1, "clamp": 2, "repeat": 3, "mirror": 4, "useMetadata": 0}
_EIGHT_BIT = {".png", ".jpg", ".jpeg", ".bmp", ".tga", ".gif"}
_CHANNELS = {"r": (0, 1), "g": (1, 1), "b": (2, 1), "a": (3, 1), "rgb": (0, 3)}


def _surface_shader(material: UsdShade.Material):
    shader = material.ComputeSurfaceSource()[0]
    if shader and shader.GetIdAttr().Get() == "UsdPreviewSurface":
        return shader
    return None


def _source(inp):
    """The shader output feeding an input (through node graphs) as
    (UsdShade.Shader, output name), or (None, value) for a plain value."""
    attrs = inp.GetValueProducingAttributes()
    if not attrs:
        return None, inp.Get()
    attr = attrs[0]
    if UsdShade.Output.IsOutput(attr):
        return UsdShade.Shader(attr.GetPrim()), UsdShade.Output(attr).GetBaseName()
    return None, attr.Get()


def _value(shader, name, default=None):
    inp = shader.GetInput(name) if shader else None
    if inp:
        src, v = _source(inp)
        if src is None and v is not None:
            return v
    return _DEFAULTS.get(name, default) if default is None else default


def _shader_id(shader) -> str:
    return str(shader.GetIdAttr().Get() or shader.GetPrim().GetTypeName())


def preview_surface(material: UsdShade.Material) -> "_core.PreviewSurface":
    """The core's PreviewSurface constants for a Material prim (defaults if none)."""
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

    def __init__(self, core_scene, ignored):
        self._core = core_scene
        self._ignored = ignored
        self._ids = {}
        self.any_emissive = False  # some translated material emits light
        self.uv_primvars = {}   # material id -> the primvar its textures read
        self._display = None

    def index_of(self, material: UsdShade.Material) -> int:
        if not material:
            return -1
        key = str(material.GetPath())
        if key not in self._ids:
            self._ids[key] = self._translate(material)
        return self._ids[key]

    def bound_to(self, prim) -> int:
        material, _ = UsdShade.MaterialBindingAPI(prim).ComputeBoundMaterial()
        return self.index_of(material)

    def face_materials(self, prim, faces: int, time):
        """Per-face material ids from GeomSubsets (familyName materialBind),
        or None when the mesh has none."""
        subsets = UsdShade.MaterialBindingAPI(prim).GetMaterialBindSubsets()
        if not subsets:
            return None
        out = np.full(faces, self.bound_to(prim), np.int32)
        for subset in subsets:
            idx = np.asarray(subset.GetIndicesAttr().Get(time) or [], np.int64)
            idx = idx[(idx >= 0) & (idx < faces)]
            out[idx] = self.bound_to(subset.GetPrim())
        return out

    def display_color_material(self) -> int:
        """Unbound meshes: diffuse from displayColor, 0.18 grey without it."""
        if self._display is None:
            self._display = self._core.add_material(_core.PreviewSurface())
            inp = self._core.add_texture_input("displayColor",
                                               fallback=[*_DEFAULTS["diffuseColor"], 1.0])
            self._core.set_material_inputs(self._display, {"diffuseColor": inp})
        return self._display

    # -- translation -------------------------------------------------------------
    def _translate(self, material) -> int:
        shader = _surface_shader(material)
        if shader is None:
            src = material.ComputeSurfaceSource()[0]
            if src or any(o.HasConnectedSource() for o in material.GetOutputs()):
                what = _shader_id(src) if src else "without a universal surface output"
                self._ignored.add(f"material network {what}", material.GetPrim())
        p = preview_surface(material)
        self.any_emissive |= max(p.emissive_color) > 0
        mid = self._core.add_material(p)
        if shader is None:
            return mid
        threshold = float(_value(shader, "opacityThreshold"))
        inputs = {}
        for name in _TEXTURABLE:
            inp = shader.GetInput(name)
            if not inp:
                continue
            src, out_name = _source(inp)
            if src is not None:
                idx = self._connected(mid, src, out_name, name, p, material)
                if idx is not None:
                    inputs[name] = idx
        for name, default in _UNMODELLED.items():
            inp = shader.GetInput(name)
            if inp and (_source(inp)[0] is not None or
                        (inp.Get() is not None and inp.Get() != default)):
                self._ignored.add(f"UsdPreviewSurface inputs:{name}", shader.GetPrim())
        if inputs or threshold > 0:
            self._core.set_material_inputs(mid, inputs, opacity_threshold=threshold)
        return mid

    def _connected(self, mid, src, out_name, name, p, material):
        """A core texture input for `name` fed by src.out_name, or None (the
        constant in p stands, set to the fallback where there is one)."""
        sid = _shader_id(src)
        if sid in ("UsdPrimvarReader_float3", "UsdPrimvarReader_float"):
            varname = _value(src, "varname", "")
            if varname != "displayColor":
                self._ignored.add(f"{sid} varname {varname}", src.GetPrim())
                return None
            fb = _value(src, "fallback", (0.18, 0.18, 0.18))
            fb = [fb] * 3 if isinstance(fb, (int, float)) else list(fb)
            return self._core.add_texture_input("displayColor", channels=1 if
                                                sid.endswith("float") else 3,
                                                fallback=[*fb[:3], 1.0])
        if sid != "UsdUVTexture":
            self._ignored.add(f"shader {sid}", src.GetPrim())
            return None
        first, count = _CHANNELS.get(out_name, (0, 3))
        fallback = [float(v) for v in _value(src, "fallback", (0.0, 0.0, 0.0, 1.0))]
        asset = _value(src, "file", Sdf.AssetPath(""))
        path = local_file(asset.resolvedPath) if isinstance(asset, Sdf.AssetPath) else ""
        shown = asset.path if isinstance(asset, Sdf.AssetPath) else asset
        why = "not found" if not path else _core.image_header_error(path)
        if why:
            why = why if why == "not found" else f"cannot be read ({' '.join(why.split())})"
            self._ignored.warn(f"{src.GetPath()}: texture file '{shown}' {why}; using its "
                               "fallback")
            self._set_constant(p, mid, name, fallback[first:first + count])
            return None
        st_var, xf = self._st(src)
        self.uv_primvars.setdefault(mid, st_var)
        space = str(_value(src, "sourceColorSpace", "auto"))
        srgb = space == "sRGB" or (space == "auto" and
                                   os.path.splitext(path)[1].lower() in _EIGHT_BIT)
        return self._core.add_texture_input(
            "texture", file=path, first_channel=first, channels=count,
            scale=[float(v) for v in _value(src, "scale", (1.0, 1.0, 1.0, 1.0))],
            bias=[float(v) for v in _value(src, "bias", (0.0, 0.0, 0.0, 0.0))],
            fallback=fallback, wrap_s=_WRAP.get(str(_value(src, "wrapS", "useMetadata")), 0),
            wrap_t=_WRAP.get(str(_value(src, "wrapT", "useMetadata")), 0), srgb=srgb,
            transform=xf)

    def _st(self, texture):
        """(primvar name, 2x3 transform) of a UsdUVTexture's st input."""
        xf = [1.0, 0.0, 0.0, 1.0, 0.0, 0.0]
        inp = texture.GetInput("st")
        src, _ = _source(inp) if inp else (None, None)
        if src is not None and _shader_id(src) == "UsdTransform2d":
            s = _value(src, "scale", (1.0, 1.0))
            r = math.radians(float(_value(src, "rotation", 0.0)))
            t = _value(src, "translation", (0.0, 0.0))
            c, n = math.cos(r), math.sin(r)
            xf = [c * s[0], -n * s[1], n * s[0], c * s[1], float(t[0]), float(t[1])]
            inner = src.GetInput("in")
            src, _ = _source(inner) if inner else (None, None)
        if src is not None and _shader_id(src) == "UsdPrimvarReader_float2":
            return str(_value(src, "varname", "st")), xf
        if src is not None:
            self._ignored.add(f"texture coordinates from {_shader_id(src)}", src.GetPrim())
        return "st", xf

    def _set_constant(self, p, mid, name, values):
        """A missing texture's fallback as the input's constant."""
        if name in ("diffuseColor", "emissiveColor", "specularColor") and len(values) == 3:
            setattr(p, {"diffuseColor": "diffuse_color", "emissiveColor": "emissive_color",
                        "specularColor": "specular_color"}[name], values)
        elif name in ("roughness", "metallic", "opacity") and len(values) == 1:
            setattr(p, name, values[0])
        else:
            return
        self._core.set_material(mid, p)
