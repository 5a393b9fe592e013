"""UsdRenderSettings -> the camera, resolution and groove settings of a render.

GrooveRenderSettingsAPI on the settings prim carries the groove quality
settings; the CLI's --effects overrides its disabledEffects per effect.
"""
import dataclasses
from dataclasses import dataclass, field
from typing import Optional

from pxr import UsdRender

from ..contract import SECTION5_ATTR
from ..errors import FurrowError
from ..pixel_filter import settings_filter
from ..stage_index import StageIndex

EFFECTS = ("masking", "shadowing", "peaks", "intersections", "ends", "oversampling",
           "indirect", "transmission", "glossy_indirect")


@dataclass
class GrooveSettingsData:
    disabled: set = field(default_factory=set)
    oversampling_tolerance: float = 0.25
    max_oversampling: int = 4
    chordal_tolerance: float = 1e-3
    footprint_filter: str = "parallelogram"
    max_depth: int = 8
    # groove:glossyDirections (section 6.3; 0 = off)
    glossy_directions: int = 0
    # furrow:section5Footprint on the RenderSettings prim (contract.SECTION5_FOOTPRINTS)
    section5_footprint: str = "polygon"

    def with_overrides(self, overrides: dict, section5_footprint=None) -> "GrooveSettingsData":
        """overrides: effect name -> True (simulate where needed) / False (off);
        section5_footprint: the CLI's --section5-footprint (None: keep)."""
        disabled = set(self.disabled)
        for name, on in overrides.items():
            (disabled.discard if on else disabled.add)(name)
        return dataclasses.replace(self, disabled=disabled, section5_footprint=section5_footprint
                                   or self.section5_footprint)


@dataclass
class RenderSettingsData:
    prim: Optional[object] = None
    camera_path: Optional[str] = None
    resolution: Optional[tuple] = None
    grooves: GrooveSettingsData = field(default_factory=GrooveSettingsData)
    pixel_filter: tuple = ("box", 1.0)  # furrow:pixelFilter, furrow:pixelFilterWidth


def _groove_settings(prim) -> GrooveSettingsData:
    data = GrooveSettingsData()
    # Validated beforehand by furrow:RenderSettingsSection5Footprint.
    attr = prim.GetAttribute(SECTION5_ATTR)
    data.section5_footprint = str((attr.Get() if attr else None) or "polygon")
    if not prim.HasAPI("GrooveRenderSettingsAPI"):
        return data

    def get(name, default):
        attr = prim.GetAttribute(name)
        value = attr.Get() if attr else None
        return default if value is None else value

    data.disabled = set(get("groove:disabledEffects", []))
    data.oversampling_tolerance = float(get("groove:oversamplingTolerance", 0.25))
    data.max_oversampling = int(get("groove:maxOversampling", 4))
    data.chordal_tolerance = float(get("groove:chordalTolerance", 1e-3))
    data.footprint_filter = str(get("groove:footprintFilter", "parallelogram"))
    data.max_depth = int(get("groove:maxDepth", 8))
    data.glossy_directions = int(get("groove:glossyDirections", 0))
    return data


def select_render_settings(stage, path=None, index=None):
    """The RenderSettings prim of a render (husk -s, usdrecord
    --renderSettingsPrimPath): `path` when given, else the stage's
    renderSettingsPrimPath metadata, else the only RenderSettings prim
    (found through `index`, a StageIndex, made when not given).
    None when the stage has none; several without a choice is an error."""
    if path:
        prim = stage.GetPrimAtPath(path) if path.startswith("/") else None
        if not prim or not prim.IsA(UsdRender.Settings):
            raise FurrowError("is not a RenderSettings prim (--settings)", prim=path)
        return UsdRender.Settings(prim)
    settings = UsdRender.Settings.GetStageRenderSettings(stage)
    if settings:
        return settings
    found = (index or StageIndex(stage)).render_settings
    if len(found) > 1:
        raise FurrowError(f"{len(found)} RenderSettings prims and no renderSettingsPrimPath "
                          f"metadata: choose one with --settings "
                          f"({', '.join(str(p.GetPath()) for p in found[:3])})")
    return UsdRender.Settings(found[0]) if found else None


def find_render_settings(stage, path=None, index=None) -> RenderSettingsData:
    """The camera, resolution and groove settings of select_render_settings."""
    settings = select_render_settings(stage, path, index)
    if not settings:
        return RenderSettingsData()
    targets = settings.GetCameraRel().GetForwardedTargets()
    res = settings.GetResolutionAttr().Get()
    return RenderSettingsData(
        prim=settings.GetPrim(),
        camera_path=str(targets[0]) if targets else None,
        resolution=(int(res[0]), int(res[1])) if res is not None else None,
        grooves=_groove_settings(settings.GetPrim()),
        pixel_filter=settings_filter(settings.GetPrim()),
    )


def parse_effects(text: str) -> dict:
    """'masking=off,shadowing=on' -> {'masking': False, 'shadowing': True}."""
    out = {}
    for item in filter(None, (t.strip() for t in text.split(","))):
        name, _, value = item.partition("=")
        name, value = name.strip(), value.strip().lower()
        if name not in EFFECTS:
            raise ValueError(f"unknown effect '{name}' (one of {', '.join(EFFECTS)})")
        if value not in ("on", "off"):
            raise ValueError(f"effect '{name}' needs =on or =off, not '{value or item}'")
        out[name] = value == "on"
    return out
