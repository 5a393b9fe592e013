"""Acceptance 2 of the foundation: a diffuse plane under a normalised sharp
DistantLight gives diffuseColor/pi * (1 - F) * intensity * 2^exposure *
cos(theta_light), F = (1 - E.H)^5, in every pixel, with or without
GrooveSurfaceAPI (and no grooves)."""
import math

import numpy as np
import pytest

from furrow.render import RenderRequest, render
from stagekit import bind, distant_light, new_stage, ortho_camera, plane, preview_material, to_light_of

CASES = [  # elevation, azimuth, intensity, exposure, diffuse color
    (90.0, 0.0, 1.0, 0.0, (0.5, 0.5, 0.5)),
    (60.0, 30.0, 2.0, 1.0, (0.8, 0.2, 0.1)),
    (30.0, 200.0, 3.0, -1.5, (0.18, 0.5, 0.9)),
    (5.0, 90.0, 10.0, 0.5, (1.0, 1.0, 1.0)),
]


def expected_radiance(color, to_light, intensity, exposure):
    E = np.array([0.0, 0.0, 1.0])  # orthographic camera looking down -Z
    L = np.array(to_light)
    H = (E + L) / np.linalg.norm(E + L)
    F = (1 - E @ H) ** 5
    return np.array(color) / math.pi * (1 - F) * intensity * 2 ** exposure * L[2]


@pytest.mark.parametrize("grooved", [False, True])
@pytest.mark.parametrize("elev,azim,intensity,exposure,color", CASES)
def test_diffuse_plane_matches_formula(tmp_path, grooved, elev, azim, intensity, exposure, color):
    stage = new_stage(tmp_path / "plane.usda")
    mesh = plane(stage, size=2.0)
    mat = preview_material(stage, "/World/Mat", diffuseColor=color, useSpecularWorkflow=1,
                           specularColor=(0, 0, 0), roughness=0.4)
    bind(mesh, mat)
    ortho_camera(stage, aperture=20.0)
    light = distant_light(stage, elevation_deg=elev, azimuth_deg=azim, intensity=intensity,
                          exposure=exposure, specular=0.0)
    if grooved:
        mesh.GetPrim().ApplyAPI("GrooveSurfaceAPI")
    stage.Save()
    out = render(RenderRequest(stage=str(tmp_path / "plane.usda"),
                               outputs=[str(tmp_path / "o.exr")], resolution=(48, 32)))
    img = out.image
    covered = img[..., 3] > 0
    assert covered.all(), "the plane fills the orthographic view"
    want = expected_radiance(color, to_light_of(light.GetPrim()), intensity, exposure)
    rel = np.abs(img[..., :3] - want) / np.maximum(want, 1e-12)
    assert rel.max() <= 0.005, f"max relative error {rel.max():.2e}"
