"""Hard shadows cast on a grooved surface by other geometry are edges too
(renderer.cpp, centreKey): at spp 1 the footprint integrates the grooves'
own shadows, but the cast shadow is one shadow ray per pixel, which aliases
its edge. Pixels whose centre is reached by other delta lights than a
neighbour's are re-sampled with the edge strata, as coverage edges are."""
import dataclasses

import numpy as np
from pxr import Gf, UsdGeom

from furrow import authoring, patterns
from furrow.bench import errors
from furrow.render import RenderRequest, render
from stagekit import bind, distant_light, new_stage, ortho_camera, plane, preview_material

RES = (96, 96)


def _stage(path):
    """A grooved plane seen from above; a cube out of the view, above it,
    casts a shadow with an oblique edge across the image (no coverage edge
    is in view: every refined pixel is a shadow edge)."""
    stage = new_stage(path)
    m = plane(stage, size=1.0)
    bind(m, preview_material(stage, "/World/Mat", diffuseColor=(0.7, 0.7, 0.7), roughness=0.6))
    ortho_camera(stage, aperture=8.0, height=5.0)  # 0.8 x 0.8 of the plane
    cube = UsdGeom.Cube.Define(stage, "/World/Caster")
    cube.CreateSizeAttr(1.0)
    xf = UsdGeom.XformCommonAPI(cube)
    xf.SetTranslate(Gf.Vec3d(-1.6, 0.0, 0.8))
    xf.SetRotate(Gf.Vec3f(0.0, 0.0, 27.0))
    distant_light(stage, elevation_deg=50.0, azimuth_deg=-90.0, intensity=3.0)
    prof = authoring.define_profile(stage, "/World/Grooves/V", patterns.v_profile(0.01, 0.004))
    paths = [np.array([(x, -0.1), (x, 1.1)]) for x in np.linspace(0.3, 0.7, 9)]
    gset = authoring.define_groove_set(stage, "/World/Grooves/Set", paths, [prof])
    authoring.apply_groove_surface(m.GetPrim(), [gset])
    stage.Save()
    return str(path)


def test_cast_shadow_edges_are_refined_and_converge(tmp_path):
    path = _stage(tmp_path / "shadow.usda")
    base = RenderRequest(stage=path, outputs=[], resolution=RES)
    refined = render(base)
    single = render(dataclasses.replace(base, edge_spp=1))
    reference = render(dataclasses.replace(base, method="geometry", spp=1024)).image
    edges = refined.stats["counters"]["edge_pixels"]
    # The edge crosses the 96-pixel image: a band of about 2 x 96 pixels.
    assert 96 <= edges <= 6 * 96
    lit = refined.image[..., :3]
    assert np.all(np.isfinite(lit)) and lit.max() > 0.05 and lit.min() == 0.0  # lit and shadowed
    e_refined, e_single = errors(refined.image, reference)[0], errors(single.image, reference)[0]
    # Measured: 5.2% with edge_spp 1, 2.1% with 16 strata, 2.0% with 64; the
    # plane without the caster: 0.06%. What is left: the scene's shadow ray
    # leaves from the footprint's surface point, so the cast edge falls on
    # the grooves' facets d / tan(elevation) off (0.8 px for these grooves).
    assert e_refined < 0.6 * e_single
    assert e_refined <= 0.025


def test_plain_surfaces_and_the_geometry_method_keep_their_edges(tmp_path):
    """Only grooved footprints compare shadows: the geometry method's
    triangles (every groove wall casts a hard shadow there) refine coverage
    edges alone: as many pixels with the caster's shadow as without it."""
    path = _stage(tmp_path / "shadow.usda")
    with_shadow = render(RenderRequest(stage=path, outputs=[], resolution=RES, method="geometry"))
    from pxr import Usd
    stage = Usd.Stage.Open(path)
    stage.GetPrimAtPath("/World/Caster").SetActive(False)
    stage.Save()
    without = render(RenderRequest(stage=path, outputs=[], resolution=RES, method="geometry"))
    assert (with_shadow.stats["counters"]["edge_pixels"] ==
            without.stats["counters"]["edge_pixels"])


def test_buckets_stitch_to_the_whole_frame(tmp_path):
    """A bucket's apron finds its neighbours' shadow signatures by the same
    shadow rays as the shading: bands stitch to the whole frame exactly."""
    path = _stage(tmp_path / "shadow.usda")
    base = RenderRequest(stage=path, outputs=[], resolution=RES)
    whole = render(base).image
    bands = [render(dataclasses.replace(base, bucket=(b, 4))).stats["products"][0]["pixels"]
             for b in range(4)]
    assert np.array_equal(np.concatenate(bands, axis=0), whole)
