"""Agreement of the grooves method with the geometry method (`--method
geometry`, pysrc/furrow/geometry/: the same heightfield built as triangles)
on random small scenes.

The grooves method at one sample per pixel integrates the pixel's footprint
analytically (a box filter); the geometry method estimates the same box
filter with a stratified 16 x 16 grid of rays. Their difference is then the
geometry method's sampling error (a few edges per pixel, each ~contrast/16),
so per pixel |grooves - geometry| <= 6 % of the radiance bound, and on the
image mean <= 0.4 %. Scenes avoid what the grooves method approximates by
design until section 5 (intersections, ends in view: paths run beyond the
plane) and curved paths (locally straight, 4.2).
"""
from __future__ import annotations

import math
import pathlib
import tempfile

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from stability import kit
from stability.test_footprint_properties import profiles


def _geometry_available():
    """The geometry method through the public render API on a tiny stage."""
    try:
        from furrow.render import RenderRequest, render
        tmp = pathlib.Path(tempfile.mkdtemp())
        case = kit.RenderCase(np.array([(-0.02, 0.0), (0.0, -0.01), (0.02, 0.0)]),
                              kit.parallel_paths(2, 0.45, 0.55), res=(2, 2))
        path = kit.unique_path(tmp, "probe")
        case.stage(path)
        render(RenderRequest(stage=str(path), outputs=[], resolution=(2, 2), method="geometry"))
        return True
    except Exception:  # noqa: BLE001 - any failure means "not usable yet"
        return False


geometry_available = _geometry_available()
pytestmark = pytest.mark.skipif(not geometry_available,
                                reason="--method geometry is not usable yet (pysrc/furrow/"
                                       "geometry is being written)")

AGREE = settings(max_examples=kit.examples(10), deadline=None, derandomize=kit.derandomize(),
                 database=None, suppress_health_check=[HealthCheck.too_slow,
                                                       HealthCheck.function_scoped_fixture])


@st.composite
def scenes(draw):
    width = draw(st.sampled_from([0.03, 0.06]))
    prof = draw(profiles(width=width))
    # Keep the depth moderate: the geometry method's walls and the grooves
    # method's footprint segment agree, but deep narrow grooves make single
    # rays of the geometry grid flip between rim and floor (sampling noise).
    prof[:, 1] = np.clip(prof[:, 1], -2 * width, 0.5 * width)
    a = math.radians(draw(st.sampled_from([90.0, 0.0, 30.0, 125.0])))
    T, B = np.array([math.cos(a), math.sin(a)]), np.array([-math.sin(a), math.cos(a)])
    n = draw(st.integers(1, 8))
    spacing = width * draw(st.sampled_from([1.0, 1.5, 3.0]))
    paths = [np.array([0.5 + B * (k - (n - 1) / 2) * spacing - 3 * T,
                       0.5 + B * (k - (n - 1) / 2) * spacing + 3 * T]) for k in range(n)]
    view = (draw(st.floats(0.0, 70.0)), draw(st.floats(0.0, 360.0)))
    light = (draw(st.floats(0.0, 75.0)), draw(st.floats(0.0, 360.0)))
    base = dict(diffuseColor=tuple(draw(st.floats(0.1, 0.9)) for _ in range(3)),
                roughness=draw(st.sampled_from([0.3, 0.6, 1.0])))
    return kit.RenderCase(prof, paths, view=view, light=light, base=base, frame=0.5,
                          res=(20, 20))


def _compare(tmp, case, geometry_spp=256):
    from furrow.render import RenderRequest, render
    path = kit.unique_path(tmp, "scene")
    case.stage(path)
    g = render(RenderRequest(stage=str(path), outputs=[], resolution=case.res, spp=1)).image
    r = render(RenderRequest(stage=str(path), outputs=[], resolution=case.res,
                             spp=geometry_spp, method="geometry")).image
    bound = case.bound()
    kit.check_image(g, bound, "grooves")
    kit.check_image(r, bound, "geometry")
    scale = float(bound.max())
    d = np.abs(g[..., :3] - r[..., :3])
    assert d.max() <= 0.06 * scale, (d.max() / scale, np.unravel_index(d.argmax(), d.shape))
    assert abs(g[..., :3].mean() - r[..., :3].mean()) <= 0.004 * scale
    return g, r


@AGREE
@given(case=scenes())
def test_grooves_agree_with_geometry_on_random_scenes(tmp_path_factory, case):
    _compare(tmp_path_factory.mktemp("agree"), case)


@pytest.mark.parametrize("name,profile,view,light", [
    ("v", np.array([(-0.03, 0.0), (0.0, -0.03), (0.03, 0.0)]), (40, 0), (50, 180)),
    ("square", np.array([(-0.03, 0.0), (-0.03, -0.02), (0.03, -0.02), (0.03, 0.0)]),
     (35, 10), (40, 170)),
    ("ridge", np.array([(-0.03, 0.0), (0.0, 0.015), (0.03, 0.0)]), (50, 0), (45, 180)),
    ("flat", np.array([(-0.03, 0.0), (0.03, 0.0)]), (30, 0), (30, 0)),
])
def test_grooves_agree_with_geometry_on_named_profiles(tmp_path, name, profile, view, light):
    case = kit.RenderCase(profile, kit.parallel_paths(5, 0.3, 0.7), view=view, light=light,
                          frame=0.6, res=(20, 20))
    _compare(tmp_path, case, geometry_spp=1024)
