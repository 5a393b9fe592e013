"""Procedural groove arrays (GrooveSet groove:array:*) render as the same
grooves authored as explicit paths: figure 14's parallel grooves (section 4)
and figure 15's tiles, two arrays crossing (section 5), by the grooves and
the geometry methods. The explicit paths are the arrays' own copies
(GrooveArray.copies), so with a pitch and template exact in float32 the two
forms are the same grooves to the bit; otherwise the copies' float32
vertices differ from the renderer's float32 template plus a float64 offset
by a rounding, which is what the fig14 tolerance measures."""
import numpy as np
import pytest

from furrow import authoring, patterns
from furrow.examples import stages
from furrow.render import RenderRequest, render

RES = (96, 54)

# name -> (stage builder, its grooved mesh, groove set, profile, array pattern,
# groove:uvWrap)
CASES = {
    "fig14": (stages.fig14, "/World/Plane", "/World/Grooves/Parallel",
              "/World/Grooves/ParallelProfile", patterns.parallel(250, 90.0, array=True), "none"),
    "fig14_exact": (stages.fig14, "/World/Plane", "/World/Grooves/Parallel",
                    "/World/Grooves/ParallelProfile", patterns.parallel(256, 90.0, array=True),
                    "none"),
    # Section 6: figure 14 polished, the grooves inter-reflect.
    "fig17_exact": (stages.fig17, "/World/Plane", "/World/Grooves/Parallel",
                    "/World/Grooves/ParallelProfile", patterns.parallel(256, 90.0, array=True),
                    "none"),
    "tiles": (stages.fig15, "/World/Floor", "/World/Grooves/Tiles", "/World/Grooves/Joint",
              patterns.tiles(16, 16, array=True), "none"),
    # The copies found in the neighbouring UV tiles too.
    "tiles_repeat": (stages.fig15, "/World/Floor", "/World/Grooves/Tiles", "/World/Grooves/Joint",
                     patterns.tiles(16, 16, array=True), "repeat"),
}


def _stage(tmp_path, case, explicit):
    """The case's stage with its grooves replaced by the array pattern, or
    by the same grooves as explicit paths in one set."""
    builder, mesh, set_path, profile, pattern, uv_wrap = CASES[case]
    path = str(tmp_path / f"{case}-{'explicit' if explicit else 'array'}.usda")
    stage = builder(path)
    stage.RemovePrim(set_path)
    if explicit:
        sets = [(pattern.explicit().paths, None)]
    else:
        sets = [([template], array) for template, array in pattern.arrays]
    prims = [authoring.define_groove_set(stage, f"{set_path}{i}", paths, [profile], array=array)
             for i, (paths, array) in enumerate(sets)]
    authoring.apply_groove_surface(stage.GetPrimAtPath(mesh), prims, uv_wrap=uv_wrap)
    stage.Save()
    return path


def _render(path, method):
    out = render(RenderRequest(stage=path, outputs=[], resolution=RES, method=method, threads=2))
    return np.asarray(out.image, np.float64), out.stats


@pytest.fixture(scope="module")
def renders(tmp_path_factory):
    cache = {}

    def get(case, method, explicit):
        key = (case, method, explicit)
        if key not in cache:
            cache[key] = _render(_stage(tmp_path_factory.mktemp(case), case, explicit), method)
        return cache[key]
    return get


@pytest.mark.parametrize("case, method, atol", [
    ("fig14_exact", "grooves", 0.0), ("fig14_exact", "geometry", 0.0),
    ("tiles", "geometry", 0.0),
    # Crossings (section 5): the strips are the same but 4.1 lists the
    # grooves of a footprint in another order (grid cells against copy
    # index), so sums differ in the last bits: measured 6e-8 in 13 of 5184
    # pixels (2 float32 ulps).
    ("tiles", "grooves", 1e-7), ("tiles_repeat", "grooves", 1e-7),
    ("fig17_exact", "grooves", 0.0),
])
def test_exact_array_renders_as_its_explicit_paths(renders, case, method, atol):
    array, _ = renders(case, method, False)
    explicit, _ = renders(case, method, True)
    assert array.max() > 0.05  # the scene is lit
    np.testing.assert_allclose(array, explicit, rtol=0, atol=atol)


@pytest.mark.parametrize("method, tolerance", [("grooves", 1e-4), ("geometry", 1e-4)])
def test_fig14_array_renders_as_its_explicit_paths_to_rounding(renders, method, tolerance):
    """250 grooves 1/250 apart: the copies are rounded to float32 as
    explicit paths (~3e-8 UV on 0.003-wide grooves); measured 1.3e-5
    (grooves) and 2.9e-5 (geometry) of a peak of 1."""
    array, _ = renders("fig14", method, False)
    explicit, _ = renders("fig14", method, True)
    assert np.abs(array - explicit).max() <= tolerance * explicit.max()


def test_tiles_arrays_cross_in_section5(renders):
    _, stats = renders("tiles", "grooves", False)
    assert stats["counters"]["section5_footprints"] > 0


def test_fig14_array_stores_1000x_less_than_its_geometry(renders):
    """Issue 14, acceptance 3: the groove representation of the array
    (memory_bytes.grooves) against the triangles and BVH the geometry
    method adds to the plain plane; the explicit paths keep 47x (totals)."""
    grooves = renders("fig14", "grooves", False)[1]["memory_bytes"]
    explicit = renders("fig14", "grooves", True)[1]["memory_bytes"]
    geometry = renders("fig14", "geometry", False)[1]["memory_bytes"]
    plain = grooves["meshes"] + grooves["bvh"]
    added = geometry["meshes"] + geometry["bvh"] - plain
    assert added / grooves["grooves"] >= 1000, (grooves, geometry)
    assert sum(geometry.values()) / sum(explicit.values()) >= 47, (explicit, geometry)


def test_per_copy_scales_and_profiles_render_as_per_path_ones(tmp_path):
    """groove:array:scales multiply the template's scales and
    groove:array:profileIndices choose each copy's profile, as per-path
    scales and profileIndices do for the explicit copies."""
    count = 64
    template = np.array([(0.5 / count, 0.0), (0.5 / count, 1.0)])  # exact in float32
    copy_scales = 0.5 + (np.arange(count) % 5) / 4.0
    copy_profiles = np.arange(count) % 2
    array = authoring.GrooveArray(count, 1.0 / count, (1.0, 0.0), scales=copy_scales,
                                  profile_indices=copy_profiles)
    images = []
    for explicit in (False, True):
        path = str(tmp_path / f"scaled-{explicit}.usda")
        stage = stages.fig14(path)
        stage.RemovePrim("/World/Grooves/Parallel")
        v = authoring.define_profile(stage, "/World/Grooves/V", patterns.v_profile(0.004, 0.002))
        profiles = ["/World/Grooves/ParallelProfile", v.GetPath()]
        if explicit:
            prim = authoring.define_groove_set(
                stage, "/World/Grooves/Set", array.copies(template), profiles,
                profile_indices=copy_profiles, scales=list(copy_scales))
        else:
            prim = authoring.define_groove_set(stage, "/World/Grooves/Set", [template], profiles,
                                               array=array)
        authoring.apply_groove_surface(stage.GetPrimAtPath("/World/Plane"), [prim])
        stage.Save()
        images.append(_render(path, "grooves")[0])
    assert images[1].max() > 0.05
    np.testing.assert_array_equal(images[0], images[1])


@pytest.mark.parametrize("bad, message", [
    ({"array_counts": np.array([0], np.int32)}, "count must be >= 1"),
    ({"array_templates": np.array([1], np.int32)}, "template path index"),
    ({"array_pitches": np.array([0.0])}, "pitch must be finite and > 0"),
    ({"array_directions": np.array([(0.0, 0.0)])}, "direction must be finite and non-zero"),
    ({"copy_scales": np.ones(3)}, "one copy scale and one copy profile per copy"),
    ({"copy_profiles": np.array([0, 0, 0, 1], np.int32)}, "copy profile out of range"),
])
def test_the_core_refuses_bad_arrays(bad, message):
    """The core checks what the validators check (a stage that skipped
    validation, the Python API): ValueError naming the array input."""
    from furrow import _core
    arrays = dict(array_templates=np.zeros(1, np.int32), array_counts=np.array([4], np.int32),
                  array_directions=np.array([(1.0, 0.0)]), array_pitches=np.array([0.1]),
                  array_phases=np.zeros(1), copy_scales=np.ones(4),
                  copy_profiles=np.zeros(4, np.int32))
    arrays.update(bad)
    with pytest.raises(ValueError, match=message):
        _core.add_groove_surface(
            _core.Scene(), np.array([(-0.01, 0.0), (0.0, -0.01), (0.01, 0.0)]),
            np.array([3], np.int32), np.full(2, -1, np.int32), np.array([(0.0, 0.0), (0.0, 1.0)]),
            np.array([2], np.int32), np.zeros(1, np.int32), np.ones(2), np.zeros(1, np.int32),
            np.zeros(1, np.int32), **arrays)
