"""Small stage builders (plain pxr): planes with UVs, UsdPreviewSurface
materials, cameras and UsdLux lights. Used by the example stages and the
tests; distances in scene units, angles in degrees."""
import math

from pxr import Gf, Sdf, Usd, UsdGeom, UsdLux, UsdShade


def plane(stage, path="/World/Plane", size=1.0, st=True, z=0.0, size_v=None):
    """A quad [-size, size] x [-size_v, size_v] at height z, st = [0, 1]^2."""
    m = UsdGeom.Mesh.Define(stage, path)
    s, t = size, size if size_v is None else size_v
    m.CreatePointsAttr([(-s, -t, z), (s, -t, z), (s, t, z), (-s, t, z)])
    m.CreateFaceVertexCountsAttr([4])
    m.CreateFaceVertexIndicesAttr([0, 1, 2, 3])
    if st:
        pv = UsdGeom.PrimvarsAPI(m).CreatePrimvar("st", Sdf.ValueTypeNames.TexCoord2fArray,
                                                  UsdGeom.Tokens.faceVarying)
        pv.Set([(0, 0), (1, 0), (1, 1), (0, 1)])
    return m


def preview_material(stage, path, **inputs):
    mat = UsdShade.Material.Define(stage, path)
    sh = UsdShade.Shader.Define(stage, path + "/Surface")
    sh.CreateIdAttr("UsdPreviewSurface")
    types = {"diffuseColor": Sdf.ValueTypeNames.Color3f,
             "specularColor": Sdf.ValueTypeNames.Color3f,
             "emissiveColor": Sdf.ValueTypeNames.Color3f,
             "useSpecularWorkflow": Sdf.ValueTypeNames.Int}
    for name, value in inputs.items():
        sh.CreateInput(name, types.get(name, Sdf.ValueTypeNames.Float)).Set(value)
    mat.CreateSurfaceOutput().ConnectToSource(sh.ConnectableAPI(), "surface")
    return mat


def bind(prim, mat):
    UsdShade.MaterialBindingAPI.Apply(prim.GetPrim()).Bind(mat)


def ortho_camera(stage, path="/World/Cam", height=5.0, aperture=30.0):
    cam = UsdGeom.Camera.Define(stage, path)
    cam.CreateProjectionAttr(UsdGeom.Tokens.orthographic)
    cam.CreateHorizontalApertureAttr(aperture)
    cam.CreateVerticalApertureAttr(aperture)
    UsdGeom.XformCommonAPI(cam).SetTranslate((0, 0, height))
    return cam


def distant_light(stage, path="/World/Sun", elevation_deg=60.0, azimuth_deg=0.0,
                  intensity=1.0, exposure=0.0, specular=0.0, normalize=True, angle=0.0):
    """A DistantLight whose direction towards the light has the given
    elevation above the XY plane; at azimuth 0 it lies towards -Y, and the
    azimuth turns it about +Z (90 = towards +X)."""
    light = UsdLux.DistantLight.Define(stage, path)
    light.CreateIntensityAttr(intensity)
    light.CreateExposureAttr(exposure)
    light.CreateAngleAttr(angle)
    light.CreateNormalizeAttr(normalize)
    light.CreateSpecularAttr(specular)
    # +Z (towards the light) tilted by (90 - elevation) about X, then azimuth about Z.
    UsdGeom.XformCommonAPI(light).SetRotate((90.0 - elevation_deg, 0.0, azimuth_deg),
                                            UsdGeom.XformCommonAPI.RotationOrderXYZ)
    return light


def to_light_of(light_prim):
    m = UsdGeom.Xformable(light_prim).ComputeLocalToWorldTransform(Usd.TimeCode.Default())
    return m.TransformDir(Gf.Vec3d(0, 0, 1)).GetNormalized()


def new_stage(path=None):
    stage = Usd.Stage.CreateNew(str(path)) if path else Usd.Stage.CreateInMemory()
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z)
    return stage


def perspective_camera(stage, path, eye, target, focal=35.0, aperture=36.0, aspect=16 / 9,
                       clip=(0.01, 1000.0)):
    """A perspective camera at `eye` looking at `target` (+Z up)."""
    cam = UsdGeom.Camera.Define(stage, path)
    cam.CreateFocalLengthAttr(focal)
    cam.CreateHorizontalApertureAttr(aperture)
    cam.CreateVerticalApertureAttr(aperture / aspect)
    cam.CreateClippingRangeAttr(Gf.Vec2f(*clip))
    look = Gf.Matrix4d().SetLookAt(Gf.Vec3d(*eye), Gf.Vec3d(*target), Gf.Vec3d(0, 0, 1))
    cam.AddTransformOp().Set(look.GetInverse())
    return cam


def sphere_light(stage, path, position, intensity, radius=0.0, specular=1.0):
    light = UsdLux.SphereLight.Define(stage, path)
    light.CreateIntensityAttr(intensity)
    light.CreateRadiusAttr(radius)
    light.CreateTreatAsPointAttr(radius == 0.0)
    light.CreateSpecularAttr(specular)
    UsdGeom.XformCommonAPI(light).SetTranslate(Gf.Vec3d(*position))
    return light
