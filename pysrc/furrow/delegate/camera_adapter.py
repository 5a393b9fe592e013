"""UsdGeomCamera -> the render core's camera, framed as pxr's Gf.Camera does.

Gf.Camera turns apertures (tenths of a scene unit), focal length, aperture
offsets and projection into a Gf.Frustum; its window (on the plane at
distance 1 for perspective, in scene units for orthographic) is what the
core's ray generation uses. When the image aspect (width x pixel aspect
ratio / height) differs from the aperture's, the window is conformed by
UsdRender's aspectRatioConformPolicy (default expandAperture).
"""
from dataclasses import dataclass

from pxr import Gf, UsdGeom


@dataclass
class CameraData:
    cam_to_world: list      # 4x4 rows, USD row-vector convention
    orthographic: bool
    window: tuple           # (left, right, bottom, top)
    near: float
    far: float
    frustum: Gf.Frustum     # the conformed frustum, for tests and tools


CONFORM_POLICIES = ("expandAperture", "cropAperture", "adjustApertureWidth",
                    "adjustApertureHeight", "adjustPixelAspectRatio")


def conform_window(window: Gf.Range2d, aspect: float,
                   policy: str = "expandAperture") -> Gf.Range2d:
    """Change the window about its centre until width / height == aspect, as
    UsdRenderSettingsBase's aspectRatioConformPolicy says (for
    adjustPixelAspectRatio the window stays: the pixels change instead)."""
    lo, hi = window.GetMin(), window.GetMax()
    cx, cy = (lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2
    w, h = hi[0] - lo[0], hi[1] - lo[1]
    wider = w / h < aspect  # the image is wider than the aperture
    if policy == "adjustPixelAspectRatio":
        return Gf.Range2d(lo, hi)
    if policy == "adjustApertureWidth" or (policy == "expandAperture" and wider) or (
            policy == "cropAperture" and not wider):
        w = h * aspect
    else:
        h = w / aspect
    return Gf.Range2d(Gf.Vec2d(cx - w / 2, cy - h / 2), Gf.Vec2d(cx + w / 2, cy + h / 2))


def translate_camera(camera: UsdGeom.Camera, time, width: int, height: int,
                     pixel_aspect: float = 1.0, policy: str = "expandAperture") -> CameraData:
    gf_cam = camera.GetCamera(time)
    frustum = gf_cam.frustum
    frustum.SetWindow(conform_window(frustum.GetWindow(), width * pixel_aspect / height, policy))
    win = frustum.GetWindow()
    near, far = gf_cam.clippingRange.min, gf_cam.clippingRange.max
    m = gf_cam.transform
    return CameraData(
        cam_to_world=[[m[i][j] for j in range(4)] for i in range(4)],
        orthographic=gf_cam.projection == Gf.Camera.Orthographic,
        window=(win.GetMin()[0], win.GetMax()[0], win.GetMin()[1], win.GetMax()[1]),
        near=near,
        far=far,
        frustum=frustum,
    )
