"""The example stages in stages/, authored with the furrow API.

    python -m furrow.examples.stages OUT_DIR     (make stages)

Every plane spans 2 x 2 scene units with st = [0, 1]^2, so one UV unit is
2 scene units (s = 2): a groove 0.004 UV wide is 0.008 units wide.
"""
import pathlib
import sys

import numpy as np
from pxr import Gf, Sdf, UsdGeom, UsdLux, UsdRender, UsdShade

from .. import authoring, patterns
from .scenekit import (bind, distant_light, new_stage, perspective_camera, plane,
                       preview_material, sphere_light)


def _render_settings(stage, camera, resolution, disabled=()):
    rs = UsdRender.Settings.Define(stage, "/Render/Settings")
    rs.CreateResolutionAttr(Gf.Vec2i(*resolution))
    rs.CreateCameraRel().SetTargets([camera.GetPath()])
    if disabled:
        rs.GetPrim().ApplyAPI("GrooveRenderSettingsAPI")
        rs.GetPrim().GetAttribute("groove:disabledEffects").Set(list(disabled))
    stage.SetMetadata("renderSettingsPrimPath", "/Render/Settings")
    return rs


def _shot(stage, eye, resolution, sun, target=(0, 0, 0), focal=35.0):
    """The camera at `eye`, a sun (elevation, azimuth, intensity, specular)
    and the render settings that select them."""
    cam = perspective_camera(stage, "/World/Camera", eye=eye, target=target, focal=focal)
    elevation, azimuth, intensity, specular = sun
    distant_light(stage, "/World/Sun", elevation_deg=elevation, azimuth_deg=azimuth,
                  intensity=intensity, specular=specular)
    _render_settings(stage, cam, resolution)


def _stage(path):
    stage = new_stage(path)
    UsdGeom.Xform.Define(stage, "/World")
    stage.SetDefaultPrim(stage.GetPrimAtPath("/World"))
    return stage


def fig14(path):
    """The paper's figure 14 set-up: a plane with 250 parallel grooves seen
    from near to far, lit by a light far to the right."""
    stage = _stage(path)
    floor = plane(stage, "/World/Plane", size=1.0)
    bind(floor, preview_material(stage, "/World/Looks/Metal", diffuseColor=(0.55, 0.5, 0.45),
                                 roughness=0.35, metallic=0.6))
    grooves = patterns.author_pattern(stage, "/World/Grooves/Parallel",
                                      patterns.parallel(250, angle_deg=90.0, array=True),
                                      patterns.u_profile(0.003, 0.0012, n=6))
    authoring.apply_groove_surface(floor.GetPrim(), grooves)
    cam = perspective_camera(stage, "/World/Camera", eye=(0.0, -1.05, 0.12),
                             target=(0.0, 1.0, -0.15), focal=24.0)
    sphere_light(stage, "/World/FarRightLight", position=(40.0, 0.5, 6.0), intensity=2.5e4)
    distant_light(stage, "/World/Fill", elevation_deg=70.0, azimuth_deg=200.0, intensity=0.15,
                  specular=0.0)
    _render_settings(stage, cam, (640, 360))
    return stage


def vinyl(path):
    """A vinyl record: concentric circles of two profiles, from far and near."""
    stage = _stage(path)
    disc = plane(stage, "/World/Record", size=1.0)
    bind(disc, preview_material(stage, "/World/Looks/Vinyl", diffuseColor=(0.02, 0.02, 0.025),
                                roughness=0.25, useSpecularWorkflow=1,
                                specularColor=(0.35, 0.35, 0.35)))
    rings = patterns.circles(80, 0.14, 0.48)
    v = authoring.define_profile(stage, "/World/Grooves/VProfile", patterns.v_profile(0.003, 0.0015))
    asym = authoring.define_profile(stage, "/World/Grooves/AsymProfile",
                                    patterns.asymmetric_profile(0.003, 0.0012))
    gset = authoring.define_groove_set(stage, "/World/Grooves/Rings", rings.paths, [v, asym],
                                       type=rings.type, wrap=rings.wrap,
                                       profile_indices=np.arange(len(rings.paths)) % 2)
    authoring.apply_groove_surface(disc.GetPrim(), [gset])
    far = perspective_camera(stage, "/World/FarCamera", eye=(0.0, -2.2, 2.6), target=(0, 0, 0),
                             focal=35.0)
    perspective_camera(stage, "/World/NearCamera", eye=(0.55, -0.25, 0.18),
                       target=(0.2, 0.3, 0.0), focal=35.0)
    distant_light(stage, "/World/Key", elevation_deg=35.0, azimuth_deg=60.0, intensity=3.0,
                  specular=1.0)
    sphere_light(stage, "/World/Lamp", position=(-1.5, -1.0, 2.0), intensity=20.0)
    _render_settings(stage, far, (512, 512))
    return stage


def curved(path):
    """Bezier grooves whose cross-section scale swells and shrinks (f(t))."""
    stage = _stage(path)
    slab = plane(stage, "/World/Slab", size=1.0)
    bind(slab, preview_material(stage, "/World/Looks/Stone", diffuseColor=(0.6, 0.58, 0.52),
                                roughness=0.6))
    paths, scales = [], []
    for k in range(6):
        v0 = 0.15 + 0.14 * k
        paths.append([(0.05, v0), (0.3, v0 + 0.12), (0.45, v0 - 0.12), (0.6, v0),
                      (0.75, v0 + 0.12), (0.9, v0 - 0.1), (0.95, v0)])
        scales.append([0.3, 0.8, 1.2, 1.5, 1.2, 0.8, 0.3])
    profile = authoring.define_profile(stage, "/World/Grooves/UProfile",
                                       patterns.u_profile(0.02, 0.008, n=8))
    gset = authoring.define_groove_set(stage, "/World/Grooves/Waves", paths, [profile],
                                       type="bezier", scales=scales)
    authoring.apply_groove_surface(slab.GetPrim(), [gset])
    _shot(stage, (0.0, -1.9, 1.7), (512, 384), sun=(40.0, 120.0, 3.0, 0.5))
    return stage


def facet_materials(path):
    """Bricks: tile grooves whose floor facets use a mortar material while
    the walls keep the brick surface's own material."""
    stage = _stage(path)
    wall = plane(stage, "/World/Wall", size=1.0)
    bind(wall, preview_material(stage, "/World/Looks/Brick", diffuseColor=(0.55, 0.2, 0.12),
                                roughness=0.8))
    mortar = preview_material(stage, "/World/Looks/Mortar", diffuseColor=(0.75, 0.73, 0.68),
                              roughness=0.9)
    bricks = patterns.tiles(8, 16, brick_offset=0.5)
    profile = authoring.define_profile(stage, "/World/Grooves/Joint",
                                       patterns.square_profile(0.012, 0.004),
                                       materials=[mortar.GetPath()],
                                       facet_material_indices=[-1, 0, -1])
    gset = authoring.define_groove_set(stage, "/World/Grooves/Bricks", bricks.paths, [profile])
    authoring.apply_groove_surface(wall.GetPrim(), [gset])
    _shot(stage, (0.9, -1.6, 0.9), (512, 384), sun=(25.0, 75.0, 3.0, 0.2))
    return stage


def default(path):
    """The Quick start scene: a tiled floor with mortar joints and a grooved
    metal plate, under a sun and a lamp."""
    stage = _stage(path)
    _jointed_floor(stage, ("Tile", (0.7, 0.68, 0.62), 0.3), ("Grout", (0.25, 0.24, 0.22), 0.9),
                   patterns.u_profile(0.02, 0.006, n=6), "Tiles", patterns.tiles(6, 6))

    plate = plane(stage, "/World/Plate", size=0.45)
    UsdGeom.XformCommonAPI(plate).SetRotate((70.0, 0.0, 0.0))
    UsdGeom.XformCommonAPI(plate).SetTranslate((0.2, 0.35, 0.45))
    bind(plate, preview_material(stage, "/World/Looks/Brass", diffuseColor=(0.8, 0.6, 0.25),
                                 roughness=0.3, metallic=1.0))
    pset = patterns.author_pattern(stage, "/World/Grooves/Brushed",
                                   patterns.parallel(60, angle_deg=0.0),
                                   patterns.v_profile(0.01, 0.004))
    authoring.apply_groove_surface(plate.GetPrim(), pset)
    _shot(stage, (0.2, -1.9, 1.1), (640, 400), sun=(35.0, 60.0, 2.5, 1.0), target=(0.1, 0.2, 0.2),
          focal=30.0)
    sphere_light(stage, "/World/Lamp", position=(-1.2, -0.8, 1.5), intensity=6.0)
    return stage


def _jointed_floor(stage, face, joint_look, profile, name, pattern):
    """The /World/Floor plane in the `face` look (name, diffuse, roughness)
    with `pattern`'s joints of `profile`, their facets in `joint_look`."""
    floor = plane(stage, "/World/Floor", size=1.0)
    look, color, roughness = face
    bind(floor, preview_material(stage, f"/World/Looks/{look}", diffuseColor=color,
                                 roughness=roughness))
    look, color, roughness = joint_look
    joint_mat = preview_material(stage, f"/World/Looks/{look}", diffuseColor=color,
                                 roughness=roughness)
    joint = authoring.define_profile(stage, "/World/Grooves/Joint", profile,
                                     materials=[joint_mat.GetPath()])
    gset = authoring.define_groove_set(stage, f"/World/Grooves/{name}", pattern.paths, [joint])
    authoring.apply_groove_surface(floor.GetPrim(), [gset])
    return floor


def fig15(path):
    """The paper's figure 15: a floor of square tiles (crossing joints, 0.01
    UV wide and 0.004 deep) from near to far, under a low sun."""
    stage = _stage(path)
    _jointed_floor(stage, ("Tile", (0.72, 0.7, 0.66), 0.35), ("Grout", (0.3, 0.28, 0.26), 0.9),
                   patterns.u_profile(0.01, 0.004, n=6), "Tiles", patterns.tiles(24, 24))
    _shot(stage, (0.15, -1.25, 0.22), (640, 360), sun=(28.0, 125.0, 2.5, 0.5),
          target=(0.0, 0.6, -0.1), focal=24.0)
    return stage


def fig16(path):
    """The paper's figure 16: bricks (running bond: T-junctions) with square
    joints under two point lights close to the wall."""
    stage = _stage(path)
    _jointed_floor(stage, ("Brick", (0.62, 0.32, 0.22), 0.6), ("Mortar", (0.55, 0.53, 0.5), 0.95),
                   patterns.square_profile(0.012, 0.005), "Bricks",
                   patterns.tiles(8, 16, brick_offset=0.5))
    cam = perspective_camera(stage, "/World/Camera", eye=(0.3, -1.3, 0.9),
                             target=(0.0, 0.1, 0.0), focal=30.0)
    sphere_light(stage, "/World/LampLeft", position=(-0.7, 0.2, 0.35), intensity=1.5)
    sphere_light(stage, "/World/LampRight", position=(0.6, -0.3, 0.25), intensity=1.0)
    _render_settings(stage, cam, (640, 400))
    return stage


# A glowing surface that takes no light samples: black diffuse and specular
# colour, smooth (what little Storm's F90 = 1 reflects at grazing angles is a
# mirror ray, not a sampled lobe), so that it is noise-free at 1 spp.
_GLOW = dict(diffuseColor=(0.0, 0.0, 0.0), useSpecularWorkflow=1, specularColor=(0.0, 0.0, 0.0),
             roughness=0.0)


def _dome(stage, intensity, diffuse=1.0):
    dome = UsdLux.DomeLight.Define(stage, "/World/Sky")
    dome.CreateIntensityAttr(intensity)
    dome.CreateDiffuseAttr(diffuse)
    return dome


def fig17(path):
    """The paper's figure 17: figure 14's plane and grooves, polished
    (metallic 1, roughness 0), so that the grooves inter-reflect (section
    6.1) and reflect a sky (a DomeLight) and the far light (section 6.2)."""
    stage = fig14(path)
    bind(stage.GetPrimAtPath("/World/Plane"),
         preview_material(stage, "/World/Looks/Polished", diffuseColor=(0.9, 0.82, 0.7),
                          roughness=0.0, metallic=1.0))
    _dome(stage, 0.6)
    return stage


def chrome(path):
    """A brushed chrome plate (fine parallel V grooves, a mirror metal)
    under a sky, reflecting a red ball and a blue box that stand on it.
    The ball and the box glow (_GLOW) and the sky lights only what mirrors
    show (inputs:diffuse 0), so that no pixel needs light samples: what the
    grooves reflect is what is measured."""
    stage = _stage(path)
    plate = plane(stage, "/World/Plate", size=1.0)
    bind(plate, preview_material(stage, "/World/Looks/Chrome", diffuseColor=(0.92, 0.93, 0.95),
                                 roughness=0.0, metallic=1.0))
    brushed = patterns.author_pattern(stage, "/World/Grooves/Brushed",
                                      patterns.parallel(400, angle_deg=0.0, length=1.2),
                                      patterns.v_profile(0.0015, 0.0006))
    authoring.apply_groove_surface(plate.GetPrim(), brushed)
    ball = UsdGeom.Sphere.Define(stage, "/World/Ball")
    ball.CreateRadiusAttr(0.25)
    UsdGeom.XformCommonAPI(ball).SetTranslate((-0.3, 0.3, 0.25))
    bind(ball, preview_material(stage, "/World/Looks/Red", emissiveColor=(0.7, 0.08, 0.05),
                                **_GLOW))
    box = UsdGeom.Cube.Define(stage, "/World/Box")
    box.CreateSizeAttr(0.35)
    UsdGeom.XformCommonAPI(box).SetTranslate((0.35, 0.45, 0.175))
    UsdGeom.XformCommonAPI(box).SetRotate((0.0, 0.0, 25.0))
    bind(box, preview_material(stage, "/World/Looks/Blue", emissiveColor=(0.08, 0.15, 0.6),
                               **_GLOW))
    _dome(stage, 1.0, diffuse=0.0)
    _shot(stage, (0.0, -1.7, 0.8), (640, 400), sun=(50.0, 130.0, 1.5, 1.0),
          target=(0.0, 0.2, 0.1), focal=32.0)
    return stage


def _slab_body(stage, path, half, thickness):
    """The bottom and four sides of a box whose top face is the grooved
    plane [-half, half]^2 at z = 0, wound so that their normals point out."""
    lo, hi = (-half, -half, -thickness), (half, half, 0.0)
    corners = [(x, y, z) for z in (lo[2], hi[2]) for y in (lo[1], hi[1]) for x in (lo[0], hi[0])]
    # corner index = x + 2 y + 4 z (0 = low, 1 = high); faces counter-clockwise from outside
    faces = [(0, 2, 3, 1), (0, 1, 5, 4), (1, 3, 7, 5), (3, 2, 6, 7), (2, 0, 4, 6)]
    body = UsdGeom.Mesh.Define(stage, path)
    body.CreateSubdivisionSchemeAttr(UsdGeom.Tokens.none)  # a box, not its limit surface
    body.CreatePointsAttr(corners)
    body.CreateFaceVertexCountsAttr([4] * len(faces))
    body.CreateFaceVertexIndicesAttr([i for f in faces for i in f])
    return body


def _backdrop(stage, path, half, z, waves):
    """A glowing square [-half, half]^2 at height z whose colour runs in
    `waves` smooth warm-cool waves across x: a grid mesh with per-vertex
    displayColor read by the emission (UsdPrimvarReader_float3), so that it
    has no hard edge to alias wherever refraction moves it."""
    n = 64 * waves + 1
    xs = np.linspace(-half, half, n)
    points = [(x, y, z) for y in (-half, half) for x in xs]
    faces = [(i, i + 1, n + i + 1, n + i) for i in range(n - 1)]
    mesh = UsdGeom.Mesh.Define(stage, path)
    mesh.CreateSubdivisionSchemeAttr(UsdGeom.Tokens.none)  # a polygon mesh: colours interpolate
    mesh.CreatePointsAttr(points)
    mesh.CreateFaceVertexCountsAttr([4] * len(faces))
    mesh.CreateFaceVertexIndicesAttr([i for f in faces for i in f])
    t = 0.5 - 0.5 * np.cos(np.linspace(0.0, 2.0 * np.pi * waves, n))
    warm, cool = np.array([0.9, 0.55, 0.2]), np.array([0.15, 0.3, 0.8])
    colors = [tuple(cool + (warm - cool) * f) for f in np.concatenate([t, t])]
    UsdGeom.PrimvarsAPI(mesh).CreatePrimvar("displayColor", Sdf.ValueTypeNames.Color3fArray,
                                            UsdGeom.Tokens.vertex).Set(colors)
    look = preview_material(stage, "/World/Looks/Backdrop", **_GLOW)
    surface = UsdShade.Shader(stage.GetPrimAtPath("/World/Looks/Backdrop/Surface"))
    reader = UsdShade.Shader.Define(stage, "/World/Looks/Backdrop/Color")
    reader.CreateIdAttr("UsdPrimvarReader_float3")
    reader.CreateInput("varname", Sdf.ValueTypeNames.Token).Set("displayColor")
    surface.CreateInput("emissiveColor", Sdf.ValueTypeNames.Color3f).ConnectToSource(
        reader.CreateOutput("result", Sdf.ValueTypeNames.Float3))
    bind(mesh, look)
    return mesh


def fig20(path):
    """The paper's figure 20 analogue: a slab of clear glass (opacity 0, ior
    1.5, roughness 0) engraved with concentric V grooves, over a glowing backdrop of smooth
    colour waves and under a sky that only mirrors show, so that what
    the glass reflects and refracts (section 6.1, Et) is all there is."""
    stage = _stage(path)
    glass = preview_material(stage, "/World/Looks/Glass", diffuseColor=(0.0, 0.0, 0.0),
                             roughness=0.0, metallic=0.0, ior=1.5, opacity=0.0)
    top = plane(stage, "/World/Slab/Top", size=0.6)
    bind(top, glass)
    bind(_slab_body(stage, "/World/Slab/Body", 0.6, 0.15), glass)
    rings = patterns.circles(40, 0.08, 0.45)
    engraving = authoring.define_profile(stage, "/World/Grooves/Engraving",
                                         patterns.v_profile(0.006, 0.004))
    gset = authoring.define_groove_set(stage, "/World/Grooves/Rings", rings.paths, [engraving],
                                       type=rings.type, wrap=rings.wrap)
    authoring.apply_groove_surface(top.GetPrim(), [gset])
    _backdrop(stage, "/World/Backdrop", half=1.6, z=-0.5, waves=3)
    _dome(stage, 0.8, diffuse=0.0)
    cam = perspective_camera(stage, "/World/Camera", eye=(0.0, -1.5, 1.3), target=(0, 0, -0.1),
                             focal=35.0)
    rs = _render_settings(stage, cam, (512, 384))
    # The paper's figure 20 follows 6 bounces; 4 see through the slab and
    # back (in, off the far side, out) and keep the cost of the chains
    # that glass splits at every face in bounds.
    rs.GetPrim().ApplyAPI("GrooveRenderSettingsAPI")
    rs.GetPrim().CreateAttribute("groove:maxDepth", Sdf.ValueTypeNames.Int).Set(4)
    return stage


def scratches(path):
    """A scratched steel plate: random polyline scratches (ends, bends,
    crossings, T-junctions) of two depths under a sun and a lamp."""
    stage = _stage(path)
    floor = plane(stage, "/World/Plate", size=1.0)
    bind(floor, preview_material(stage, "/World/Looks/Steel", diffuseColor=(0.5, 0.5, 0.52),
                                 roughness=0.3, metallic=0.7))
    deep = authoring.define_profile(stage, "/World/Grooves/Deep", patterns.v_profile(0.008, 0.004))
    fine = authoring.define_profile(stage, "/World/Grooves/Fine", patterns.v_profile(0.004, 0.001))
    marks = patterns.scratches(60, seed=7, length=(0.1, 0.5), bends=(0, 3), max_bend_deg=35.0,
                               bounds=((0.1, 0.1), (0.9, 0.9)))
    sset = authoring.define_groove_set(stage, "/World/Grooves/Scratches", marks.paths,
                                       [deep, fine],
                                       profile_indices=np.arange(len(marks.paths)) % 2)
    authoring.apply_groove_surface(floor.GetPrim(), [sset])
    _shot(stage, (0.1, -1.5, 1.0), (640, 400), sun=(40.0, 110.0, 2.5, 1.0),
          target=(0.0, 0.1, 0.0), focal=32.0)
    sphere_light(stage, "/World/Lamp", position=(-0.9, -0.4, 0.8), intensity=2.0)
    return stage


BUILDERS = {"default": default, "fig14": fig14, "vinyl": vinyl, "curved": curved,
            "facet_materials": facet_materials, "fig15": fig15, "fig16": fig16,
            "scratches": scratches, "fig17": fig17, "fig20": fig20,
            "chrome": chrome}


def build_all(out_dir) -> list:
    out = pathlib.Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for name, build in BUILDERS.items():
        target = out / f"{name}.usda"
        stage = build(str(target))
        authoring.save_layer(stage.GetRootLayer())
        written.append(target)
    return written


if __name__ == "__main__":
    for p in build_all(sys.argv[1] if len(sys.argv) > 1 else "stages"):
        print(p)
