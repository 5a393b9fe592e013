"""UsdSkel skinned meshes are posed at the frame (issue 11): a bar bound to
a two-joint skeleton whose second joint turns a quarter turn at frame 10."""
from pxr import Gf, Sdf, UsdGeom, UsdSkel, Vt

from furrow.render import RenderRequest, render
from stagekit import distant_light, new_stage, ortho_camera

RES = 60
PX = RES / 3.0


def covered(img, x, y):
    return img[int((1.5 - y) * PX), int((x + 1.5) * PX), 3] > 0.5


def test_skinned_bar_bends_at_the_frame(tmp_path):
    stage = new_stage(tmp_path / "s.usda")
    ortho_camera(stage)
    distant_light(stage, elevation_deg=90.0)
    root = UsdSkel.Root.Define(stage, "/World/Rig")
    skel = UsdSkel.Skeleton.Define(stage, "/World/Rig/Skel")
    skel.CreateJointsAttr(["a", "a/b"])
    rest = [Gf.Matrix4d(1), Gf.Matrix4d(1).SetTranslate(Gf.Vec3d(0.5, 0, 0))]
    skel.CreateRestTransformsAttr(rest)
    skel.CreateBindTransformsAttr([rest[0], rest[1]])
    anim = UsdSkel.Animation.Define(stage, "/World/Rig/Skel/Anim")
    anim.CreateJointsAttr(["a", "a/b"])
    anim.CreateTranslationsAttr().Set(Vt.Vec3fArray([(0, 0, 0), (0.5, 0, 0)]))
    anim.CreateScalesAttr().Set(Vt.Vec3hArray([(1, 1, 1), (1, 1, 1)]))
    rot = anim.CreateRotationsAttr()
    rot.Set(Vt.QuatfArray([Gf.Quatf(1), Gf.Quatf(1)]), 0)
    turn = Gf.Quatf(Gf.Rotation(Gf.Vec3d(0, 0, 1), 90).GetQuat())
    rot.Set(Vt.QuatfArray([Gf.Quatf(1), turn]), 10)
    UsdSkel.BindingAPI.Apply(skel.GetPrim()).CreateAnimationSourceRel().SetTargets([anim.GetPath()])
    # A bar from x = 0 to 1 (0.1 wide): its outer half follows joint b.
    bar = UsdGeom.Mesh.Define(stage, "/World/Rig/Bar")
    bar.CreateSubdivisionSchemeAttr(UsdGeom.Tokens.none)
    bar.CreatePointsAttr([(0, -0.05, 0), (0.5, -0.05, 0), (1, -0.05, 0),
                          (1, 0.05, 0), (0.5, 0.05, 0), (0, 0.05, 0)])
    bar.CreateFaceVertexCountsAttr([4, 4])
    bar.CreateFaceVertexIndicesAttr([0, 1, 4, 5, 1, 2, 3, 4])
    binding = UsdSkel.BindingAPI.Apply(bar.GetPrim())
    binding.CreateSkeletonRel().SetTargets([skel.GetPath()])
    binding.CreateJointIndicesPrimvar(False, 1).Set([0, 1, 1, 1, 1, 0])
    binding.CreateJointWeightsPrimvar(False, 1).Set([1.0] * 6)
    binding.CreateGeomBindTransformAttr(Gf.Matrix4d(1))
    stage.SetStartTimeCode(0)
    stage.SetEndTimeCode(10)
    stage.Save()

    def frame(t):
        out = render(RenderRequest(stage=str(tmp_path / "s.usda"), outputs=[],
                                   resolution=(RES, RES), frame=t, edge_spp=1))
        return out.image
    rest_img, bent = frame(0), frame(10)
    assert covered(rest_img, 0.9, 0) and not covered(rest_img, 0.5, 0.4)
    # At frame 10 the outer vertices turned about (0.5, 0): x 1 -> y 0.5.
    assert covered(bent, 0.5, 0.4) and not covered(bent, 0.9, 0)
    assert covered(bent, 0.25, 0)  # the inner half stays
    # Baked in the render's session layer only: the file is untouched.
    on_disk = Sdf.Layer.OpenAsAnonymous(str(tmp_path / "s.usda"))
    assert not on_disk.GetAttributeAtPath("/World/Rig/Bar.points").HasInfo("timeSamples")
