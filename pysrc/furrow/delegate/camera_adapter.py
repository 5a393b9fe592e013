"""UsdGeomCamera -> the render core's camera, framed as pxr's Gf.Camera does.

Gf.Camera turns apertures (tenths of a scene unit), focal length, aperture
offsets and projection into a Gf.Frustum; its window (on the plane at
distance 1 for perspective, in scene units for orthographic) is what the
core's ray generation uses. When the image aspect (width x pixel aspect
ratio / height) differs from the aperture's, the window is conformed by
UsdRender's aspectRatioConformPolicy (default expandAperture).
"""
import math
from dataclasses import dataclass

from pxr import Gf, UsdGeom

from ..validation.scene_checks import camera_findings, refuse


@dataclass
class CameraData:
    cam_to_world: list      # 4x4 rows, USD row-vector convention
    orthographic: bool
    window: tuple           # (left, right, bottom, top)
    near: float
    far: float
    frustum: Gf.Frustum     # the conformed frustum, for tests and tools
    # UsdGeomCamera's exposure (exposure, ISO, shutter, f-stop, responsivity)
    # as pxr computes it: the factor on the rendered radiance.
    exposure_scale: float = 1.0
    # Depth of field: the thin lens of UsdGeomCamera's fStop and
    # focusDistance (scene units; lens radius focal length / (2 fStop)), 0 =
    # a pinhole (fStop 0, or orthographic).
    lens_radius: float = 0.0
    focus_distance: float = 1.0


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
    """Raises FurrowError for values outside furrow:CameraValues' ranges at `time`."""
    refuse(camera.GetPrim(), camera_findings(camera.GetPrim(), [time]))
    data = translate_gf_camera(camera.GetCamera(time), width, height, pixel_aspect, policy)
    data.exposure_scale = float(camera.ComputeLinearExposureScale(time))
    return data


def translate_gf_camera(gf_cam: Gf.Camera, width: int, height: int, pixel_aspect: float = 1.0,
                        policy: str = "expandAperture") -> CameraData:
    frustum = gf_cam.frustum
    frustum.SetWindow(conform_window(frustum.GetWindow(), width * pixel_aspect / height, policy))
    win = frustum.GetWindow()
    near, far = gf_cam.clippingRange.min, gf_cam.clippingRange.max
    m = gf_cam.transform
    # Gf.Camera's focal length is in tenths of a scene unit.
    lens = gf_cam.focalLength * 0.1 / (2 * gf_cam.fStop) if gf_cam.fStop > 0 else 0.0
    return CameraData(
        cam_to_world=[[m[i][j] for j in range(4)] for i in range(4)],
        orthographic=gf_cam.projection == Gf.Camera.Orthographic,
        window=(win.GetMin()[0], win.GetMax()[0], win.GetMin()[1], win.GetMax()[1]),
        near=near,
        far=far,
        frustum=frustum,
        lens_radius=0.0 if gf_cam.projection == Gf.Camera.Orthographic else lens,
        focus_distance=gf_cam.focusDistance if gf_cam.focusDistance > 0 else 1.0,
    )


def framing_camera(stage, time) -> Gf.Camera:
    """The camera usdrecord renders a stage without one with
    (UsdAppUtilsFrameRecorder): Gf.Camera's default 50 mm lens, looking at
    the centre of the stage's bounds (default and render purposes) from the
    front (+Z for a Y-up stage, -Y for Z-up), backed off until the bounds'
    cross-section fits the horizontal field of view and then by half their
    depth. The clipping range encloses the bounds."""
    cache = UsdGeom.BBoxCache(time, [UsdGeom.Tokens.default_, UsdGeom.Tokens.render],
                              useExtentsHint=True)
    bbox = cache.ComputeWorldBound(stage.GetPseudoRoot())
    rng = bbox.ComputeAlignedRange()
    cam = Gf.Camera()
    if rng.IsEmpty():
        return cam
    centre, dim = bbox.ComputeCentroid(), rng.GetSize()
    z_up = UsdGeom.GetStageUpAxis(stage) == UsdGeom.Tokens.z
    corner = Gf.Vec2d(dim[0], dim[2] if z_up else dim[1]) / 2
    half_fov = math.radians(cam.GetFieldOfView(Gf.Camera.FOVHorizontal) / 2)
    distance = corner.GetLength() / math.tan(half_fov) + (dim[1] if z_up else dim[2]) / 2
    xf = Gf.Matrix4d(1.0)
    if z_up:
        xf.SetRotate(Gf.Rotation(Gf.Vec3d(1, 0, 0), 90))
        xf.SetTranslateOnly(centre + Gf.Vec3d(0, -distance, 0))
    else:
        xf.SetTranslate(centre + Gf.Vec3d(0, 0, distance))
    cam.transform = xf
    radius = dim.GetLength() / 2
    near = max(distance - radius, radius * 1e-3, 1e-6)
    cam.clippingRange = Gf.Range1f(near, distance + radius * 2)
    return cam
