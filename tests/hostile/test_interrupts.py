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




def _blocked_opening_a_pipe(pid) -> bool:
    """Whether a thread of the process waits in open(2) of a named pipe for
    a writer (the kernel's wait channel `wait_for_partner`)."""
    for task in pathlib.Path(f"/proc/{pid}/task").glob("*"):
        try:
            if (task / "wchan").read_text() == "wait_for_partner":
                return True
        except OSError:  # the thread ended meanwhile
            continue
    return False


def test_signal_stops_the_stage_open(tmp_path):
    """A sublayer that is a named pipe nobody writes: USD's open blocks in
    one C++ call, which would hold a signal back for as long as it lasts
    (here forever). SIGINT still ends the command within 0.5 s, since the
    open runs in a worker thread (interrupts.run_abandoning). The signal is
    sent once a thread of the child is seen blocked opening the pipe."""
    import os
    os.mkfifo(tmp_path / "pipe.usda")
    kit.base_stage(tmp_path / "scene.usda")
    stage = tmp_path / "on_pipe.usda"
    stage.write_text("#usda 1.0\n(\n    subLayers = [@pipe.usda@, @scene.usda@]\n)\n")
    out = tmp_path / "out"
    out.mkdir()
    proc = kit.start(["render", stage, "-o", out / "o.exr"], cwd=out)
    deadline = time.monotonic() + 120
    while not _blocked_opening_a_pipe(proc.pid) and proc.poll() is None \
            and time.monotonic() < deadline:
        time.sleep(0.01)
    assert proc.poll() is None and _blocked_opening_a_pipe(proc.pid), "never blocked in the open"
    sent = time.monotonic()
    proc.send_signal(signal.SIGINT)
    res = kit.finish(proc, timeout=30)
    latency = time.monotonic() - sent
    kit.check(res, 130, ["interrupted", "SIGINT"], out_dir=out, before={})
    assert latency < 0.5, f"exit {latency:.3f} s after the signal"
