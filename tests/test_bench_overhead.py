"""furrow bench overhead: grooved against plain render time in one run."""
import json
import pathlib
import subprocess
import sys

STAGE = pathlib.Path(__file__).resolve().parents[1] / "stages" / "fig14.usda"


def test_overhead_bench_reports_ratios(tmp_path):
    out = tmp_path / "o.json"
    r = subprocess.run([sys.executable, "-m", "furrow.cli", "bench", "overhead", str(STAGE),
                        "--res", "96", "64", "--repeats", "1", "--json", str(out)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    data = json.loads(out.read_text())
    assert data["overhead_ratio"] > 0 and data["render_seconds_plain"] > 0
    assert data["embree_primary_rays_per_second"] > 0
    assert data["kernel_footprints_per_second"] > 0
    assert "ratio" in r.stdout and "M footprints/s" in r.stdout


def test_stage_without_grooves_is_refused(tmp_path):
    plain = tmp_path / "plain.usda"
    plain.write_text('#usda 1.0\ndef Mesh "M" {}\n')
    r = subprocess.run([sys.executable, "-m", "furrow.cli", "bench", "overhead", str(plain)],
                       capture_output=True, text=True)
    assert r.returncode == 1 and "GrooveSurfaceAPI" in r.stderr and "Traceback" not in r.stderr
