"""furrow bench kernel: the per-footprint kernel's rate by grooves per footprint."""
import json
import subprocess
import sys

from furrow.bench_kernel import COUNT, kernel_bench


def test_kernel_bench_writes_a_table_and_json(tmp_path):
    out = tmp_path / "k.json"
    r = subprocess.run([sys.executable, "-m", "furrow.cli", "bench", "kernel", "--grooves", "1",
                        "10", "--threads", "2", "--seconds", "0.01", "--out", str(out)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    data = json.loads(out.read_text())
    assert data["threads"] == 2 and data["periodic_run"]["grooves"] == COUNT
    assert [row["grooves_per_footprint"] for row in data["rows"]] == [1, 10]
    for row in data["rows"]:
        assert row["footprints_per_second"] > 0 and row["footprints_with_grooves"] > 0
    assert "M fp/s" in r.stdout and len(r.stdout.splitlines()) == 4


def test_footprints_cover_the_requested_grooves_whatever_the_threads():
    """The found counts are deterministic, and a footprint G pitches wide
    meets G grooves (plus the one its enlarged box reaches at an edge)."""
    for row in kernel_bench((2, 100), threads=1, seconds=0.001)["rows"]:
        g = row["grooves_per_footprint"]
        assert g <= row["grooves_found_mean"] <= g + 1
    # 1e-9 s: the smallest batch (2000 footprints), the same for both runs.
    fixed = [kernel_bench((10,), threads=t, seconds=1e-9)["rows"][0] for t in (1, 2)]
    assert fixed[0]["footprints"] == fixed[1]["footprints"] == 2000
    assert fixed[0]["grooves_found_mean"] == fixed[1]["grooves_found_mean"]
    assert fixed[0]["footprints_with_grooves"] == fixed[1]["footprints_with_grooves"]


def test_copy_by_copy_finds_the_same_grooves():
    """--copy-by-copy times the reference path on the same footprints."""
    rows = [kernel_bench((100,), threads=1, seconds=1e-9, copy_by_copy=c)["rows"][0]
            for c in (False, True)]
    assert rows[0]["grooves_found_mean"] == rows[1]["grooves_found_mean"]
    assert rows[0]["footprints_with_grooves"] == rows[1]["footprints_with_grooves"]
