"""furrow bench glossy: render time and image change for N glossy directions
(section 6.3) on one stage, in one run."""
import json
import pathlib
import subprocess
import sys

STAGE = pathlib.Path(__file__).resolve().parents[1] / "stages" / "fig14.usda"


def bench(*args):
    return subprocess.run([sys.executable, "-m", "furrow.cli", "bench", "glossy", *args],
                          capture_output=True, text=True)


def test_glossy_bench_reports_cost_and_change(tmp_path):
    out = tmp_path / "g.json"
    r = bench(str(STAGE), "--res", "24", "16", "--directions", "2", "--json", str(out))
    assert r.returncode == 0, r.stderr
    rows = json.loads(out.read_text())["rows"]
    assert [row["directions"] for row in rows] == [0, 2]
    assert not rows[0]["enabled"] and rows[0]["glossy_directions_sampled"] == 0
    assert rows[0]["mean_change"] == 0
    assert rows[1]["enabled"] and rows[1]["glossy_directions_sampled"] > 0
    assert rows[1]["mean_change"] > 0 and rows[1]["render_seconds"] > 0
    assert "N =   2" in r.stdout


def test_directions_out_of_range_are_refused():
    r = bench(str(STAGE), "--directions", "300")
    assert r.returncode == 1 and "--directions" in r.stderr and "Traceback" not in r.stderr
