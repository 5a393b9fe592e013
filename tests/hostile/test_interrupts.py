"""SIGINT and SIGTERM in the middle of a real render (issue 13): the child
exits 130 / 143 within 0.5 s of the signal, leaves no file (no output, no
temporary) and leaves earlier outputs as they were."""
import pathlib
import signal
import time

import pytest

from hostile import kit

VINYL = pathlib.Path(__file__).resolve().parents[2] / "stages" / "vinyl.usda"


@pytest.mark.parametrize("signum,rc", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_signal_stops_the_vinyl_render(tmp_path, signum, rc):
    (tmp_path / "v.png").write_bytes(b"previous")  # an earlier result of the same name
    before = kit.listing(tmp_path)
    proc = kit.start(["render", VINYL, "-o", tmp_path / "v.exr", "-o", tmp_path / "v.png",
                      "--stats", tmp_path / "v.json", "--res", "1280", "800", "--spp", "8"],
                     cwd=tmp_path)
    time.sleep(3.0)
    assert proc.poll() is None, "the render ended before the signal"
    sent = time.monotonic()
    proc.send_signal(signum)
    res = kit.finish(proc, timeout=60)
    latency = time.monotonic() - sent
    kit.check(res, rc, ["interrupted", signal.Signals(signum).name], out_dir=tmp_path,
              before=before)
    assert latency < 0.5, f"exit {latency:.3f} s after the signal"
