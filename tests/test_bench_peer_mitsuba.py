"""furrow bench accuracy --peer mitsuba: the export to Mitsuba 3 checked
against hand-computed values and furrow's own camera rays and BRDF; the
"not installed" line; and, when Mitsuba is importable, a small render on
which the two geometry renderers agree."""
import importlib.util
import math
import pathlib
import sys

import numpy as np
import pytest
from pxr import Gf, Usd, UsdLux

from furrow import _core
from furrow.bench import errors
from furrow.bench_peer_mitsuba import (RecordingScene, bsdf_parameters, gain_against_faster,
                                       passes, peer_scene, sensor_parameters)
from furrow.delegate import SceneDelegate
from furrow.errors import FurrowError
from furrow.stage_io import open_stage
from stagekit import bind, new_stage, perspective_camera, plane, preview_material

STAGES = pathlib.Path(__file__).resolve().parents[1] / "stages"
HAS_MITSUBA = importlib.util.find_spec("mitsuba") is not None


def _recorded(stage, res=(64, 36), method="geometry"):
    rec = RecordingScene()
    scene = SceneDelegate(stage, Usd.TimeCode.EarliestTime(), method=method).translate(
        None, res, core=rec)
    return rec, scene


@pytest.fixture(scope="module")
def fig14():
    return _recorded(open_stage(STAGES / "fig14.usda"))


def test_fig14_camera_by_hand(fig14):
    rec, scene = fig14
    to_world, fov = sensor_parameters(rec.camera, 64, 36)
    # focalLength 24 mm, horizontalAperture 36 mm: fov = 2 atan(18 / 24).
    assert fov == pytest.approx(math.degrees(2 * math.atan(18 / 24)), rel=1e-12)
    # Mitsuba's camera axes are USD's camera x and z negated: its columns
    # are the USD matrix's rows 0 and 2 negated, row 1, and the translation.
    c, s = 0.1305796161748045, 0.9914378265124046
    expect = [[-1, 0, 0, 0], [0, c, s, -1.05], [0, s, -c, 0.12], [0, 0, 0, 1]]
    np.testing.assert_allclose(to_world, expect, atol=1e-12)


def test_sensor_rays_are_furrows_camera_rays(fig14):
    """Mitsuba's perspective model (film position (x, y) in [0, 1]^2 from the
    top-left -> camera direction (-(2x - 1) t, -(2y - 1) t / aspect, 1),
    t = tan(fov / 2)) through the exported to_world gives the directions of
    furrow's own camera rays."""
    rec, scene = fig14
    w, h = 64, 36
    to_world, fov = sensor_parameters(rec.camera, w, h)
    t = math.tan(math.radians(fov) / 2)
    for sx, sy in [(0.5, 0.5), (0.0, 0.0), (1.0, 0.25), (0.3, 0.9), (0.77, 0.01)]:
        org, d, _, _ = scene.core.camera_ray(sx, sy)
        local = np.array([-(2 * sx - 1) * t, -(2 * sy - 1) * t * h / w, 1.0])
        world = to_world[:3, :3] @ local
        np.testing.assert_allclose(world / np.linalg.norm(world), np.array(d) /
                                   np.linalg.norm(d), atol=1e-9)
        np.testing.assert_allclose(to_world[:3, 3], org, atol=1e-12)


def test_fig14_lights_by_hand(fig14):
    rec, scene = fig14
    ps = peer_scene(rec, (64, 36), scene.light_paths)
    point, fill = ps.lights
    # SphereLight treatAsPoint, intensity 25000, exposure 0, white.
    assert point["type"] == "point" and point["position"] == [40.0, 0.5, 6.0]
    assert point["intensity"]["value"] == [25000.0] * 3 and point["lobes"] == (1.0, 1.0)
    # DistantLight rotateXYZ (20, 0, 200) turns +Z (towards the light) to
    # Rz(200) Rx(20) z = (sin20 sin200, -sin20 cos200, cos20); it emits along
    # the opposite; normalize = 1: the irradiance is intensity 0.15; specular 0.
    s20, c20 = math.sin(math.radians(20)), math.cos(math.radians(20))
    to_light = [s20 * math.sin(math.radians(200)), -s20 * math.cos(math.radians(200)), c20]
    np.testing.assert_allclose(fill["direction"], [-x for x in to_light], atol=1e-7)
    np.testing.assert_allclose(fill["irradiance"]["value"], [0.15] * 3, rtol=1e-6)
    assert fill["type"] == "directional" and fill["lobes"] == (1.0, 0.0)


def _lit_stage():
    stage = new_stage()
    mat = preview_material(stage, "/World/M", diffuseColor=(0.5, 0.4, 0.3), roughness=0.4)
    quad = plane(stage)
    quad.CreateSubdivisionSchemeAttr("none")  # triangles, not a Catmull-Clark cage
    bind(quad, mat)
    perspective_camera(stage, "/World/Cam", (0, -3, 2), (0, 0, 0))
    return stage


def test_light_units_exposure_and_colour():
    """L = intensity * 2^exposure * color (UsdLux, light_adapter.py), and
    inputs:diffuse / inputs:specular kept as the lobes' factors."""
    stage = _lit_stage()
    lamp = UsdLux.SphereLight.Define(stage, "/World/Lamp")
    lamp.CreateIntensityAttr(3.0)
    lamp.CreateExposureAttr(2.0)
    lamp.CreateColorAttr(Gf.Vec3f(1.0, 0.5, 0.25))
    lamp.CreateRadiusAttr(0.0)
    lamp.CreateDiffuseAttr(0.5)
    lamp.AddTranslateOp().Set(Gf.Vec3d(1, 2, 3))
    sun = UsdLux.DistantLight.Define(stage, "/World/Sun")
    sun.CreateIntensityAttr(2.0)
    sun.CreateExposureAttr(-1.0)
    sun.CreateAngleAttr(0.0)
    sun.CreateSpecularAttr(0.25)
    rec, scene = _recorded(stage, res=(16, 9))
    lights = {p: e for p, e in zip(scene.light_paths, peer_scene(rec, (16, 9),
                                                                 scene.light_paths).lights)}
    np.testing.assert_allclose(lights["/World/Lamp"]["intensity"]["value"], [12.0, 6.0, 3.0])
    assert lights["/World/Lamp"]["position"] == [1.0, 2.0, 3.0]
    assert lights["/World/Lamp"]["lobes"] == (0.5, 1.0)
    np.testing.assert_allclose(lights["/World/Sun"]["irradiance"]["value"], [1.0] * 3)
    np.testing.assert_allclose(lights["/World/Sun"]["direction"], [0, 0, -1], atol=1e-12)
    assert lights["/World/Sun"]["lobes"] == (1.0, 0.25)


def test_unexported_light_is_refused_naming_it():
    stage = _lit_stage()
    UsdLux.RectLight.Define(stage, "/World/Panel").CreateIntensityAttr(1.0)
    rec, scene = _recorded(stage, res=(16, 9))
    with pytest.raises(FurrowError) as e:
        peer_scene(rec, (16, 9), scene.light_paths)
    assert "/World/Panel" in str(e.value) and "rect" in str(e.value)


def test_material_constants_by_hand(fig14):
    rec, _ = fig14
    # fig14's Metal: diffuse (0.55, 0.5, 0.45), metallic 0.6, ior 1.5.
    p = bsdf_parameters(rec.materials[0])
    d = np.array([0.55, 0.5, 0.45])
    spec = 0.4 + 0.6 * d                 # white blended towards diffuse by metallic
    np.testing.assert_allclose(p["diffuse"], d / math.pi * 0.4, rtol=1e-6)
    np.testing.assert_allclose(p["f0"], 0.4 * spec * 0.04 + 0.6 * spec, rtol=1e-6)
    np.testing.assert_allclose(p["f90"], spec, rtol=1e-6)
    # vinyl: the specular workflow, f0 = specularColor, f90 = white.
    rec_v, _ = _recorded(open_stage(STAGES / "vinyl.usda"), method="grooves")
    v = bsdf_parameters(rec_v.materials[0])
    np.testing.assert_allclose(v["diffuse"], np.array([0.02, 0.02, 0.025]) / math.pi, rtol=1e-6)
    np.testing.assert_allclose(v["f0"], [0.35] * 3, rtol=1e-6)
    np.testing.assert_allclose(v["f90"], [1.0] * 3)


def test_meshes_grouped_by_material():
    """default.usda's tiled floor and brass plate: one Mitsuba mesh per
    (core mesh, material), holding that material's triangles once, at the
    same corners."""
    rec, scene = _recorded(open_stage(STAGES / "default.usda"))
    ps = peer_scene(rec, (64, 36), scene.light_paths)
    want = []
    for m in rec.meshes:
        idx = np.asarray(m["indices"]).reshape(-1, 3)
        mats = np.asarray(m.get("triangle_materials", ()))
        mats = mats if len(mats) else np.full(len(idx), m["material"])
        pts = np.asarray(m["points"], np.float64)
        want += [(int(k), np.sort(pts[idx[mats == k]].reshape(-1, 9), axis=0))
                 for k in np.unique(mats)]
    assert len(want) == len(ps.meshes) and len(ps.materials) >= 2
    for (mid, corners), (got_mid, pos, faces, nrm) in zip(want, ps.meshes):
        assert got_mid == mid and nrm is None
        np.testing.assert_array_equal(np.sort(pos[faces].reshape(-1, 9), axis=0), corners)


def test_passes_split_large_spp():
    assert passes(1024, 640 * 360) == [64] * 16
    assert passes(16, 640 * 360) == [16]
    assert passes(1, 4096 * 4096) == [1]
    assert passes(256, 64 * 36) == [256]


def test_gain_against_the_faster_renderer():
    g = gain_against_faster(0.5, {"a": (10.0, 40.0), "b": (4.0, 20.0)})
    assert g == {"renderer": "b", "seconds": 4.0, "reached": True, "time_gain": 8.0}
    # One that never reaches the target counts as its longest render (a bound).
    g = gain_against_faster(0.5, {"a": (10.0, 40.0), "b": (None, 6.0)})
    assert g["renderer"] == "b" and not g["reached"] and g["time_gain"] == 12.0


def test_not_installed_is_one_line(tmp_path, monkeypatch, capsys):
    import furrow.bench_peer_mitsuba as peer
    from furrow.cli import main
    monkeypatch.setitem(sys.modules, "mitsuba", None)  # import mitsuba fails
    monkeypatch.setattr(peer, "_MI", None)
    code = main(["bench", "accuracy", str(STAGES / "fig14.usda"), "--peer", "mitsuba",
                 "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert code == 1 and len(lines) == 1 and "pip install mitsuba==3.9.1" in lines[0], err
    assert "libllvm19" in lines[0] and "DRJIT_LIBLLVM_PATH" in lines[0]
    assert not (tmp_path / "o").exists()  # refused before any work


@pytest.mark.slow  # ~5 s: Mitsuba's start and JIT compilation
@pytest.mark.skipif(not HAS_MITSUBA, reason="mitsuba is not installed (optional)")
def test_bsdf_is_furrows_preview_surface(fig14):
    """The Mitsuba BSDF against furrow's evalPreviewSurface (the C++ one)
    over random directions, per lobe, both workflows, front and back."""
    from furrow.bench_peer_mitsuba import mitsuba_module
    mi = mitsuba_module()
    rng = np.random.default_rng(3)
    rec_v, _ = _recorded(open_stage(STAGES / "vinyl.usda"), method="grooves")
    for m in (fig14[0].materials[0], rec_v.materials[0]):
        core = _core.PreviewSurface()
        for f, v in m.items():
            setattr(core, f, v)
        params = bsdf_parameters(m)
        bsdf = mi.load_dict({"type": "furrow_preview_surface",
                             **{k: (v.tolist() if hasattr(v, "tolist") else v)
                                for k, v in params.items()}})
        e, light = rng.normal(size=(2, 64, 3))
        e[:, 2], light[:, 2] = abs(e[:, 2]), abs(light[:, 2])
        e /= np.linalg.norm(e, axis=1)[:, None]
        light /= np.linalg.norm(light, axis=1)[:, None]
        want = np.array([core.evaluate([0, 0, 1], a.tolist(), b.tolist())
                         for a, b in zip(e, light)])  # (64, lobe, rgb)
        for side in (1, -1):
            si = mi.SurfaceInteraction3f()
            si.wi = mi.Vector3f(*(mi.Float(c) for c in (e * [1, 1, side]).T))
            wo = mi.Vector3f(*(mi.Float(c) for c in (light * [1, 1, side]).T))
            for component in (0, 1):
                ctx = mi.BSDFContext()
                ctx.component = component
                got = np.array(bsdf.eval(ctx, si, wo))
                got = got.T if got.shape[0] == 3 else got
                np.testing.assert_allclose(got, want[:, component], rtol=2e-4, atol=1e-6)


@pytest.mark.slow  # ~5 s: Mitsuba's JIT compilation and 2 x 590k furrow samples
@pytest.mark.skipif(not HAS_MITSUBA, reason="mitsuba is not installed (optional)")
def test_the_two_geometry_renderers_agree(fig14):
    """fig14's triangles at 64x36: Mitsuba's render is as far from furrow's
    as a second furrow render with another seed (within their noise)."""
    from furrow.bench_peer_mitsuba import MitsubaPeer
    rec, scene = fig14
    w, h = scene.resolution
    ref, _ = _core.render(scene.core, w, h, spp=256, seed=1, threads=2, jitter=True)
    other, _ = _core.render(scene.core, w, h, spp=256, seed=2, threads=2, jitter=True)
    image, seconds = MitsubaPeer(peer_scene(rec, (w, h), scene.light_paths), 2).render(256)
    assert image.shape == (h, w, 4) and np.isfinite(image).all() and seconds > 0
    noise = errors(other, ref)[0]
    assert errors(image, ref)[0] <= 1.5 * noise
    assert abs(float(image[..., 3].mean()) - float(ref[..., 3].mean())) < 0.01  # coverage


def _bench_summary(mitsuba_errors):
    from furrow import bench
    runs = [bench.Run("grooves", "grooves", 1, render_seconds=0.1, rel_rmse=0.01, memory_bytes=10)]
    for spp, err in zip((1, 4, 16, 64), (0.2, 0.1, 0.05, 0.005)):
        runs.append(bench.Run("geometry", "geometry", spp, render_seconds=spp * 0.04,
                              rel_rmse=err, memory_bytes=1000))
    for spp, err in zip((1, 4, 16, 64), mitsuba_errors):
        runs.append(bench.Run("mitsuba", "mitsuba llvm_ad_rgb", spp, render_seconds=spp * 0.01,
                              rel_rmse=err))
    s = bench._summary(runs, "grooves", {})
    s["peer"] = bench._peer_summary(runs, s, 0.02)
    s.update(stage="x.usda", resolution=(8, 8), reference_spp=256, triangles=2,
             chordal_tolerance=1e-3, bench_seconds=1.0, geometry_build_seconds=0.0,
             geometry_peak_bytes=0, threads=2, geometry_load_seconds=0.0,
             grooves_load_seconds=0.0, reference_seconds=1.0)
    return runs, s


def test_bench_reports_the_gain_against_the_faster_renderer(tmp_path):
    from furrow import bench
    runs, s = _bench_summary((0.4, 0.1, 0.05, 0.006))
    p = s["peer"]
    assert p["agreement"]["agree"] and p["agreement"]["ratio"] == pytest.approx(1.2)
    # Both reach the 1% target between 16 and 64 spp (log-log); Mitsuba is
    # 4x faster per spp, so it is the faster renderer.
    assert p["faster"]["renderer"] == "mitsuba llvm_ad_rgb"
    assert p["faster"]["time_gain"] == pytest.approx(p["seconds"] / 0.1)
    assert p["throughput"] == {1: pytest.approx(4.0), 4: pytest.approx(4.0),
                               16: pytest.approx(4.0), 64: pytest.approx(4.0)}
    assert p["grooves_over_plain"] == pytest.approx(5.0)
    text = "\n".join(bench._summary_lines(s))
    assert "the two geometry renders agree" in text and "faster geometry renderer" in text
    bench._write_md(tmp_path / "a.md", runs, s)
    assert "| faster geometry renderer (mitsuba llvm_ad_rgb) |" in (tmp_path / "a.md").read_text()


def test_bench_refuses_a_gain_against_a_disagreeing_renderer():
    from furrow import bench
    _, s = _bench_summary((0.4, 0.1, 0.05, 0.02))  # 4x furrow's error at 64 spp
    assert not s["peer"]["agreement"]["agree"] and s["peer"]["faster"] is None
    text = "\n".join(bench._summary_lines(s))
    assert "DISAGREE" in text and "time gain against the faster" not in text


@pytest.mark.slow  # the whole benchmark at 32x18: ~40 s on the loaded 2-core machine
@pytest.mark.skipif(not HAS_MITSUBA, reason="mitsuba is not installed (optional)")
def test_bench_accuracy_with_the_peer(tmp_path, capsys):
    import csv

    from furrow.cli import main
    out = tmp_path / "bench"
    rc = main(["bench", "accuracy", str(STAGES / "fig14.usda"), "--out", str(out), "--res", "32",
               "18", "--reference-spp", "64", "--max-spp", "16", "--threads", "2", "--peer",
               "mitsuba"])
    text = capsys.readouterr().out
    assert rc == 0 and "mitsuba llvm_ad_rgb: at 16 spp" in text
    assert "throughput, furrow geometry s / Mitsuba s: 1 spp" in text
    rows = [r for r in csv.DictReader(open(out / "accuracy.csv")) if r["method"] == "mitsuba"]
    assert [int(r["spp"]) for r in rows] == [1, 4, 16]
    assert all(float(r["render_seconds"]) > 0 and float(r["rel_rmse"]) > 0 for r in rows)
