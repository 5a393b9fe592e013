"""Coverage-edge antialiasing at --spp 1: a pixel whose centre ray meets
another mesh (or the background) than one of its 8 neighbours' is
re-sampled with --edge-spp strata, so silhouettes get fractional coverage
while the rest of the image keeps one footprint per pixel."""
import numpy as np
import pytest

from furrow import patterns
from furrow.authoring import apply_groove_surface
from furrow.render import RenderRequest, render
from stagekit import bind, distant_light, new_stage, ortho_camera, plane, preview_material

RES = 32
PIXEL = 3.0 / RES  # an orthographic aperture of 30 mm spans 3 scene units
# The plane's left and right edges a quarter of a pixel into pixels 7 and 24.
HALF = 0.75 + 0.25 * PIXEL


def _stage(tmp_path, split=False, grooved=False):
    stage = new_stage(tmp_path / "edge.usda")
    mat = preview_material(stage, "/World/Mat", diffuseColor=(0.5, 0.4, 0.3), roughness=0.5)
    if split:  # two meshes meeting at x = 0, a seam and no silhouette between them
        meshes = [plane(stage, "/World/A", size=HALF / 2, size_v=5.0),
                  plane(stage, "/World/B", size=HALF / 2, size_v=5.0)]
        from pxr import UsdGeom
        UsdGeom.XformCommonAPI(meshes[0]).SetTranslate((-HALF / 2, 0, 0))
        UsdGeom.XformCommonAPI(meshes[1]).SetTranslate((HALF / 2, 0, 0))
    else:
        meshes = [plane(stage, size=HALF, size_v=5.0)]
    for m in meshes:
        bind(m, mat)
    if grooved:
        [g] = patterns.author_pattern(stage, "/World/G/Set", patterns.parallel(12, angle_deg=90.0),
                                    patterns.v_profile(0.02, 0.01))
        apply_groove_surface(meshes[0], [g])
    ortho_camera(stage, aperture=30.0)
    distant_light(stage, elevation_deg=60.0, azimuth_deg=20.0)
    stage.Save()
    return str(tmp_path / "edge.usda")


def _render(tmp_path, stage, **kw):
    out = render(RenderRequest(stage=stage, outputs=[str(tmp_path / "o.exr")],
                               resolution=(RES, RES), **kw))
    return out.image, out.stats


@pytest.mark.parametrize("grooved", [False, True])
def test_silhouette_pixels_get_their_fractional_coverage(tmp_path, grooved):
    img, st = _render(tmp_path, _stage(tmp_path, grooved=grooved))
    want = np.zeros(RES)
    want[8:24] = 1.0
    want[[7, 24]] = 0.25  # 4 x 4 strata: one column of four inside the plane
    np.testing.assert_allclose(img[..., 3], np.broadcast_to(want, (RES, RES)), atol=1e-6)
    # Refined: the two pixels either side of each edge, in every row.
    assert st["counters"]["edge_pixels"] == 4 * RES
    assert st["edge_spp"] == 16
    # An edge pixel carries a quarter of its inside neighbour's radiance,
    # up to the shading's change over the pixel (no grooves at the edges).
    if not grooved:
        np.testing.assert_allclose(img[:, 7, :3], 0.25 * img[:, 8, :3], rtol=1e-3)


def test_edge_spp_1_is_one_footprint_per_pixel(tmp_path):
    img, st = _render(tmp_path, _stage(tmp_path), edge_spp=1)
    assert set(np.unique(img[..., 3])) <= {0.0, 1.0}
    assert st["counters"]["edge_pixels"] == 0
    assert st["counters"]["primary_rays"] == RES * RES


def test_no_refinement_where_one_mesh_fills_the_view_or_spp_is_above_1(tmp_path):
    stage = new_stage(tmp_path / "full.usda")
    bind(plane(stage, size=5.0), preview_material(stage, "/World/M", diffuseColor=(0.5, 0.5, 0.5)))
    ortho_camera(stage, aperture=30.0)
    distant_light(stage)
    stage.Save()
    _, st = _render(tmp_path, str(tmp_path / "full.usda"))
    assert st["counters"]["edge_pixels"] == 0
    assert st["counters"]["primary_rays"] == RES * RES
    _, st4 = _render(tmp_path, _stage(tmp_path), spp=4)
    assert st4["counters"]["edge_pixels"] == 0 and st4["edge_spp"] is None


def test_a_seam_between_meshes_is_refined_without_showing(tmp_path):
    """Two abutting meshes: the pixels along the seam are refined (another
    mesh), and since the surface is continuous they shade as the interior."""
    img, st = _render(tmp_path, _stage(tmp_path, split=True))
    assert st["counters"]["edge_pixels"] == 4 * RES + 2 * RES  # 2 silhouettes + the seam
    np.testing.assert_allclose(img[:, 15:17, 3], 1.0)
    np.testing.assert_allclose(img[:, 15:17, :3], img[:, 12:13, :3].repeat(2, 1), rtol=1e-4)


def test_edges_are_identical_for_any_thread_count(tmp_path):
    stage = _stage(tmp_path, grooved=True)
    a, _ = _render(tmp_path, stage, threads=1)
    b, _ = _render(tmp_path, stage, threads=2)
    np.testing.assert_array_equal(a, b)


def test_a_bad_edge_spp_is_refused(tmp_path):
    from furrow.errors import FurrowError
    with pytest.raises(FurrowError, match="edge-spp"):
        _render(tmp_path, _stage(tmp_path), edge_spp=0)
