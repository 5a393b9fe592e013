"""furrow farm on Dask: the same pixels as a local sequence render, every
frame exactly once and complete when a worker dies, and --resume renders
only what is missing. Real processes on 127.0.0.1, small images."""
import json
import pathlib
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from furrow import _core
from furrow.cli_farm import output_complete
from pipeline_stages import add_render_settings, animated_stage

pytest.importorskip("distributed")

FRAMES = 24
VARS = [("color", "color", "color3f", ""), ("alpha", "alpha", "float", "A"),
        ("coverage", "groove:coverage", "float", None)]
DASK = str(pathlib.Path(sys.executable).parent / "dask")


def furrow(*args, cwd, **kw):
    return subprocess.run([sys.executable, "-m", "furrow.cli", *map(str, args)], cwd=cwd,
                          capture_output=True, text=True, timeout=600, **kw)


def furrow_async(*args, cwd):
    return subprocess.Popen([sys.executable, "-m", "furrow.cli", *map(str, args)], cwd=cwd,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def names(folder):
    return [folder / f"anim.{f:04d}.exr" for f in range(1, FRAMES + 1)]


def pixels(path):
    image = _core.read_image(str(path))
    order = np.argsort(image["channels"])
    return image["pixels"][..., order]


def wait_for(predicate, timeout, what):
    end = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > end:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(0.05)


@pytest.fixture(scope="module")
def sequence(tmp_path_factory):
    """The animated stage and its frames rendered locally (the reference)."""
    root = tmp_path_factory.mktemp("farm")
    stage_path = root / "anim.usda"
    stage = animated_stage(str(stage_path), FRAMES)
    add_render_settings(stage, "/Render/Settings", [("Beauty", "anim.$F4.exr", (32, 32), VARS)])
    stage.Save()
    ref = root / "local"
    ref.mkdir()
    r = furrow("render", stage_path, "--frames", f"1-{FRAMES}", "-q", cwd=ref)
    assert r.returncode == 0, r.stderr
    return stage_path, [pixels(p) for p in names(ref)]


def check_every_frame(folder, reference, summary_path):
    """Every output complete and equal to the local render; no temporaries."""
    for frame, (path, ref) in enumerate(zip(names(folder), reference), start=1):
        planned = {"path": str(path), "size": (32, 32),
                   "channels": ["R", "G", "B", "A", "coverage"]}
        assert output_complete(planned, frame), path
        assert np.array_equal(pixels(path), ref), f"frame {frame} differs from the local render"
    assert not [p for p in folder.iterdir() if ".tmp" in p.name]
    return json.loads(summary_path.read_text())


def test_local_cluster_matches_local_render_and_resume(tmp_path, sequence):
    stage_path, reference = sequence
    summary = tmp_path / "summary.json"
    # Interrupt a first run once some frames are out...
    farm = furrow_async("farm", stage_path, "--frames", f"1-{FRAMES}", "--workers", 2,
                        cwd=tmp_path)
    wait_for(lambda: any(p.exists() for p in names(tmp_path)), 120, "a first frame")
    farm.send_signal(signal.SIGINT)
    _, err = farm.communicate(timeout=120)
    assert farm.returncode in (0, 130), err
    done = {f for f, p in enumerate(names(tmp_path), start=1)
            if output_complete({"path": str(p), "size": (32, 32),
                                "channels": ["R", "G", "B", "A", "coverage"]}, f)}
    # ... and damage two more: one removed, one cut in half.
    damaged = sorted(done)[:2] if len(done) >= 2 else []
    if damaged:
        names(tmp_path)[damaged[0] - 1].unlink()
        half = names(tmp_path)[damaged[1] - 1]
        half.write_bytes(half.read_bytes()[: half.stat().st_size // 2])
    r = furrow("farm", stage_path, "--frames", f"1-{FRAMES}", "--workers", 2, "--resume",
               "--summary", summary, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "ALF_PROGRESS 100%" in r.stderr and "render seconds per frame" in r.stderr
    # The cluster's own logs stay quiet, its shutdown too (a worker's last
    # heartbeat meeting the closed scheduler once printed a traceback).
    assert "Traceback" not in r.stderr and "distributed." not in r.stderr, r.stderr
    result = check_every_frame(tmp_path, reference, summary)
    rendered = sorted(x["frame"] for x in result["rendered"])
    expected = sorted(set(range(1, FRAMES + 1)) - done | set(damaged))
    assert rendered == expected and sorted(result["skipped"]) == sorted(done - set(damaged))
    # Nothing left to do: a second --resume renders no frame.
    r = furrow("farm", stage_path, "--frames", f"1-{FRAMES}", "--resume", "--summary", summary,
               cwd=tmp_path)
    assert r.returncode == 0 and json.loads(summary.read_text())["rendered"] == []


@pytest.fixture
def dask_cluster(tmp_path):
    """A scheduler and two workers, each its own process (no nanny: a
    killed worker stays dead)."""
    sched_file = tmp_path / "scheduler.json"
    log = open(tmp_path / "dask.log", "w")
    procs = [subprocess.Popen([DASK, "scheduler", "--host", "127.0.0.1", "--port", "0",
                               "--no-dashboard", "--scheduler-file", sched_file],
                              stdout=log, stderr=log)]
    wait_for(lambda: sched_file.exists() and sched_file.stat().st_size > 0, 60, "the scheduler")
    address = json.loads(sched_file.read_text())["address"]
    for name in ("w1", "w2"):
        procs.append(subprocess.Popen([DASK, "worker", address, "--nthreads", "1", "--no-nanny",
                                       "--name", name, "--host", "127.0.0.1"],
                                      cwd=tmp_path, stdout=log, stderr=log))
    from distributed import Client
    with Client(address, timeout="30s") as client:
        client.wait_for_workers(2, timeout=60)
    yield address, procs
    for p in procs:
        if p.poll() is None:
            p.kill()
        p.wait(timeout=30)
    log.close()


def test_killed_worker_every_frame_exactly_once(tmp_path, sequence, dask_cluster):
    stage_path, reference = sequence
    address, procs = dask_cluster
    out = tmp_path / "out"
    out.mkdir()
    summary = tmp_path / "summary.json"
    farm = furrow_async("farm", stage_path, "--frames", f"1-{FRAMES}", "--scheduler", address,
                        "--threads", 1, "--summary", summary, "-v", cwd=out)
    wait_for(lambda: any(p.exists() for p in names(out)), 120, "a first frame")
    procs[1].send_signal(signal.SIGKILL)  # w1, in the middle of the sequence
    assert sum(p.exists() for p in names(out)) < FRAMES // 2, "the kill came too late"
    _, err = farm.communicate(timeout=300)
    assert farm.returncode == 0, err
    assert procs[1].wait(timeout=30) == -signal.SIGKILL
    assert f"scheduler {address}" in err
    result = check_every_frame(out, reference, summary)
    frames = [x["frame"] for x in result["rendered"]]
    assert sorted(frames) == list(range(1, FRAMES + 1))  # each frame once, none failed
    assert result["failed"] == []


def test_buckets_stitch_exactly(tmp_path, sequence):
    """--buckets: each frame as bands of rows on different tasks, stitched by
    the client into the same pixels as a whole-frame render."""
    stage_path, reference = sequence
    r = furrow("farm", stage_path, "--frames", "7-8", "--buckets", 3, "--workers", 2,
               "--summary", tmp_path / "summary.json", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    for frame in (7, 8):
        path = names(tmp_path)[frame - 1]
        assert np.array_equal(pixels(path), reference[frame - 1])
        assert _core.read_image(str(path))["attributes"]["furrow:buckets"] == 3
    rendered = json.loads((tmp_path / "summary.json").read_text())["rendered"]
    assert sorted(x["frame"] for x in rendered) == [7, 8]
    r = furrow("farm", stage_path, "--frame", 7, "--buckets", 33, "--workers", 1, cwd=tmp_path)
    assert r.returncode == 1 and "33 buckets" in r.stderr and "Traceback" not in r.stderr


@pytest.fixture
def farm_network(tmp_path):
    """Three hosts: a scheduler and two render nodes, each its own network
    namespace, address and hostname (network_hosts.py); the client is this
    machine. The file system is shared, as a farm's is."""
    import network_hosts
    if not network_hosts.available():
        pytest.skip("network namespaces need root and iproute2")
    try:
        net = network_hosts.Network(["sched", "render-a", "render-b"])
    except subprocess.CalledProcessError as e:  # e.g. no bridge support in this kernel
        pytest.skip(f"cannot build the network: {' '.join(e.cmd)}: {e.stderr.strip()}")
    log = open(tmp_path / "dask.log", "w")
    procs = []
    try:
        address = f"tcp://{net.address('sched')}:8786"
        procs.append(net.start("sched", [DASK, "scheduler", "--host", net.address("sched"),
                                         "--port", "8786", "--no-dashboard"],
                               stdout=log, stderr=log))
        for host in ("render-a", "render-b"):
            procs.append(net.start(host, [DASK, "worker", address, "--nthreads", "1",
                                          "--name", host, "--host", net.address(host)],
                                   cwd=tmp_path, stdout=log, stderr=log))
        from distributed import Client
        with Client(address, timeout="60s") as client:
            client.wait_for_workers(2, timeout=120)
        yield address
    finally:
        for p in procs:
            if p.poll() is None:
                p.kill()
            p.wait(timeout=30)
        log.close()
        net.close()


@pytest.mark.slow
def test_farm_across_network_hosts(tmp_path, sequence, farm_network):
    """Every frame rendered on the two render hosts (their hostnames in the
    summary), byte-identical to the local sequence, the scheduler reached at
    its own address rather than loopback."""
    stage_path, reference = sequence
    out = tmp_path / "out"
    out.mkdir()
    summary = tmp_path / "summary.json"
    r = furrow("farm", stage_path, "--frames", f"1-{FRAMES}", "--scheduler", farm_network,
               "--threads", 1, "--summary", summary, cwd=out)
    assert r.returncode == 0, r.stderr
    assert "on 2 machine(s)" in r.stderr
    result = check_every_frame(out, reference, summary)
    assert result["hosts"] == 2
    assert sorted(x["frame"] for x in result["rendered"]) == list(range(1, FRAMES + 1))
    assert {x["worker"].split(":")[0] for x in result["rendered"]} <= {"render-a", "render-b"}
