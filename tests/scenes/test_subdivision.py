"""Subdivision surfaces (issue 11) through Embree's subdivision geometry:
a Catmull-Clark cube's silhouette matches the limit surface within 0.5 px;
creases and corners sharpen it, bilinear renders the cage, loop is named
as rendered with Catmull-Clark."""
import numpy as np
import pytest
from pxr import UsdGeom, Vt

from furrow.render import RenderRequest, render
from stagekit import distant_light, new_stage, ortho_camera

RES = 120
PX = RES / 3.0
CUBE_POINTS = [(-0.5, -0.5, -0.5), (0.5, -0.5, -0.5), (-0.5, 0.5, -0.5), (0.5, 0.5, -0.5),
               (-0.5, -0.5, 0.5), (0.5, -0.5, 0.5), (-0.5, 0.5, 0.5), (0.5, 0.5, 0.5)]
CUBE_FACES = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]]


def catmull_clark(points, faces):
    """One Catmull-Clark step of a closed quad mesh (the textbook rules)."""
    pts = np.asarray(points, np.float64)
    faces = np.asarray(faces)
    face_pts = pts[faces].mean(axis=1)
    edges = {}
    for f, face in enumerate(faces):
        for k in range(4):
            e = tuple(sorted((face[k], face[(k + 1) % 4])))
            edges.setdefault(e, []).append(f)
    edge_list = list(edges)
    edge_index = {e: len(pts) + len(faces) + i for i, e in enumerate(edge_list)}
    edge_pts = np.array([(pts[a] + pts[b] + face_pts[edges[(a, b)]].sum(0)) / 4
                         for a, b in edge_list])
    n = len(pts)
    new_pts = np.zeros_like(pts)
    for v in range(n):
        vf = [f for f, face in enumerate(faces) if v in face]
        ve = [e for e in edge_list if v in e]
        valence = len(ve)
        F = face_pts[vf].mean(0)
        R = np.mean([(pts[a] + pts[b]) / 2 for a, b in ve], axis=0)
        new_pts[v] = (F + 2 * R + (valence - 3) * pts[v]) / valence
    out_faces = []
    for f, face in enumerate(faces):
        fp = n + f
        for k in range(4):
            a, b, c = face[k - 1], face[k], face[(k + 1) % 4]
            out_faces.append([b, edge_index[tuple(sorted((b, c)))], fp,
                              edge_index[tuple(sorted((a, b)))]])
    return np.concatenate([new_pts, face_pts, edge_pts]), out_faces


def _mesh(stage, path, points, faces, scheme):
    m = UsdGeom.Mesh.Define(stage, path)
    m.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(np.asarray(points, np.float32)))
    m.CreateFaceVertexCountsAttr([len(f) for f in faces])
    m.CreateFaceVertexIndicesAttr([int(i) for f in faces for i in f])
    m.CreateSubdivisionSchemeAttr(scheme)
    return m


def _render(tmp_path, name, build):
    stage = new_stage(tmp_path / name)
    ortho_camera(stage)
    distant_light(stage, elevation_deg=70.0)
    mesh = build(stage)
    # Turned so that the silhouette is not an axis-aligned square.
    UsdGeom.XformCommonAPI(mesh).SetRotate((30.0, 20.0, 10.0))
    UsdGeom.XformCommonAPI(mesh).SetScale((2.0, 2.0, 2.0))
    stage.Save()
    return render(RenderRequest(stage=str(tmp_path / name), outputs=[], resolution=(RES, RES),
                                spp=16))


def test_catmull_clark_cube_silhouette_matches_the_limit_surface(tmp_path):
    pts, faces = CUBE_POINTS, CUBE_FACES
    for _ in range(5):  # the refined cage is within 1/1000 of the cube's size of the limit
        pts, faces = catmull_clark(pts, faces)
    limit = _render(tmp_path, "ref.usda",
                    lambda s: _mesh(s, "/World/Cube", pts, faces, "none")).image[..., 3]
    out = _render(tmp_path, "cc.usda",
                  lambda s: _mesh(s, "/World/Cube", CUBE_POINTS, CUBE_FACES, "catmullClark"))
    alpha = out.image[..., 3]
    perimeter = ((limit > 0) & (limit < 1)).sum()  # pixels the outline crosses
    mean_offset = np.abs(alpha - limit).sum() / perimeter
    assert mean_offset < 0.5 and np.abs(alpha - limit).max() < 0.75
    cage = _render(tmp_path, "cage.usda",
                   lambda s: _mesh(s, "/World/Cube", CUBE_POINTS, CUBE_FACES, "none")).image
    assert alpha.sum() < 0.8 * cage[..., 3].sum()  # the limit surface, not the faceted cage


def test_infinitely_sharp_creases_and_corners_keep_the_cube(tmp_path):
    def creased(stage):
        m = _mesh(stage, "/World/Cube", CUBE_POINTS, CUBE_FACES, "catmullClark")
        chains = [[0, 1, 3, 2, 0], [4, 5, 7, 6, 4], [0, 4], [1, 5], [2, 6], [3, 7]]
        m.CreateCreaseIndicesAttr([i for c in chains for i in c])
        m.CreateCreaseLengthsAttr([len(c) for c in chains])
        m.CreateCreaseSharpnessesAttr([10.0] * len(chains))
        m.CreateCornerIndicesAttr(list(range(8)))
        m.CreateCornerSharpnessesAttr([10.0] * 8)
        return m
    sharp = _render(tmp_path, "sharp.usda", creased).image[..., 3]
    cage = _render(tmp_path, "cage.usda",
                   lambda s: _mesh(s, "/World/Cube", CUBE_POINTS, CUBE_FACES, "none")).image
    assert sharp.sum() == pytest.approx(cage[..., 3].sum(), rel=0.01)


def test_bilinear_is_the_cage_and_loop_is_named(tmp_path):
    cage = _render(tmp_path, "cage.usda",
                   lambda s: _mesh(s, "/World/Cube", CUBE_POINTS, CUBE_FACES, "none")).image
    bilinear = _render(tmp_path, "bl.usda",
                       lambda s: _mesh(s, "/World/Cube", CUBE_POINTS, CUBE_FACES, "bilinear"))
    assert np.abs(bilinear.image - cage).max() < 1e-6
    tris = [[0, 2, 3], [0, 3, 1], [4, 5, 7], [4, 7, 6], [0, 1, 5], [0, 5, 4], [2, 6, 7],
            [2, 7, 3], [0, 4, 6], [0, 6, 2], [1, 3, 7], [1, 7, 5]]
    loop = _render(tmp_path, "loop.usda", lambda s: _mesh(s, "/World/Tet", CUBE_POINTS, tris,
                                                          "loop"))
    assert loop.image[..., 3].sum() > 0
    assert any("loop" in i["what"] for i in loop.stats["ignored"])
