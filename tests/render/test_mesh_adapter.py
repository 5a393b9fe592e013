"""Mesh translation: polygons of any size, primvar interpolations, transforms."""
import numpy as np
import pytest
from pxr import Sdf, Usd, UsdGeom, Vt

from furrow.delegate.mesh_adapter import translate_mesh
from stagekit import new_stage

# A quad and a pentagon sharing an edge.
POINTS = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (2, 0, 0), (2.5, 0.5, 0), (2, 1, 0)]
COUNTS = [4, 5]
INDICES = [0, 1, 2, 3, 1, 4, 5, 6, 2]


def _mesh(stage):
    m = UsdGeom.Mesh.Define(stage, "/M")
    m.CreatePointsAttr(POINTS)
    m.CreateFaceVertexCountsAttr(COUNTS)
    m.CreateFaceVertexIndicesAttr(INDICES)
    return m


def _translate(m, time=Usd.TimeCode.Default()):
    return translate_mesh(m, time, UsdGeom.XformCache(time))


def test_fan_triangulation_keeps_area_and_vertices():
    stage = new_stage()
    d = _translate(_mesh(stage))
    assert d.indices.shape == (2 + 3, 3)
    tri = d.points[d.indices]
    area = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    assert area.sum() == pytest.approx(1.0 + 1.0 + 0.25)  # quad + pentagon (1 + 0.25)
    assert set(d.indices.ravel()) == set(range(7))


@pytest.mark.parametrize("interp", ["constant", "uniform", "vertex", "varying", "faceVarying"])
def test_uv_interpolations_expand_to_corners(interp):
    stage = new_stage()
    m = _mesh(stage)
    n = {"constant": 1, "uniform": 2, "vertex": 7, "varying": 7, "faceVarying": 9}[interp]
    values = [(i * 0.1, i * 0.01) for i in range(n)]
    pv = UsdGeom.PrimvarsAPI(m).CreatePrimvar("st", Sdf.ValueTypeNames.TexCoord2fArray, interp)
    pv.Set(values)
    d = _translate(m)
    vals = np.array(values, np.float32)
    # Corner (t, c) must carry the value its interpolation assigns.
    fv = np.array([[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7], [4, 7, 8]])
    face = np.array([0, 0, 1, 1, 1])
    expect = {"constant": np.zeros_like(fv), "uniform": np.repeat(face[:, None], 3, 1),
              "vertex": np.array(INDICES)[fv], "varying": np.array(INDICES)[fv],
              "faceVarying": fv}[interp]
    assert np.allclose(d.uvs, vals[expect])


def test_indexed_primvar_is_flattened():
    stage = new_stage()
    m = _mesh(stage)
    pv = UsdGeom.PrimvarsAPI(m).CreatePrimvar("st", Sdf.ValueTypeNames.TexCoord2fArray,
                                              UsdGeom.Tokens.uniform)
    pv.Set([(0.5, 0.25), (0.75, 1.0)])
    pv.SetIndices(Vt.IntArray([1, 0]))
    d = _translate(m)
    assert np.allclose(d.uvs[0], [(0.75, 1.0)] * 3) and np.allclose(d.uvs[4], [(0.5, 0.25)] * 3)


def test_normals_follow_the_inverse_transpose_and_time():
    stage = new_stage()
    m = _mesh(stage)
    m.CreateNormalsAttr([(0, 0, 1)] * 7)
    m.SetNormalsInterpolation(UsdGeom.Tokens.vertex)
    op = m.AddScaleOp()
    op.Set((1.0, 1.0, 1.0), 1.0)
    op.Set((2.0, 1.0, 0.5), 2.0)
    d = _translate(m, Usd.TimeCode(2.0))
    assert np.allclose(d.points.max(axis=0), [5.0, 1.0, 0.0])
    n = d.normals.reshape(-1, 3)
    n = n / np.linalg.norm(n, axis=1, keepdims=True)
    assert np.allclose(n, [0, 0, 1])


def test_short_primvar_names_the_prim():
    stage = new_stage()
    m = _mesh(stage)
    pv = UsdGeom.PrimvarsAPI(m).CreatePrimvar("st", Sdf.ValueTypeNames.TexCoord2fArray,
                                              UsdGeom.Tokens.vertex)
    pv.Set([(0, 0)] * 3)
    from furrow.errors import FurrowError
    with pytest.raises(FurrowError, match="/M"):
        _translate(m)
