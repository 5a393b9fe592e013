"""UsdRender products and vars: what a render writes when the stage says so.

A RenderSettings prim's `products` are the images of one render; each
RenderProduct names its file (productName, frame tokens allowed), may
override the settings' camera, resolution, pixelAspectRatio,
aspectRatioConformPolicy and dataWindowNDC, and lists its RenderVars
(orderedVars): the AOVs written as channels of one multi-channel OpenEXR.

A RenderVar's AOV name is `driver:parameters:aov:name` when authored, else
the prim's name; it names the channels: one channel for a scalar, `name.R`
`name.G` `name.B` for colours, `name.X` ... for vectors, and bare `R` `G` `B`
for a colour whose aov:name is authored empty (the beauty viewers show). Its sourceName is
one of SOURCES. color and alpha are the beauty's (box filtered over the
samples); every other source is the value at each pixel's centre ray,
unfiltered, as production renderers write depth, ids and coverage.
"""
from dataclasses import dataclass, field
from typing import Optional

import numpy as np
from pxr import Gf, UsdRender

from .delegate.camera_adapter import CONFORM_POLICIES
from .contract import COMPRESSION_ATTR
from .errors import FurrowError


@dataclass(frozen=True)
class Source:
    suffixes: tuple   # channel suffixes, () for one channel
    data_types: tuple  # accepted RenderVar dataType values


SOURCES = {
    "color": Source(("R", "G", "B"), ("color3f", "float3", "color3h")),
    "alpha": Source((), ("float", "half")),
    "depth": Source((), ("float", "half")),
    "normal": Source(("X", "Y", "Z"), ("normal3f", "vector3f", "float3")),
    "st": Source(("X", "Y"), ("texCoord2f", "float2")),
    "primId": Source((), ("int", "float")),
    "groove:coverage": Source((), ("float", "half")),
    "groove:facetId": Source((), ("int", "float")),
    "groove:id": Source((), ("int", "float")),
}
BEAUTY = ("color", "alpha")  # from the beauty image, not the AOV pass


HALF_TYPES = ("half", "color3h")  # RenderVar dataTypes stored as 16-bit half channels


@dataclass
class VarSpec:
    name: str
    source: str
    prim: str
    half: bool = False  # dataType half or color3h: written as half, rendered as float

    @property
    def channels(self) -> list:
        suffixes = SOURCES[self.source].suffixes
        if not suffixes:
            return [self.name]
        return [f"{self.name}.{s}" if self.name else s for s in suffixes]


@dataclass
class ProductSpec:
    name: str                       # productName, frame tokens unexpanded
    prim: Optional[str] = None      # None: the command line's -o
    camera: Optional[str] = None
    resolution: Optional[tuple] = None
    pixel_aspect: float = 1.0
    policy: str = "expandAperture"
    data_window: tuple = (0.0, 0.0, 1.0, 1.0)  # NDC xmin, ymin, xmax, ymax (y up)
    vars: list = field(default_factory=list)
    motion_blur: bool = True  # False: disableMotionBlur / instantaneousShutter authored
    compression: str = "zip"  # the EXR's, one of contract.EXR_COMPRESSIONS

    @property
    def needs_aovs(self) -> bool:
        return any(v.source not in BEAUTY for v in self.vars)

    @property
    def channels(self) -> list:
        return [c for v in self.vars for c in v.channels]

    @property
    def half_channels(self) -> list:
        return [c for v in self.vars if v.half for c in v.channels]


def _value(prim_schemas, getter):
    """The first authored value among the schemas (product, then settings),
    else the schema fallback of the last."""
    for schema in prim_schemas:
        attr = getattr(schema, getter)()
        if attr.HasAuthoredValue():
            return attr.Get()
    return getattr(prim_schemas[-1], getter)().Get()


def motion_blur_allowed(chain) -> bool:
    """UsdRenderSettingsBase's switches, product over settings."""
    return not (_value(chain, "GetDisableMotionBlurAttr") or
                _value(chain, "GetInstantaneousShutterAttr"))


def _read_var(stage, path) -> VarSpec:
    var = UsdRender.Var(stage.GetPrimAtPath(path))
    if not var:
        raise FurrowError("is not a RenderVar prim (orderedVars)", prim=str(path))
    source = str(var.GetSourceNameAttr().Get() or "")
    if source not in SOURCES:
        raise FurrowError(f"sourceName '{source}' is not an AOV furrow renders "
                          f"({', '.join(SOURCES)})", prim=str(path), prop="sourceName")
    data_type = str(var.GetDataTypeAttr().Get())
    if data_type not in SOURCES[source].data_types:
        raise FurrowError(f"dataType '{data_type}' does not fit sourceName '{source}' "
                          f"({' or '.join(SOURCES[source].data_types)})",
                          prim=str(path), prop="dataType")
    aov_name = var.GetPrim().GetAttribute("driver:parameters:aov:name")
    name = str(aov_name.Get() if aov_name and aov_name.HasAuthoredValue()
               else var.GetPrim().GetName())
    if not name and not SOURCES[source].suffixes:
        raise FurrowError(f"a '{source}' RenderVar needs a non-empty aov:name (one channel)",
                          prim=str(path), prop="driver:parameters:aov:name")
    return VarSpec(name, source, str(path), data_type in HALF_TYPES)


def _compression(product: UsdRender.Product) -> str:
    """The product's EXR compression: driver:parameters:OpenEXR:compression
    (a string or token, as husk reads it; furrow:RenderSettingsValues has
    checked it), else OpenEXR's default zip."""
    attr = product.GetPrim().GetAttribute(COMPRESSION_ATTR)
    return str(attr.Get()) if attr and attr.HasAuthoredValue() else "zip"


def read_products(stage, settings: UsdRender.Settings) -> list:
    """The RenderProducts of a settings prim, in `products` order."""
    products = []
    for path in settings.GetProductsRel().GetForwardedTargets():
        product = UsdRender.Product(stage.GetPrimAtPath(path))
        if not product:
            raise FurrowError("is not a RenderProduct prim (products)", prim=str(path))
        kind = product.GetProductTypeAttr().Get()
        if kind != "raster":
            raise FurrowError(f"productType '{kind}' is not supported (raster)",
                              prim=str(path), prop="productType")
        name = str(product.GetProductNameAttr().Get() or "")
        if not name.lower().endswith(".exr"):
            raise FurrowError(f"productName '{name}' must be an OpenEXR file (.exr): a product "
                              "holds every RenderVar as channels", prim=str(path),
                              prop="productName")
        chain = (product, settings)
        cams = product.GetCameraRel().GetForwardedTargets() or \
            settings.GetCameraRel().GetForwardedTargets()
        res = _value(chain, "GetResolutionAttr")
        policy = str(_value(chain, "GetAspectRatioConformPolicyAttr"))
        if policy not in CONFORM_POLICIES:
            raise FurrowError(f"aspectRatioConformPolicy '{policy}' is unknown "
                              f"({', '.join(CONFORM_POLICIES)})", prim=str(path))
        window = tuple(float(v) for v in _value(chain, "GetDataWindowNDCAttr"))
        if not (window[0] < window[2] and window[1] < window[3]):
            raise FurrowError(f"dataWindowNDC {window} is empty", prim=str(path),
                              prop="dataWindowNDC")
        par = float(_value(chain, "GetPixelAspectRatioAttr"))
        if not par > 0:
            raise FurrowError("pixelAspectRatio must be > 0", prim=str(path),
                              prop="pixelAspectRatio")
        vars_ = [_read_var(stage, v) for v in product.GetOrderedVarsRel().GetForwardedTargets()]
        spec = ProductSpec(name, str(path), str(cams[0]) if cams else None,
                           (int(res[0]), int(res[1])), par, policy, window,
                           vars_ or beauty_vars(), motion_blur_allowed(chain),
                           _compression(product))
        _check_unique_channels(spec)
        products.append(spec)
    return products


def beauty_vars() -> list:
    """The vars of a product without orderedVars (and of -o): R, G, B, A."""
    return [VarSpec("", "color", ""), VarSpec("A", "alpha", "")]


def _check_unique_channels(spec: ProductSpec):
    channels = spec.channels
    if len(set(channels)) != len(channels):
        dup = next(c for c in channels if channels.count(c) > 1)
        raise FurrowError(f"two RenderVars write channel '{dup}'", prim=spec.prim)


def data_window_pixels(window, width, height) -> tuple:
    """dataWindowNDC -> pixel rectangle (x0, y0, x1, y1), rows from the top:
    the pixels whose centres lie inside the window (NDC y points up)."""
    x0 = int(np.clip(np.ceil(window[0] * width - 0.5), 0, width))
    x1 = int(np.clip(np.ceil(window[2] * width - 0.5), 0, width))
    y0 = int(np.clip(np.ceil((1 - window[3]) * height - 0.5), 0, height))
    y1 = int(np.clip(np.ceil((1 - window[1]) * height - 0.5), 0, height))
    if x1 <= x0 or y1 <= y0:
        raise FurrowError(f"dataWindowNDC {tuple(window)} covers no pixel centre")
    return x0, y0, x1, y1


def assemble_channels(spec: ProductSpec, rgba, aovs) -> np.ndarray:
    """(H, W, C) float32 pixels in channel order from the beauty and AOVs."""
    planes = []
    for var in spec.vars:
        if var.source == "color":
            data = rgba[..., :3]
        elif var.source == "alpha":
            data = rgba[..., 3]
        else:
            data = aovs[var.source]
        planes.append(data.reshape(data.shape[0], data.shape[1], -1))
    return np.ascontiguousarray(np.concatenate(planes, axis=2), dtype=np.float32)


def _matrix(m: Gf.Matrix4d) -> list:
    return [m[i][j] for i in range(4) for j in range(4)]


def camera_metadata(camera) -> dict:
    """OpenEXR's standard camera attributes (row vectors, as Imath and USD):
    worldToCamera and worldToNDC of the conformed frustum."""
    view = camera.frustum.ComputeViewMatrix()
    return {"worldToCamera": _matrix(view),
            "worldToNDC": _matrix(view * camera.frustum.ComputeProjectionMatrix())}
