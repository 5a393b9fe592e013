"""The renderer's primary rays agree with pxr's own camera frustum
(Gf.Camera / Gf.Frustum) for perspective and orthographic cameras,
including aperture offsets, clipping and a transformed camera."""
import numpy as np
import pytest
from pxr import Gf, Usd, UsdGeom

from furrow import _core
from furrow.delegate.camera_adapter import conform_window, translate_camera
from stagekit import new_stage

CAMERAS = [
    dict(projection="perspective", focal=35.0, hap=36.0, vap=24.0, hoff=0.0, voff=0.0),
    dict(projection="perspective", focal=50.0, hap=20.955, vap=15.2908, hoff=2.0, voff=-1.5),
    dict(projection="orthographic", focal=50.0, hap=40.0, vap=30.0, hoff=0.0, voff=0.0),
    dict(projection="orthographic", focal=50.0, hap=40.0, vap=30.0, hoff=5.0, voff=3.0),
]


_STAGES = []  # keep in-memory stages alive while their prims are used


def _camera(spec):
    stage = new_stage()
    _STAGES.append(stage)
    cam = UsdGeom.Camera.Define(stage, "/Cam")
    cam.CreateProjectionAttr(spec["projection"])
    cam.CreateFocalLengthAttr(spec["focal"])
    cam.CreateHorizontalApertureAttr(spec["hap"])
    cam.CreateVerticalApertureAttr(spec["vap"])
    cam.CreateHorizontalApertureOffsetAttr(spec["hoff"])
    cam.CreateVerticalApertureOffsetAttr(spec["voff"])
    cam.CreateClippingRangeAttr(Gf.Vec2f(0.5, 500.0))
    api = UsdGeom.XformCommonAPI(cam)
    api.SetTranslate((1.0, -2.0, 3.0))
    api.SetRotate((20.0, -35.0, 10.0))
    return cam


def _core_scene(data):
    scene = _core.Scene()
    scene.set_camera(data.cam_to_world, data.orthographic, list(data.window), data.near, data.far)
    return scene


@pytest.mark.parametrize("spec", CAMERAS)
@pytest.mark.parametrize("res", [(64, 64), (96, 48), (40, 80)])
def test_rays_pass_through_projected_points(spec, res):
    cam = _camera(spec)
    data = translate_camera(cam, Usd.TimeCode.Default(), *res)
    scene = _core_scene(data)
    frustum = data.frustum
    view_proj = frustum.ComputeViewMatrix() * frustum.ComputeProjectionMatrix()
    inv = view_proj.GetInverse()
    rng = np.random.default_rng(7)
    for x, y, z in rng.uniform([-0.95, -0.95, -0.9], [0.95, 0.95, 0.9], size=(50, 3)):
        world = np.array(inv.Transform(Gf.Vec3d(x, y, z)))  # a point inside the frustum
        ndc = view_proj.Transform(Gf.Vec3d(*world))
        sx, sy = (ndc[0] + 1) / 2, (1 - ndc[1]) / 2
        org, d, tnear, tfar = scene.camera_ray(sx, sy)
        v = world - np.array(org)
        t = v @ np.array(d)
        miss = np.linalg.norm(v - t * np.array(d))
        assert miss <= 1e-9 * max(1.0, np.linalg.norm(v)), (spec, res, miss)
        assert tnear - 1e-9 <= t <= tfar + 1e-9


@pytest.mark.parametrize("spec", CAMERAS)
def test_clipping_range_is_depth_along_the_view_axis(spec):
    cam = _camera(spec)
    data = translate_camera(cam, Usd.TimeCode.Default(), 64, 64)
    scene = _core_scene(data)
    fwd = np.array(data.frustum.ComputeViewDirection())
    for sx, sy in [(0.5, 0.5), (0.0, 0.0), (1.0, 0.3)]:
        org, d, tnear, tfar = scene.camera_ray(sx, sy)
        eye = np.array(data.frustum.GetPosition())
        near_pt = np.array(org) + tnear * np.array(d)
        far_pt = np.array(org) + tfar * np.array(d)
        if not data.orthographic:
            assert np.allclose(org, eye)
        assert abs((near_pt - eye) @ fwd - 0.5) < 1e-6
        assert abs((far_pt - eye) @ fwd - 500.0) < 1e-4


def test_matching_aspect_keeps_the_aperture_window():
    cam = _camera(CAMERAS[1])
    gf = cam.GetCamera(Usd.TimeCode.Default())
    aspect = gf.horizontalAperture / gf.verticalAperture
    win = gf.frustum.GetWindow()
    out = conform_window(win, aspect)
    assert np.allclose([*out.GetMin(), *out.GetMax()], [*win.GetMin(), *win.GetMax()],
                       atol=1e-15)


@pytest.mark.parametrize("aspect", [0.5, 1.0, 2.5])
def test_conform_expands_about_the_centre(aspect):
    win = Gf.Range2d(Gf.Vec2d(-0.2, -0.1), Gf.Vec2d(0.6, 0.5))
    out = conform_window(win, aspect)
    size = out.GetSize()
    assert size[0] / size[1] == pytest.approx(aspect)
    assert np.allclose(np.add(out.GetMin(), out.GetMax()), np.add(win.GetMin(), win.GetMax()))
    assert size[0] >= win.GetSize()[0] - 1e-12 and size[1] >= win.GetSize()[1] - 1e-12


def test_camera_exposure_scales_the_image(tmp_path):
    """UsdGeomCamera exposure (issue 11): +1 stop doubles the radiance."""
    from furrow.render import RenderRequest, render
    from stagekit import distant_light, new_stage, ortho_camera, plane

    def lit(exposure):
        stage = new_stage(tmp_path / f"e{exposure}.usda")
        plane(stage)
        distant_light(stage)
        cam = ortho_camera(stage)
        if exposure:
            cam.CreateExposureAttr(exposure)
        stage.Save()
        return render(RenderRequest(stage=str(tmp_path / f"e{exposure}.usda"), outputs=[],
                                    resolution=(8, 8))).image
    base, brighter = lit(0), lit(1.0)
    assert np.allclose(brighter[..., :3], 2 * base[..., :3]) and base[4, 4, 0] > 0
    assert np.array_equal(brighter[..., 3], base[..., 3])


def test_depth_of_field_blurs_what_is_out_of_focus(tmp_path):
    """UsdGeomCamera fStop and focusDistance (issue 11): a thin lens. A square
    at the focus distance keeps sharp edges; the same square, scaled to the
    same image size at half the distance, is blurred: the lens is 50 / 100 =
    0.5 units across, which blurs the nearer plane over 0.5 (5 - 2.5) / 5 =
    0.25 units, about 7 of the 48 pixels."""
    from pxr import Gf
    from furrow.render import RenderRequest, render
    from stagekit import distant_light, new_stage, plane

    def edge_pixels(distance):
        stage = new_stage(tmp_path / f"d{distance}.usda")
        sq = plane(stage, size=0.25 * distance)
        UsdGeom.XformCommonAPI(sq).SetTranslate(Gf.Vec3d(0, 0, -distance))
        distant_light(stage, elevation_deg=90.0)
        cam = UsdGeom.Camera.Define(stage, "/World/Cam")
        cam.CreateFocalLengthAttr(500.0)  # 50 scene units (tenths)
        cam.CreateHorizontalApertureAttr(360.0)
        cam.CreateVerticalApertureAttr(360.0)
        cam.CreateFStopAttr(100.0)
        cam.CreateFocusDistanceAttr(5.0)
        cam.CreateClippingRangeAttr(Gf.Vec2f(0.1, 100))
        stage.Save()
        img = render(RenderRequest(stage=str(tmp_path / f"d{distance}.usda"), outputs=[],
                                   resolution=(48, 48), spp=64)).image
        a = img[..., 3]
        return int(((a > 0.02) & (a < 0.98)).sum())
    sharp, blurred = edge_pixels(5.0), edge_pixels(2.5)
    assert sharp < 0.5 * blurred
