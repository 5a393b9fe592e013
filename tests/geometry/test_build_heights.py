"""furrow.geometry against an independent evaluation of the surface
(brute_height.py): vertical rays through the built triangles at random UV
points must find exactly one non-vertical triangle, at the height H(u, v)
of the rule (to float32 rounding) and with the material of the facet that
realises it. Points within 1e-6 UV of a jump are judged against H on
either side. The built mesh must also be watertight: every edge shared by
two triangles, except on the base mesh's boundary."""
import numpy as np
import pytest

from brute_height import surface_height
from furrow import patterns
from furrow.delegate.mesh_adapter import MeshData
from furrow.geometry import build_groove_geometry
from surfaces import grooves, plane_mesh, ray_heights, to_uvh

P = patterns


def _tiles_and_scratches():
    bounds = ((0.1, -0.2), (1.3, 0.7))
    tiles = P.tiles(5, 4, 0.3, bounds=bounds).paths
    return grooves(tiles + P.scratches(10, 2, bounds=bounds).paths,
                   [P.square_profile(0.04, 0.02), P.v_profile(0.03, 0.03)],
                   profile_index=[0] * len(tiles) + [1] * 10)


SKEWED = dict(origin=(1, 2, 3), du=(0.5, 0.3, 0.1), dv=(-0.2, 0.6, 0.4), uv0=(0.1, -0.2),
              uv_size=(1.2, 0.9), n=3)

CASES = {
    "v_parallel": (None, lambda: grooves(P.parallel(20).paths, [P.v_profile(0.05, 0.02)])),
    "u_parallel_30deg": (None, lambda: grooves(P.parallel(20, angle_deg=30).paths,
                                               [P.u_profile(0.04, 0.02)])),
    "square_parallel": (None, lambda: grooves(P.parallel(10, angle_deg=30).paths,
                                              [P.square_profile(0.05, 0.02)])),
    "ridge_parallel": (None, lambda: grooves(P.parallel(10, angle_deg=-20).paths,
                                             [P.ridge_profile(0.08, 0.02)])),
    "asymmetric_parallel": (None, lambda: grooves(P.parallel(10, angle_deg=70).paths,
                                                  [P.asymmetric_profile(0.08, 0.02, 0.2)])),
    "touching_v": (None, lambda: grooves(P.parallel(25).paths, [P.v_profile(0.04, 0.01)])),
    "overlapping_parallel": (None, lambda: grooves(
        [[(0, 0.50), (1, 0.50)], [(0, 0.52), (1, 0.52)], [(1, 0.55), (0, 0.55)]],
        [P.v_profile(0.06, 0.02), P.ridge_profile(0.05, 0.015)], profile_index=[0, 1, 0])),
    "tiles_v": (None, lambda: grooves(P.tiles(5, 5).paths, [P.v_profile(0.06, 0.03)])),
    "tiles_square": (None, lambda: grooves(P.tiles(5, 5).paths, [P.square_profile(0.06, 0.03)])),
    "bricks_ends": (None, lambda: grooves(P.tiles(4, 6, 0.5).paths,
                                          [P.square_profile(0.04, 0.02)])),
    "v_cut_ridges": (None, lambda: grooves(
        P.parallel(6, length=0.7).paths + P.parallel(6, angle_deg=35, length=0.6).paths,
        [P.v_profile(0.1, 0.03), P.ridge_profile(0.12, 0.02)], profile_index=[0] * 6 + [1] * 6)),
    "scratches_bends": (None, lambda: grooves(
        P.scratches(30, 3, bends=(0, 3), max_bend_deg=40).paths, [P.v_profile(0.03, 0.01)])),
    "mixed_profiles": (None, lambda: grooves(
        P.scratches(20, 5).paths + P.parallel(5, 80).paths,
        [P.square_profile(0.03, 0.01), P.ridge_profile(0.05, 0.015),
         P.asymmetric_profile(0.06, 0.02)],
        profile_index=[0, 1, 2] * 6 + [0, 1] + [2, 1, 0, 1, 2])),
    "varying_scales": (None, lambda: grooves(
        [[(0.1, 0.2), (0.9, 0.3)], [(0.2, 0.8), (0.7, 0.5)], [(0.5, 0.1), (0.5, 0.9)]],
        [P.u_profile(0.06, 0.02, 4)],
        scales=[np.array([0.3, 1.5]), np.array([1.0, 0.0]), np.array([2.0, 0.5])])),
    "closed_polylines": (None, lambda: grooves(P.circles(5, 0.1, 0.4, segments=7).paths,
                                               [P.square_profile(0.05, 0.02)], periodic=True)),
    "skewed_mesh": (SKEWED, _tiles_and_scratches),
    # over 32 strips: carved through the bucket index, whose row nodes over
    # several rows hold the cells that span them (the sides of slanted cells
    # move across columns from row to row) and short scratches end among them
    "indexed_crossings": (None, lambda: grooves(
        P.parallel(24).paths + P.parallel(16, angle_deg=55).paths + P.scratches(12, 7).paths,
        [P.v_profile(0.012, 0.006), P.square_profile(0.01, 0.004)],
        profile_index=[0] * 40 + [1] * 12)),
}


def _mesh(spec):
    return plane_mesh() if spec is None else plane_mesh(**spec)


def _samples(mesh, n, seed):
    uv = mesh.uvs.reshape(-1, 2).astype(float)
    lo, hi = uv.min(0), uv.max(0)
    return lo + np.random.default_rng(seed).random((n, 2)) * (hi - lo)


def _near_jump(g, pts, heights, tol, shifts=None, delta=1e-6):
    """Points whose height matches H somewhere within delta of them."""
    ok = np.zeros(len(pts), bool)
    for du in (-delta, 0, delta):
        for dv in (-delta, 0, delta):
            ok |= np.abs(surface_height(g, pts + (du, dv), shifts) - heights) <= tol
    return ok


def _check(mesh, g, n=4000, seed=1, shifts=None):
    geo = build_groove_geometry(mesh, g, 1e-3)
    uvh = to_uvh(mesh, geo)
    pts = _samples(mesh, n, seed)
    h_mesh, count, tri = ray_heights(uvh, pts)
    assert not np.isnan(h_mesh).any(), "holes in the surface"
    assert (count <= 1).all(), "overlapping triangles"
    h_ref, m_ref = surface_height(g, pts, shifts, with_materials=True)
    tol = 2e-6 * max(1.0, float(np.abs(mesh.uvs).max()))
    bad = ~(np.abs(h_mesh - h_ref) <= tol)
    if bad.any():
        ok = _near_jump(g, pts[bad], h_mesh[bad], tol, shifts)
        assert ok.all(), (f"{(~ok).sum()} points off the surface, e.g. uv {pts[bad][~ok][:3]} "
                          f"built {h_mesh[bad][~ok][:3]} rule {h_ref[bad][~ok][:3]}")
    # Materials where the facet is unambiguous (away from facet boundaries).
    away = np.ones(len(pts), bool)
    for du, dv in ((2e-4, 0), (-2e-4, 0), (0, 2e-4), (0, -2e-4)):
        _, m2 = surface_height(g, pts + (du, dv), shifts, with_materials=True)
        away &= m2 == m_ref
    assert away.mean() > 0.5
    got = geo.triangle_materials[tri]
    assert (got[away] == m_ref[away]).all(), "facet materials differ from the rule's"
    return geo, uvh


def _boundary_edges_inside(mesh, geo, uvh):
    tri = geo.indices.astype(np.int64)
    e = np.sort(np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]]), axis=1)
    uniq, cnt = np.unique(e, axis=0, return_counts=True)
    pos = np.zeros((len(geo.points), 3))
    pos[tri.ravel()] = uvh.reshape(-1, 3)
    uv = mesh.uvs.reshape(-1, 2)
    lo, hi = uv.min(0), uv.max(0)

    def on_boundary(p):
        return ((np.abs(p[:, :2] - lo) < 1e-6) | (np.abs(p[:, :2] - hi) < 1e-6)).any(axis=1)

    once = uniq[cnt == 1]
    inside = ~(on_boundary(pos[once[:, 0]]) & on_boundary(pos[once[:, 1]]))
    return int(inside.sum()), int((cnt > 2).sum())


@pytest.mark.parametrize("case", sorted(CASES))
def test_heights_match_the_rule(case):
    spec, make = CASES[case]
    mesh = _mesh(spec)
    geo, uvh = _check(mesh, make())
    open_edges, shared_more = _boundary_edges_inside(mesh, geo, uvh)
    assert open_edges == 0, f"{open_edges} edges with one triangle inside the mesh (cracks)"
    assert shared_more == 0, f"{shared_more} edges shared by more than two triangles"


def test_repeat_wraps_grooves_across_the_uv_border():
    g = grooves([[(0.7, 0.9), (1.3, 1.05)], [(0.95, -0.2), (0.95, 0.4)]],
                [P.v_profile(0.08, 0.03), P.square_profile(0.12, 0.02)], profile_index=[0, 1],
                repeat=True)
    shifts = [(du, dv) for du in (-1.0, 0.0, 1.0) for dv in (-1.0, 0.0, 1.0)]
    _check(plane_mesh(), g, shifts=shifts)


def test_fig14_like_triangle_count_stays_small():
    g = grooves(P.parallel(250).paths, [P.u_profile(0.003, 0.0012, 6)])
    geo = build_groove_geometry(plane_mesh(), g, 1e-3)
    assert geo.info["triangles"] <= 4000  # 250 grooves x 6 facets + ground, 2 per cell
    assert geo.info["wall_triangles"] == 0


def test_walls_take_the_vertical_facet_material_else_the_higher_side():
    # square profile: facets 0 and 2 are the walls (material 7), floor 1 (material 8)
    g = grooves([[(0.2, 0.5), (0.8, 0.5)]], [P.square_profile(0.1, 0.03)],
                facet_materials=[7, 8, 7], surface_material=3)
    geo = build_groove_geometry(plane_mesh(), g, 1e-3)
    uvh = to_uvh(plane_mesh(), geo)
    wall = np.ptp(uvh[:, :, 2], axis=1) > 1e-6
    e1, e2 = uvh[:, 1, :2] - uvh[:, 0, :2], uvh[:, 2, :2] - uvh[:, 0, :2]
    wall &= np.abs(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]) < 1e-12
    mid = uvh[wall].mean(axis=1)
    side = np.abs(np.abs(mid[:, 1] - 0.5) - 0.05) < 1e-6          # along the groove
    end = (np.abs(mid[:, 0] - 0.2) < 1e-6) | (np.abs(mid[:, 0] - 0.8) < 1e-6)
    assert side.any() and end.any()
    assert (geo.triangle_materials[wall][side] == 7).all()
    assert (geo.triangle_materials[wall][end] == 3).all()  # straight end: the ground's side


def test_shading_normals_follow_the_facets_when_the_mesh_has_normals():
    mesh = plane_mesh(origin=(0, 0, 1), du=(2, 0, 0), dv=(0, 1, 0.5))
    n = np.cross((2, 0, 0), (0, 1, 0.5))
    mesh.normals = np.tile(n / np.linalg.norm(n), (len(mesh.indices), 3, 1)).astype(np.float32)
    g = grooves(P.tiles(3, 3).paths, [P.asymmetric_profile(0.1, 0.04)])
    geo = build_groove_geometry(mesh, g, 1e-3)
    assert geo.normals.shape == (len(geo.indices), 3, 3)
    W = geo.points[geo.indices].astype(float)
    ng = np.cross(W[:, 1] - W[:, 0], W[:, 2] - W[:, 0])
    ng /= np.linalg.norm(ng, axis=1, keepdims=True)
    cos = np.abs(np.einsum("tj,tkj->tk", ng, geo.normals.astype(float)))
    assert cos.min() > 1 - 1e-5, "a flat mesh's corner normals are its facets' normals"


def _area(geo):
    W = geo.points[geo.indices].astype(float)
    return 0.5 * np.linalg.norm(np.cross(W[:, 1] - W[:, 0], W[:, 2] - W[:, 0]), axis=1).sum()


@pytest.mark.parametrize("profile, facets", [
    (P.v_profile(0.03, 0.02), lambda w, d: 2 * np.hypot(w / 2, d)),   # two slopes
    (P.square_profile(0.03, 0.02), lambda w, d: w + 2 * d),          # floor and two walls
])
def test_area_is_the_profile_length_times_the_groove_length(profile, facets):
    """20 parallel grooves across the unit plane, 0.05 apart: the built
    surface's area is the ground left between them plus each groove's
    profile length (width w, depth d) times its length 1, computed from the
    profile alone."""
    n, w, d = 20, 0.03, 0.02
    geo = build_groove_geometry(plane_mesh(), grooves(P.parallel(n).paths, [profile]), 1e-3)
    expected = 1.0 - n * w + n * facets(w, d)
    assert _area(geo) == pytest.approx(expected, rel=1e-6)


def test_builds_are_deterministic_and_report_their_cost():
    g = _tiles_and_scratches()
    a, b = (build_groove_geometry(plane_mesh(**SKEWED), g, 1e-3) for _ in range(2))
    for name in ("points", "indices", "triangle_materials"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert a.info["build_seconds"] > 0
    # the builder's own structures at their largest: at least the triangles it returns
    assert a.info["peak_bytes"] >= a.indices.nbytes + a.points.nbytes


def test_an_edge_of_three_triangles_builds_deterministically():
    """A non-manifold base mesh: two fins share the edge 0-1 of a ground
    triangle (same points and UVs there, UVs stacked over it), so the
    complex's edge map holds three cells on that edge (its spill list) and
    grooves crossing it split all three. The build is deterministic, every
    point finite, every index in range, and each fin keeps triangles on its
    own plane (its points are raised from it by at most the groove depth)."""
    pts = np.array([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0.5, -0.4, 0.8), (0.3, 0.6, -0.7)],
                   np.float32)
    tris = np.array([(0, 1, 2), (0, 1, 3), (0, 1, 4)], np.uint32)
    uvs = np.array([[(0, 0), (1, 0), (1, 1)], [(0, 0), (1, 0), (0.5, 0.5)],
                    [(0, 0), (1, 0), (0.3, 0.8)]], np.float32)
    g = grooves(P.parallel(7, angle_deg=80).paths + P.parallel(3, angle_deg=10).paths,
                [P.v_profile(0.05, 0.02), P.square_profile(0.04, 0.015)],
                profile_index=[0] * 7 + [1] * 3)
    mesh = MeshData(pts, tris, np.zeros((0,), np.float32), uvs)
    a, b = (build_groove_geometry(mesh, g, 1e-3) for _ in range(2))
    for name in ("points", "indices", "triangle_materials"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert np.isfinite(a.points).all() and a.indices.max() < len(a.points)
    # every output point lies within the deepest groove (depth 0.02 x the
    # triangle's UV-to-world scale) of one of the three base triangles' planes
    from furrow import _core
    scale = _core.uv_to_world_scales(pts, tris, uvs).max()
    P0 = pts[tris[:, 0]].astype(float)
    n = np.cross(pts[tris[:, 1]] - P0, pts[tris[:, 2]] - P0).astype(float)
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    dist = np.abs(np.einsum("tj,ptj->pt", n, a.points[:, None, :].astype(float) - P0[None]))
    assert dist.min(axis=1).max() <= 0.02 * scale * (1 + 1e-5)


@pytest.mark.slow
def test_a_200k_crossing_tiled_floor_builds_watertight():
    """448 x 448 tiles: 447 x 447 = 199,809 crossings of V joints, the floor
    of issue 14 (its <= 30 s and <= 200 bytes a triangle are benchmarks,
    not timed here): it builds, without walls, and closed."""
    g = grooves(P.tiles(448, 448).paths, [P.v_profile(0.001, 0.0005)])
    mesh = plane_mesh()
    geo = build_groove_geometry(mesh, g, 1e-3)
    assert geo.info["wall_triangles"] == 0
    assert geo.info["triangles"] > 8 * 199_809
    open_edges, shared_more = _boundary_edges_inside(mesh, geo, to_uvh(mesh, geo))
    assert open_edges == 0 and shared_more == 0
