"""Each facet is seen along its own view ray and lit from its own point in
the footprint (grooved_shading.cpp, FacetContribution::seenSum), not the
footprint centre's (the paper's 4.4): a lone V scratch crossing a grazing
view's elongated footprints off their centres glints where the geometry
method's triangles do. The case is stages/scratches.usda's worst scratch
(its grazing view's 10 worst pixels were this one): a Fine scratch (0.004
UV wide, 0.001 deep) on metallic steel (roughness 0.3: GGX alpha 0.09),
under a point light 1 away, seen from the bench's grazing camera (bench
reference, 10 degrees above the plate, 0.0074 rad per pixel), the pixels
around its glint. With the footprint centre's view ray and light point the
grooves method's 1 spp was 7.6% off per pixel (relative RMSE, against 1024
spp), bright on one side of the glint's peak and dark on the other; now
2.1%, most of it on the glint's edge pixels."""
import math

import numpy as np

from furrow import authoring
from furrow.bench import errors
from furrow.render import RenderRequest, render
from stagekit import bind, new_stage, perspective_camera, plane, preview_material, sphere_light

RES = (32, 16)
PIXEL_RAD = 36.0 / 35.0 / 128.0  # the bench's grazing camera at 128 pixels across


def _stage(path):
    stage = new_stage(path)
    m = plane(stage, size=1.0)  # 2 x 2, st [0, 1]^2
    bind(m, preview_material(stage, "/World/Steel", diffuseColor=(0.5, 0.5, 0.52),
                             metallic=0.7, roughness=0.3))
    e = math.radians(10.0)
    eye = (0.0, -1.25 * math.sqrt(2.0) * math.cos(e), 1.25 * math.sqrt(2.0) * math.sin(e))
    perspective_camera(stage, "/World/Cam", eye, (-0.41, -0.684, 0.0), focal=35.0,
                       aperture=35.0 * PIXEL_RAD * RES[0], aspect=RES[0] / RES[1])
    sphere_light(stage, "/World/Lamp", (-0.9, -0.4, 0.8), intensity=2.0)
    prof = authoring.define_profile(stage, "/World/Grooves/Fine",
                                    [(-0.002, 0.0), (0.0, -0.001), (0.002, 0.0)])
    gset = authoring.define_groove_set(
        stage, "/World/Grooves/Set",
        [np.array([(0.12428024, 0.19831368), (0.5333209, 0.09698258)])], [prof], type="linear")
    authoring.apply_groove_surface(m.GetPrim(), [gset])
    stage.Save()
    return str(path)


def test_scratch_glint_on_grazing_footprints_matches_the_triangles(tmp_path):
    path = _stage(tmp_path / "scratch.usda")
    base = RenderRequest(stage=path, outputs=[], resolution=RES, camera="/World/Cam")
    grooves = render(base).image
    assert np.all(np.isfinite(grooves))
    reference = render(RenderRequest(stage=path, outputs=[], resolution=RES, camera="/World/Cam",
                                     method="geometry", spp=1024, seed=1)).image
    glint = reference[..., 0] > 4.0 * np.median(reference[..., 0])
    assert glint.sum() >= 8  # the scratch's glint is in the view
    err = errors(grooves, reference)[0]
    assert err <= 0.03, f"grooves 1 spp vs geometry 1024 spp: {100 * err:.2f}%"
    # Deterministic whatever the thread count.
    for threads in (1, 2):
        again = render(RenderRequest(stage=path, outputs=[], resolution=RES, camera="/World/Cam",
                                     threads=threads)).image
        assert np.array_equal(again, grooves)
