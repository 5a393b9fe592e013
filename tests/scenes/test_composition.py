"""Composition (issue 11): native instances and PointInstancers rendered
through Embree instancing with prototypes stored once, purpose, visibility
and time samples."""
import numpy as np
import pytest
from pxr import Gf, Usd, UsdGeom, Vt

from furrow.render import RenderRequest, render
from stagekit import bind, distant_light, new_stage, ortho_camera, preview_material

RES = 60          # the orthographic camera sees [-1.5, 1.5]^2: 20 pixels per unit
PX = RES / 3.0


def _render(path, frame=None):
    out = render(RenderRequest(stage=str(path), outputs=[], resolution=(RES, RES), frame=frame,
                               edge_spp=1))
    return out.image, out.stats


def covered(img, x, y) -> bool:
    """Whether the pixel at world (x, y) on the ground plane is covered."""
    col, row = int((x + 1.5) * PX), int((1.5 - y) * PX)
    return img[row, col, 3] > 0.5


def square(stage, path, half=0.1, cells=1):
    """A square of 2 cells^2 triangles in XY, centred on the origin."""
    n = cells + 1
    u, v = np.meshgrid(np.linspace(-half, half, n), np.linspace(-half, half, n), indexing="ij")
    pts = np.stack([u, v, np.zeros_like(u)], -1).reshape(-1, 3).astype(np.float32)
    i, j = np.meshgrid(np.arange(cells), np.arange(cells), indexing="ij")
    a = (i * n + j).ravel()
    mesh = UsdGeom.Mesh.Define(stage, path)
    mesh.CreateSubdivisionSchemeAttr(UsdGeom.Tokens.none)
    mesh.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(pts))
    mesh.CreateFaceVertexCountsAttr([4] * len(a))
    mesh.CreateFaceVertexIndicesAttr(Vt.IntArray.FromNumpy(
        np.stack([a, a + n, a + n + 1, a + 1], -1).ravel().astype(np.int32)))
    return mesh


def _scene(tmp_path, name="s.usda"):
    stage = new_stage(tmp_path / name)
    ortho_camera(stage)
    distant_light(stage, elevation_deg=90.0)
    return stage


def _instances(tmp_path, positions, cells=20, name="s.usda"):
    stage = _scene(tmp_path, name)
    stage.CreateClassPrim("/Protos")
    UsdGeom.Xform.Define(stage, "/Protos/Tile")
    square(stage, "/Protos/Tile/Geom", cells=cells)
    for k, (x, y) in enumerate(positions):
        prim = UsdGeom.Xform.Define(stage, f"/World/I{k}").GetPrim()
        prim.GetReferences().AddInternalReference("/Protos/Tile")
        prim.SetInstanceable(True)
        UsdGeom.XformCommonAPI(prim).SetTranslate((x, y, 0))
    return stage


def test_native_instances_share_one_prototype(tmp_path):
    few = [(-1, -1), (1, -1), (-1, 1), (1, 1)]
    stage = _instances(tmp_path, few)
    stage.Save()
    img, stats = _render(tmp_path / "s.usda")
    assert stats["instances"] == 4 and stats["prototypes"] == 1
    assert all(covered(img, x, y) for x, y in few) and not covered(img, 0, 0)
    many = [(-1.2 + 0.3 * (k % 9), -1.2 + 0.3 * (k // 9)) for k in range(81)]
    _instances(tmp_path, many, name="m.usda").Save()
    img_m, stats_m = _render(tmp_path / "m.usda")
    assert stats_m["instances"] == 81 and all(covered(img_m, x, y) for x, y in many)
    # The 800-triangle prototype is stored once: 77 more instances add their
    # transforms, not 77 copies of its ~40 KB of arrays.
    grown = stats_m["memory_bytes"]["meshes"] - stats["memory_bytes"]["meshes"]
    assert 0 < grown < 77 * 1024


def test_binding_above_an_instance_makes_its_own_prototype(tmp_path):
    stage = _instances(tmp_path, [(-1, 0), (1, 0)])
    red = preview_material(stage, "/World/Red", diffuseColor=(1, 0, 0))
    bind(stage.GetPrimAtPath("/World/I1"), red)
    stage.Save()
    img, stats = _render(tmp_path / "s.usda")
    assert stats["prototypes"] == 2
    left, right = img[int(1.5 * PX), int(0.5 * PX)], img[int(1.5 * PX), int(2.5 * PX)]
    assert right[0] > 2 * right[1] and left[0] == pytest.approx(left[1], rel=1e-3)


def _instancer(stage, path, proto_paths, **attrs):
    pi = UsdGeom.PointInstancer.Define(stage, path)
    pi.CreatePrototypesRel().SetTargets(proto_paths)
    for name, value in attrs.items():
        getattr(pi, f"Create{name}Attr")(value)
    return pi


def test_point_instancer_positions_orientations_scales_and_invisible_ids(tmp_path):
    stage = _scene(tmp_path)
    # A 0.4 x 0.1 bar: a quarter turn about Z makes it 0.1 x 0.4. Prototypes
    # under their instancer are drawn only through it (USD's convention).
    UsdGeom.PointInstancer.Define(stage, "/World/PI/Bars")
    bar = square(stage, "/World/PI/Bars/Protos/Bar")
    bar.GetPointsAttr().Set([(-0.2, -0.05, 0), (-0.2, 0.05, 0), (0.2, 0.05, 0), (0.2, -0.05, 0)])
    bar.GetFaceVertexIndicesAttr().Set([0, 1, 2, 3])
    bar.GetFaceVertexCountsAttr().Set([4])
    q = Gf.Quath(Gf.Rotation(Gf.Vec3d(0, 0, 1), 90).GetQuat())
    pi = _instancer(stage, "/World/PI/Bars", ["/World/PI/Bars/Protos/Bar"],
                    ProtoIndices=[0, 0, 0, 0],
                    Positions=[(-1, 0, 0), (1, 0, 0), (0, 1, 0), (0, -1, 0)],
                    Orientations=[Gf.Quath(1), q, Gf.Quath(1), Gf.Quath(1)],
                    Scales=[(1, 1, 1), (1, 1, 1), (2, 2, 2), (1, 1, 1)])
    pi.InvisId(3, Usd.TimeCode.Default())
    stage.Save()
    img, stats = _render(tmp_path / "s.usda")
    assert stats["instances"] == 3 and stats["prototypes"] == 1
    assert covered(img, -1.15, 0) and not covered(img, -1, 0.15)          # along X
    assert covered(img, 1, 0.15) and not covered(img, 1.15, 0)            # turned
    assert covered(img, 0.35, 1) and not covered(img, 0.45, 1)            # scaled 2x
    assert not covered(img, 0, -1)                                        # invisibleIds
    assert not covered(img, 0, 0)  # the prototype itself is not drawn in place


def test_nested_point_instancers_place_the_innermost_prototype(tmp_path):
    stage = _scene(tmp_path)
    pair = "/World/Pairs/Protos/Pair"
    UsdGeom.PointInstancer.Define(stage, "/World/Pairs")
    UsdGeom.Xform.Define(stage, pair)
    UsdGeom.PointInstancer.Define(stage, pair + "/Inner")
    square(stage, pair + "/Inner/Protos/Tile")
    _instancer(stage, pair + "/Inner", [pair + "/Inner/Protos/Tile"],
               ProtoIndices=[0, 0], Positions=[(-0.5, 0, 0), (0.5, 0, 0)])
    _instancer(stage, "/World/Pairs", [pair], ProtoIndices=[0, 0],
               Positions=[(0, -1, 0), (0, 1, 0)])
    stage.Save()
    img, stats = _render(tmp_path / "s.usda")
    assert stats["instances"] == 4 and stats["prototypes"] == 1
    assert all(covered(img, x, y) for x in (-0.5, 0.5) for y in (-1, 1))
    assert not covered(img, 0, 0) and not covered(img, 0.5, 0)


def test_purpose_visibility_and_time_samples(tmp_path):
    stage = _scene(tmp_path)
    square(stage, "/World/Render").CreatePurposeAttr(UsdGeom.Tokens.render)
    proxy = square(stage, "/World/Proxy")
    proxy.CreatePurposeAttr(UsdGeom.Tokens.proxy)
    UsdGeom.XformCommonAPI(proxy).SetTranslate((1, 0, 0))
    guide = UsdGeom.Xform.Define(stage, "/World/Guides")
    guide.CreatePurposeAttr(UsdGeom.Tokens.guide)
    UsdGeom.XformCommonAPI(square(stage, "/World/Guides/G")).SetTranslate((-1, 0, 0))
    hidden = UsdGeom.Xform.Define(stage, "/World/Hidden")
    hidden.CreateVisibilityAttr(UsdGeom.Tokens.invisible)
    UsdGeom.XformCommonAPI(square(stage, "/World/Hidden/H")).SetTranslate((0, 1, 0))
    moving = square(stage, "/World/Moving")
    op = moving.AddTranslateOp()
    op.Set(Gf.Vec3d(-1, -1, 0), 0)
    op.Set(Gf.Vec3d(1, -1, 0), 10)
    blink = square(stage, "/World/Blink")
    UsdGeom.XformCommonAPI(blink).SetTranslate((0, -0.5, 0))
    blink.CreateVisibilityAttr().Set(UsdGeom.Tokens.inherited, 0)
    blink.GetVisibilityAttr().Set(UsdGeom.Tokens.invisible, 10)
    stage.Save()
    img, _ = _render(tmp_path / "s.usda", frame=0)
    assert covered(img, 0, 0)                                   # render purpose
    assert not covered(img, 1, 0) and not covered(img, -1, 0)  # proxy, guide subtree
    assert not covered(img, 0, 1)                               # invisible parent
    assert covered(img, -1, -1) and not covered(img, 1, -1) and covered(img, 0, -0.5)
    img10, _ = _render(tmp_path / "s.usda", frame=10)
    assert covered(img10, 1, -1) and not covered(img10, -1, -1)
    assert not covered(img10, 0, -0.5)
    img5, _ = _render(tmp_path / "s.usda", frame=5)            # interpolated between samples
    assert covered(img5, 0, -1)
