"""furrow render --method geometry / --adaptive / --chordal-tolerance and
furrow bench accuracy, end to end on a small stage."""
import csv
import json

import numpy as np

from furrow import patterns
from furrow.authoring import apply_groove_surface
from furrow.cli import main
from stagekit import bind, distant_light, new_stage, ortho_camera, plane, preview_material


def _stage(tmp_path, curved=False):
    stage = new_stage(tmp_path / "g.usda")
    mesh = plane(stage, size=1.0)
    bind(mesh, preview_material(stage, "/World/M", diffuseColor=(0.6, 0.5, 0.4),
                                roughness=0.3))
    pat = patterns.circles(3, 0.15, 0.35) if curved else patterns.tiles(4, 4)
    patterns.author_pattern(stage, "/World/G/Set", pat, patterns.v_profile(0.03, 0.01))
    apply_groove_surface(mesh, ["/World/G/Set"])
    ortho_camera(stage, aperture=20.0)
    distant_light(stage, elevation_deg=40.0, azimuth_deg=30.0, specular=1.0)
    stage.Save()
    return str(tmp_path / "g.usda")


def test_render_geometry_reports_triangles_and_tolerance(tmp_path, capsys):
    stage = _stage(tmp_path, curved=True)
    stats = tmp_path / "s.json"
    rc = main(["render", stage, "--method", "geometry", "--chordal-tolerance", "5e-4",
               "--res", "24", "24", "--spp", "4", "--adaptive", "-o", str(tmp_path / "o.exr"),
               "--stats", str(stats)])
    assert rc == 0
    st = json.loads(stats.read_text())
    assert st["method"] == "geometry" and st["adaptive"] is True
    assert st["geometry"]["triangles"] > 0
    assert st["geometry"]["chordal_tolerance"] == 5e-4
    assert st["geometry"]["build_seconds"] > 0
    err = capsys.readouterr().err  # the summary line names the builder's cost
    assert f"geometry build {st['geometry']['build_seconds']:.3f} s" in err
    assert st["geometry"]["peak_bytes"] >= 12 * st["geometry"]["triangles"]
    assert st["memory_bytes"]["grooves"] == 0 and st["memory_bytes"]["meshes"] > 0
    coarse = tmp_path / "c.json"
    main(["render", stage, "--method", "geometry", "--chordal-tolerance", "5e-3", "--res", "8",
          "8", "-o", str(tmp_path / "c.exr"), "--stats", str(coarse)])
    assert json.loads(coarse.read_text())["geometry"]["triangles"] < st["geometry"]["triangles"]


def test_render_rejects_a_bad_chordal_tolerance(tmp_path, capsys):
    stage = _stage(tmp_path)
    rc = main(["render", stage, "--method", "geometry", "--chordal-tolerance", "0",
               "-o", str(tmp_path / "o.exr")])
    assert rc == 1
    assert "chordal" in capsys.readouterr().err


def test_bench_accuracy_writes_csv_table_and_plot(tmp_path, capsys):
    stage = _stage(tmp_path)
    out = tmp_path / "bench"
    rc = main(["bench", "accuracy", stage, "--out", str(out), "--res", "32", "24",
               "--reference-spp", "64", "--max-spp", "16", "--threads", "2"])
    assert rc == 0
    text = capsys.readouterr().out
    assert "reference = geometry method at 64 spp" in text
    assert "memory gain" in text
    assert "time gain" in text  # a value, or a lower bound when the sweep stops short
    rows = list(csv.DictReader(open(out / "accuracy.csv")))
    methods = {(r["label"], int(r["spp"])) for r in rows}
    assert {("geometry", 1), ("geometry", 16), ("geometry adaptive", 16)} <= methods
    assert any(r["method"] == "grooves" and r["effects"] == "off" for r in rows)
    assert all(float(r["rel_rmse"]) >= 0 for r in rows)
    assert all(float(r["build_seconds"]) > 0 for r in rows if r["method"] == "geometry")
    assert all(r["build_seconds"] == "" for r in rows if r["method"] == "grooves")
    md = (out / "accuracy.md").read_text()
    assert "| geometry adaptive |" in md and "accuracy.png" in md and "| build s |" in md
    png = (out / "accuracy.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
