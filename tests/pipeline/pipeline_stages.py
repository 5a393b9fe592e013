"""Stages for the pipeline tests: a grooved plane seen from straight above
by an orthographic camera, so that depth, coverage and st are known in
closed form, with RenderSettings / RenderProducts / RenderVars; and an
animated variant (camera move, groove profile changing over time)."""
import numpy as np
from pxr import Gf, Sdf, UsdGeom, UsdRender

from furrow.authoring import apply_groove_surface, define_groove_set, define_profile
from stagekit import bind, distant_light, new_stage, ortho_camera, plane, preview_material

CAMERA_HEIGHT = 5.0   # ortho camera on +Z looking down at the plane z = 0
APERTURE = 30.0       # tenths of a unit: the image spans 3 x 3 world units
GROOVE_U = 0.5        # the groove runs along v at u = 0.5
HALF_WIDTH = 0.05     # UV units: the V profile spans u in [0.45, 0.55]


def v_profile(depth):
    return [(-HALF_WIDTH, 0.0), (0.0, -depth), (HALF_WIDTH, 0.0)]


def grooved_plane(path, depth=0.02):
    """The plane [-1, 1]^2 (st = [0, 1]^2, so 2 world units per UV unit)
    with one straight V groove, a light and the camera /World/Cam."""
    stage = new_stage(path)
    mesh = plane(stage, "/World/Plane")
    bind(mesh, preview_material(stage, "/World/Looks/Grey", diffuseColor=(0.5, 0.5, 0.5),
                                roughness=0.5))
    define_profile(stage, "/World/Grooves/V", v_profile(depth))
    define_groove_set(stage, "/World/Grooves/Set", [[(GROOVE_U, 0.0), (GROOVE_U, 1.0)]],
                      ["/World/Grooves/V"])
    apply_groove_surface(mesh, ["/World/Grooves/Set"])
    distant_light(stage, elevation_deg=60.0, intensity=2.0)
    ortho_camera(stage, "/World/Cam", height=CAMERA_HEIGHT, aperture=APERTURE)
    return stage


def add_render_settings(stage, path, products, camera="/World/Cam"):
    """products: [(prim name, productName, resolution, [(var prim name,
    sourceName, dataType, aov name or None)])]."""
    settings = UsdRender.Settings.Define(stage, path)
    settings.CreateCameraRel().SetTargets([camera])
    settings.CreateResolutionAttr(Gf.Vec2i(32, 32))
    targets = []
    for name, product_name, resolution, var_list in products:
        product = UsdRender.Product.Define(stage, f"{path}/{name}")
        product.CreateProductNameAttr(product_name)
        if resolution:
            product.CreateResolutionAttr(Gf.Vec2i(*resolution))
        var_targets = []
        for var_name, source, data_type, aov_name in var_list:
            var = UsdRender.Var.Define(stage, f"{path}/{name}/{var_name}")
            var.CreateSourceNameAttr(source)
            var.CreateDataTypeAttr(data_type)
            if aov_name is not None:
                var.GetPrim().CreateAttribute("driver:parameters:aov:name",
                                              Sdf.ValueTypeNames.String).Set(aov_name)
            var_targets.append(var.GetPath())
        product.CreateOrderedVarsRel().SetTargets(var_targets)
        targets.append(product.GetPath())
    settings.CreateProductsRel().SetTargets(targets)
    return settings


def pixel_u_ranges(width):
    """The u interval [u0, u1] of each pixel column of a `width`-wide image
    (window [-1.5, 1.5] world, u = (x + 1) / 2)."""
    edges = -1.5 + 3.0 * np.arange(width + 1) / width
    u = (edges + 1.0) / 2.0
    return u[:-1], u[1:]


def expected_groove_coverage(width):
    """Per column: the fraction of the pixel's u interval inside the groove
    (seen from straight above, the facets' projected areas)."""
    u0, u1 = pixel_u_ranges(width)
    overlap = np.clip(np.minimum(u1, GROOVE_U + HALF_WIDTH) -
                      np.maximum(u0, GROOVE_U - HALF_WIDTH), 0.0, None)
    return overlap / (u1 - u0)


def animated_stage(path, frames=24):
    """grooved_plane with a time-sampled camera (slides along x) and a
    profile whose depth and width grow over the frames; every animated
    attribute also has a default value (what `furrow validate` checks)."""
    stage = grooved_plane(path)
    stage.SetStartTimeCode(1)
    stage.SetEndTimeCode(frames)
    profile = stage.GetPrimAtPath("/World/Grooves/V").GetAttribute("points")
    translate = UsdGeom.XformCommonAPI(stage.GetPrimAtPath("/World/Cam"))
    for f in (1, frames):
        k = (f - 1) / (frames - 1)
        profile.Set([Gf.Vec2f(b * (1 + k), w * (1 + 4 * k)) for b, w in v_profile(0.02)], f)
        translate.SetTranslate(Gf.Vec3d(0.4 * k, 0.0, CAMERA_HEIGHT), f)
    return stage
