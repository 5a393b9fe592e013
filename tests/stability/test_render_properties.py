"""Property tests on small whole renders (stage -> furrow.render): random
profiles, layouts, materials, views and lights, grazing ones included.

Every render: finite pixels in [0, the facets' physical bound] (kit.py
`facet_bound`), alpha in [0, 1]. Invariances that hold exactly for the
world-space scene, whatever the UV parametrisation: translating UV (st and
the paths by the same whole offset), rotating the UV layout by 90 degrees
together with the paths (the world surface does not change, nor may the
image), and mirroring the scene of a symmetric profile (the image mirrors).
"""
from __future__ import annotations

import math

import numpy as np
from hypothesis import HealthCheck, assume, given, settings, strategies as st

from furrow import patterns
from stability import kit
from stability.test_footprint_properties import profiles

RENDERS = settings(max_examples=kit.examples(12), deadline=None,
                   derandomize=kit.derandomize(), database=None,
                   suppress_health_check=[HealthCheck.too_slow,
                                          HealthCheck.function_scoped_fixture])

MATERIALS = st.fixed_dictionaries({
    "diffuseColor": st.tuples(*[st.floats(0.0, 1.0)] * 3),
    "roughness": st.sampled_from([0.0, 0.001, 0.05, 0.3, 1.0]),
    "metallic": st.sampled_from([0.0, 0.5, 1.0]),
}) | st.fixed_dictionaries({
    "diffuseColor": st.tuples(*[st.floats(0.0, 1.0)] * 3),
    "roughness": st.sampled_from([0.001, 0.2, 0.7]),
    "useSpecularWorkflow": st.just(1),
    "specularColor": st.tuples(*[st.floats(0.0, 1.0)] * 3),
})


@st.composite
def layouts(draw, width):
    kind = draw(st.sampled_from(["parallel", "angled", "tiles", "circles", "scratches"]))
    if kind == "parallel":
        n = draw(st.integers(1, 40))
        return kit.parallel_paths(n, 0.3, 0.7), "linear", "nonperiodic"
    if kind == "angled":
        a = math.radians(draw(st.floats(0.0, 180.0)))
        T, B = np.array([math.cos(a), math.sin(a)]), np.array([-math.sin(a), math.cos(a)])
        n = draw(st.integers(1, 20))
        return ([np.array([0.5 + B * o - 2 * T, 0.5 + B * o + 2 * T]) for o in
                 np.linspace(-0.2, 0.2, n)], "linear", "nonperiodic")
    if kind == "tiles":
        p = patterns.tiles(draw(st.integers(1, 6)), draw(st.integers(1, 6)))
    elif kind == "circles":
        p = patterns.circles(draw(st.integers(1, 6)), 0.05, 0.4)
    else:
        p = patterns.scratches(draw(st.integers(1, 30)), seed=draw(st.integers(0, 100)))
    return p.paths, p.type, p.wrap


@st.composite
def cases(draw):
    width = draw(st.sampled_from([0.005, 0.02, 0.06]))
    prof = draw(profiles(width=width))
    paths, curve, wrap = draw(layouts(width))
    assume(len(paths) > 0)  # tiles(1, 1) has no joint
    ntheta = st.one_of(st.floats(0.0, 89.9), st.sampled_from([0.0, 89.9, 89.99]))
    view = (draw(ntheta), draw(st.floats(0.0, 360.0)))
    light = (draw(st.one_of(st.floats(0.0, 95.0), st.sampled_from([89.9, 90.0, 90.1]))),
             draw(st.floats(0.0, 360.0)))
    facets = draw(st.lists(MATERIALS, max_size=2))
    fmi = (None if not facets else
           [draw(st.integers(-1, len(facets) - 1)) for _ in range(len(prof) - 1)])
    return kit.RenderCase(prof, paths, view=view, light=light, curve=curve, wrap=wrap,
                          base=draw(MATERIALS), facets=facets, facet_material_indices=fmi,
                          frame=draw(st.sampled_from([0.05, 0.6, 2.5])),
                          spp=draw(st.sampled_from([1, 1, 4])), res=(12, 12),
                          irradiance=draw(st.sampled_from([1.0, 3.0, 1e4])))


@RENDERS
@given(case=cases())
def test_random_renders_are_finite_and_bounded(tmp_path_factory, case):
    case.check(tmp_path_factory.mktemp("r"), "random")


@RENDERS
@given(prof=profiles(width=0.02), theta=st.floats(0.0, 85.0), phi=st.floats(0.0, 360.0),
       ltheta=st.floats(0.0, 89.0), lphi=st.floats(0.0, 360.0),
       off=st.sampled_from([(1.0, 0.0), (-3.0, 7.0), (1e4, 1e4), (-1e4, 3e4)]))
def test_uv_translation_leaves_the_image(tmp_path_factory, prof, theta, phi, ltheta, lphi, off):
    """Paths on a 1/1024 grid (float32-exact up to 1e4) moved with st."""
    tmp = tmp_path_factory.mktemp("t")
    paths = [np.array([(u, -0.1), (u, 1.1)]) for u in np.arange(410, 615, 25) / 1024]
    a, _ = kit.RenderCase(prof, paths, view=(theta, phi), light=(ltheta, lphi)).check(tmp, "a")
    o = np.array(off)
    b, _ = kit.RenderCase(prof, [p + o for p in paths], view=(theta, phi), light=(ltheta, lphi),
                          st_offset=off).check(tmp, "b")
    np.testing.assert_allclose(b, a, atol=2e-5)


def _rotated_case(prof, paths, **kw):
    """The same world surface with UV rotated by 90 degrees: st' = R st about
    (0.5, 0.5), paths' = R paths (exact on a binary grid)."""
    R = np.array([[0.0, -1.0], [1.0, 0.0]])
    c = np.array([0.5, 0.5])
    rpaths = [(p - c) @ R.T + c for p in paths]
    case = kit.RenderCase(prof, rpaths, **kw)
    return case, R


@RENDERS
@given(prof=profiles(width=0.02), theta=st.floats(0.0, 85.0), phi=st.floats(0.0, 360.0),
       ltheta=st.floats(0.0, 89.0), lphi=st.floats(0.0, 360.0))
def test_rotating_the_uv_layout_leaves_the_image(tmp_path_factory, prof, theta, phi, ltheta,
                                                 lphi):
    """Rotate st and the paths by 90 degrees in UV: the grooves stay where
    they are on the mesh, the camera and light stay, so must the image."""
    from pxr import Sdf, Usd, UsdGeom
    tmp = tmp_path_factory.mktemp("rot")
    paths = [np.array([(u, -0.1), (u, 1.1)]) for u in np.arange(410, 615, 25) / 1024]
    kw = dict(view=(theta, phi), light=(ltheta, lphi))
    a, _ = kit.RenderCase(prof, paths, **kw).check(tmp, "a")
    case, R = _rotated_case(prof, paths, **kw)
    path = kit.unique_path(tmp, "b")
    stage = case.stage(path)
    st_ = UsdGeom.PrimvarsAPI(stage.GetPrimAtPath("/World/Plane")).GetPrimvar("st")
    c = np.array([0.5, 0.5])
    st_.Set([tuple((np.array(t) - c) @ R.T + c) for t in st_.Get()])
    stage.Save()
    from furrow.render import RenderRequest, render
    b = render(RenderRequest(stage=str(path), outputs=[], resolution=case.res)).image
    kit.check_image(b, case.bound())
    np.testing.assert_allclose(b, a, atol=2e-5)


@RENDERS
@given(prof=profiles(width=0.02, symmetric=True), theta=st.floats(0.0, 85.0),
       phi=st.floats(0.0, 360.0), ltheta=st.floats(0.0, 89.0), lphi=st.floats(0.0, 360.0))
def test_mirroring_a_symmetric_profile_mirrors_the_image(tmp_path_factory, prof, theta, phi,
                                                         ltheta, lphi):
    """Grooves symmetric about u = 0.5 (world x = 0) with a symmetric profile:
    mirroring the camera and the light in x mirrors the image left-right."""
    tmp = tmp_path_factory.mktemp("mir")
    paths = [np.array([(u, -0.1), (u, 1.1)]) for u in 0.5 + np.arange(-4, 5) * 25 / 1024]
    # The camera's up is +Z, so a mirror in x is a mirror of the image columns
    # when the view is not vertical.
    theta = max(theta, 2.0)
    a, _ = kit.RenderCase(prof, paths, view=(theta, phi), light=(ltheta, lphi)).check(tmp, "a")
    b, _ = kit.RenderCase(prof, paths, view=(theta, 180.0 - phi),
                          light=(ltheta, 180.0 - lphi)).check(tmp, "b")
    np.testing.assert_allclose(b[:, ::-1], a, atol=2e-4)
