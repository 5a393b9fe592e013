"""--method geometry against a dense 2-D reference (reference2d.py):
parallel straight grooves along u, an orthographic camera and a distant
light in the cross-section plane, so every image column is the same 1-D
signal. Each column must be within 2% relative RMSE at 256 spp."""
import math

import numpy as np
import pytest
from pxr import UsdGeom

from furrow import _core, patterns
from furrow.authoring import apply_groove_surface
from furrow.render import RenderRequest, render
from reference2d import render_rows, section_polyline
from stagekit import bind, distant_light, new_stage, plane, preview_material

SIZE = 3.0  # plane half-size: UV v in [0, 1] -> world y in [-3, 3]
COUNT = 20
CASES = {  # profile, camera tilt (deg from straight down), light elevation, azimuth
    "v": (patterns.v_profile(0.04, 0.015), 40.0, 35.0, 0.0),
    "square": (patterns.square_profile(0.03, 0.012), 30.0, 55.0, 180.0),
    "asymmetric": (patterns.asymmetric_profile(0.045, 0.02, 0.2), 50.0, 25.0, 180.0),
}


def _stage(tmp_path, profile, tilt, elevation, azimuth):
    stage = new_stage(tmp_path / "section.usda")
    mesh = plane(stage, size=SIZE)
    ground = preview_material(stage, "/World/Ground", diffuseColor=(0.6, 0.55, 0.5),
                              roughness=0.4)
    inner = preview_material(stage, "/World/Inner", diffuseColor=(0.2, 0.4, 0.7),
                             roughness=0.3, metallic=0.5)
    bind(mesh, ground)
    pat = patterns.parallel(COUNT, bounds=((-1.0, 0.0), (2.0, 1.0)))  # along +u, ends off-view
    nf = len(profile) - 1
    patterns.author_pattern(stage, "/World/Grooves/Lines", pat, profile,
                            materials=[inner.GetPrim()],
                            facet_material_indices=[0 if k % 2 else -1 for k in range(nf)])
    apply_groove_surface(mesh, ["/World/Grooves/Lines"])
    cam = UsdGeom.Camera.Define(stage, "/World/Cam")
    cam.CreateProjectionAttr(UsdGeom.Tokens.orthographic)
    cam.CreateHorizontalApertureAttr(1.0)   # 0.1 x 3 scene units: the 4 x 120 image's aspect
    cam.CreateVerticalApertureAttr(30.0)
    a = math.radians(tilt)
    api = UsdGeom.XformCommonAPI(cam)
    api.SetTranslate((0.0, -5.0 * math.sin(a), 5.0 * math.cos(a)))
    api.SetRotate((tilt, 0.0, 0.0), UsdGeom.XformCommonAPI.RotationOrderXYZ)
    distant_light(stage, elevation_deg=elevation, azimuth_deg=azimuth, intensity=2.0,
                  specular=1.0)
    stage.Save()
    return stage, pat, [ground, inner]


def _preview(mat):
    from furrow.delegate.material_adapter import preview_surface
    return preview_surface(mat)


@pytest.mark.parametrize("case", sorted(CASES))
def test_geometry_render_matches_2d_reference(tmp_path, case):
    profile, tilt, elevation, azimuth = CASES[case]
    stage, pat, mats = _stage(tmp_path, profile, tilt, elevation, azimuth)
    W, H = 4, 120  # about 7 rows per groove: few pixels hold an edge
    out = render(RenderRequest(stage=str(tmp_path / "section.usda"), outputs=[],
                               resolution=(W, H), spp=256, method="geometry"))
    img = out.image.astype(np.float64)
    assert out.stats["geometry"]["triangles"] > 0
    assert (img[..., 3] == 1).all(), "the plane fills the view"

    # The same camera's rays, from the core: the reference shares the camera model only.
    from furrow.delegate import SceneDelegate
    scene = SceneDelegate(stage).translate(None, (W, H))
    org0, d0, _, _ = scene.core.camera_ray(0.5, 0.0)
    org1, _, _, _ = scene.core.camera_ray(0.5, 1.0)
    org0, org1, d0 = (np.array(x)[1:] for x in (org0, org1, d0))  # (y, z)
    k = 2048
    fy = (np.arange(H)[:, None] + (np.arange(k)[None, :] + 0.5) / k) / H
    origins = org0 + fy[..., None] * (org1 - org0)

    from pxr import Gf, Usd
    light = stage.GetPrimAtPath("/World/Sun")
    to_light = UsdGeom.Xformable(light).ComputeLocalToWorldTransform(
        Usd.TimeCode.Default()).TransformDir(Gf.Vec3d(0, 0, 1)).GetNormalized()
    assert abs(to_light[0]) < 1e-9, "the light lies in the cross-section plane"
    centres = [float(p[0][1]) for p in pat.paths]
    poly, owner = section_polyline(centres, profile, 1.0, -0.5, 1.5, SIZE)
    facet_mat = [_preview(mats[0])] + [_preview(mats[1] if k % 2 else mats[0])
                                       for k in range(len(profile) - 1)]
    ref = render_rows(poly, owner, facet_mat, origins, d0, np.array(to_light)[1:], 2.0)

    norm = math.sqrt(float(np.mean(ref ** 2)))
    for c in range(W):
        rmse = math.sqrt(float(np.mean((img[:, c, :3] - ref) ** 2))) / norm
        assert rmse <= 0.02, f"column {c}: relative RMSE {rmse:.4f}"
