"""UsdRenderSettings -> the camera and resolution a render defaults to."""
from dataclasses import dataclass
from typing import Optional

from pxr import UsdRender


@dataclass
class RenderSettingsData:
    prim: Optional[object] = None
    camera_path: Optional[str] = None
    resolution: Optional[tuple] = None


def find_render_settings(stage) -> RenderSettingsData:
    """The stage's renderSettingsPrimPath settings, else the first found."""
    settings = UsdRender.Settings.GetStageRenderSettings(stage)
    if not settings:
        settings = next((UsdRender.Settings(p) for p in stage.Traverse()
                         if p.IsA(UsdRender.Settings)), None)
    if not settings:
        return RenderSettingsData()
    targets = settings.GetCameraRel().GetForwardedTargets()
    res = settings.GetResolutionAttr().Get()
    return RenderSettingsData(
        prim=settings.GetPrim(),
        camera_path=str(targets[0]) if targets else None,
        resolution=(int(res[0]), int(res[1])) if res is not None else None,
    )
