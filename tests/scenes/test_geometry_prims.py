"""UsdGeom Cube, Sphere, Cylinder, Cone, Capsule and Plane (issue 11):
their silhouettes seen from above match the analytic projected areas."""
import math

import pytest
from pxr import UsdGeom

from furrow.render import RenderRequest, render
from stagekit import distant_light, new_stage, ortho_camera

RES = 120
PX = RES / 3.0  # the orthographic camera sees [-1.5, 1.5]^2


def _define(stage, kind, **attrs):
    prim = getattr(UsdGeom, kind).Define(stage, "/World/Shape")
    for name, value in attrs.items():
        getattr(prim, f"Create{name}Attr")(value)
    return prim


# kind, attributes, projected area along -Z.
CASES = {
    "cube": ("Cube", {"Size": 0.8}, 0.64),
    "sphere": ("Sphere", {"Radius": 0.6}, math.pi * 0.36),
    "cylinder-x": ("Cylinder", {"Radius": 0.3, "Height": 1.2, "Axis": "X"}, 1.2 * 0.6),
    "cylinder-z": ("Cylinder", {"Radius": 0.5, "Height": 1.0, "Axis": "Z"}, math.pi * 0.25),
    "cone-y": ("Cone", {"Radius": 0.4, "Height": 1.0, "Axis": "Y"}, 0.4 * 1.0),
    "cone-z": ("Cone", {"Radius": 0.6, "Height": 1.0}, math.pi * 0.36),
    "capsule-x": ("Capsule", {"Radius": 0.25, "Height": 1.0, "Axis": "X"},
                  1.0 * 0.5 + math.pi * 0.0625),
    "plane": ("Plane", {"Width": 1.0, "Length": 0.5}, 0.5),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_gprim_silhouette_has_the_analytic_area(tmp_path, case):
    kind, attrs, area = CASES[case]
    stage = new_stage(tmp_path / "s.usda")
    ortho_camera(stage)
    distant_light(stage, elevation_deg=70.0)
    _define(stage, kind, **attrs)
    stage.Save()
    out = render(RenderRequest(stage=str(tmp_path / "s.usda"), outputs=[], resolution=(RES, RES)))
    img = out.image
    assert img[..., 3].sum() / PX ** 2 == pytest.approx(area, rel=0.01)
    assert img[RES // 2, RES // 2, 0] > 0.0 and not out.stats["ignored"]
