"""SIGINT and SIGTERM in the middle of a real render (issue 13): the child
exits 130 / 143 within 0.5 s of the signal, leaves no file (no output, no
temporary) and leaves earlier outputs as they were."""
import pathlib
import signal
import time

import pytest

from hostile import kit

VINYL = pathlib.Path(__file__).resolve().parents[2] / "stages" / "vinyl.usda"


def _signal(proc, signum):
    """(kit.Result, seconds from the signal to the child's exit)."""
    sent = time.monotonic()
    proc.send_signal(signum)
    res = kit.finish(proc, timeout=60)
    return res, time.monotonic() - sent


@pytest.mark.parametrize("signum,rc", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_signal_stops_the_vinyl_render(tmp_path, signum, rc):
    (tmp_path / "v.png").write_bytes(b"previous")  # an earlier result of the same name
    before = kit.listing(tmp_path)
    proc = kit.start(["render", VINYL, "-o", tmp_path / "v.exr", "-o", tmp_path / "v.png",
                      "--stats", tmp_path / "v.json", "--res", "1280", "800", "--spp", "8"],
                     cwd=tmp_path)
    time.sleep(3.0)
    assert proc.poll() is None, "the render ended before the signal"
    res, latency = _signal(proc, signum)
    kit.check(res, rc, ["interrupted", signal.Signals(signum).name], out_dir=tmp_path,
              before=before)
    assert latency < 0.5, f"exit {latency:.3f} s after the signal"




def test_signal_stops_a_benchmark_render(tmp_path):
    """Benchmarks render through the same cancellable core call: a signal
    in the middle of bench accuracy's reference render ends it at once."""
    proc = kit.start(["bench", "accuracy", VINYL, "--out", tmp_path / "acc", "--res", "640",
                      "400", "--reference-spp", "1024", "--max-spp", "1",
                      "--reference-chordal-tolerance", "1e-3"], cwd=tmp_path)
    time.sleep(4.0)
    assert proc.poll() is None, "the benchmark ended before the signal"
    res, latency = _signal(proc, signal.SIGTERM)
    assert res.rc == 143, res.stderr
    # The core polls the cancel flag per pixel row: a 16-pixel row of 1024
    # samples each is the wait (the renders' own test sees 8 spp rows).
    assert "Traceback" not in res.stderr and latency < 1.0, (latency, res.stderr)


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
    res, latency = _signal(proc, signal.SIGINT)
    kit.check(res, 130, ["interrupted", "SIGINT"], out_dir=out, before={})
    assert latency < 0.5, f"exit {latency:.3f} s after the signal"


@pytest.mark.parametrize("delay", [0.1, 0.25, 0.4, 0.6, 0.8])
def test_signal_during_start_up(tmp_path, delay):
    """SIGINT while the command starts (the interpreter importing furrow,
    pxr and the core, before and after the command's handlers are in
    place): a signal raised inside pxr's module set-up was printed and
    swallowed there and the render went on (exit 0), or ended in a
    KeyboardInterrupt traceback. Now: exit 130, one line, nothing written.
    (Before furrow is imported at all, in the interpreter's own start-up,
    Python's default handler still applies.)"""
    proc = kit.start(["render", VINYL, "-o", tmp_path / "v.exr", "--res", "1280", "800",
                      "--spp", "8"], cwd=tmp_path)  # seconds of work: it cannot end first
    time.sleep(delay)
    res, latency = _signal(proc, signal.SIGINT)
    kit.check(res, 130, ["interrupted", "SIGINT"], out_dir=tmp_path, before={})
    assert latency < 1.5, f"exit {latency:.3f} s after the signal"
