"""The hostile-input corpus's tools (issue 13): a small valid scene to break,
and `furrow` run as users run it, in a child process under a 2 GiB memory
limit, whose exit status, stderr, peak memory and leftover files are
then checked against the input contract (docs/input-contract.md)."""
from __future__ import annotations

import os
import resource
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass

import numpy as np
from pxr import Gf, UsdGeom, UsdRender

from furrow import authoring
from stagekit import bind, distant_light, new_stage, perspective_camera, plane, preview_material

MEMORY_LIMIT = 2 << 30   # bytes of memory of every child (RLIMIT_DATA)
RES = (8, 8)             # the base scene's render settings resolution


def _limit_memory():
    """RLIMIT_DATA bounds the memory a child can write (heap and anonymous
    mappings, so numpy, std::vector and USD's data all count): a runaway
    allocation fails there as it would on a full machine. Address space
    (RLIMIT_AS) is not the measure: usd-core reserves ~745 MB of it that it
    never touches (two PROT_NONE regions, measured in /proc/PID/maps: 384 MB
    at `import pxr`, 361 MB when a stage opens), so under a 2 GiB RLIMIT_AS a
    stage needing 1.3 GB inside USD cannot open at all (docs/input-contract.md)."""
    resource.setrlimit(resource.RLIMIT_DATA, (MEMORY_LIMIT, MEMORY_LIMIT))


@dataclass
class Result:
    rc: int
    stdout: str
    stderr: str
    peak_bytes: int      # ru_maxrss of the child
    seconds: float

    @property
    def lines(self):
        # ALF_PROGRESS lines are the progress a non-terminal stderr gets
        # (docs/pipeline.md), not messages.
        return [line for line in self.stderr.splitlines()
                if line.strip() and not line.startswith("ALF_PROGRESS ")]


def start(argv, cwd, env=None):
    """Popen of `python -m furrow.cli ARGV` with the memory limit; stdout and
    stderr go to files (read by finish)."""
    out, err = tempfile.TemporaryFile(), tempfile.TemporaryFile()
    proc = subprocess.Popen([sys.executable, "-m", "furrow.cli", *map(str, argv)], cwd=cwd,
                            stdout=out, stderr=err, env={**os.environ, **(env or {})},
                            preexec_fn=_limit_memory)
    proc.files = (out, err)
    proc.started = time.monotonic()
    return proc


def finish(proc, timeout=300) -> Result:
    """Wait for the child with wait4 (for its own peak memory); a hang is
    killed and fails the check that follows."""
    timer = threading.Timer(timeout, proc.kill)
    timer.start()
    try:
        _, status, usage = os.wait4(proc.pid, 0)
    finally:
        timer.cancel()
    proc.returncode = os.waitstatus_to_exitcode(status)
    seconds = time.monotonic() - proc.started
    texts = []
    for f in proc.files:
        f.seek(0)
        texts.append(f.read().decode(errors="replace"))
        f.close()
    return Result(proc.returncode, texts[0], texts[1], usage.ru_maxrss * 1024, seconds)


def run(argv, cwd, env=None, timeout=300) -> Result:
    return finish(start(argv, cwd, env), timeout)


def listing(folder) -> dict:
    """name -> bytes of every file under `folder` (hidden ones too)."""
    out = {}
    for root, _, files in os.walk(folder):
        for name in files:
            path = os.path.join(root, name)
            with open(path, "rb") as f:
                out[os.path.relpath(path, folder)] = f.read()
    return out


def check(res: Result, rc: int, fragments=(), *, out_dir=None, before=None, produced=()):
    """The contract for every case: the documented exit code, no signal
    death, no traceback, peak memory under the limit; a failure prints one
    error line naming the fragments and leaves `out_dir` as it was
    (`before`); a success leaves exactly `produced` more files there."""
    where = f"rc={res.rc} stderr={res.stderr!r}"
    assert res.rc >= 0, f"killed by signal {-res.rc}: {where}"
    assert "Traceback" not in res.stderr, where
    assert res.peak_bytes < MEMORY_LIMIT, (res.peak_bytes, where)
    assert res.rc == rc, where
    if rc != 0:
        assert len(res.lines) == 1, where
        assert " error: " in res.lines[0] or "interrupted" in res.lines[0], where
    else:
        assert not any(" error: " in line for line in res.lines), where
    for fragment in fragments:
        assert fragment in res.stderr, (fragment, where)
    if out_dir is not None:
        now = listing(out_dir)
        if rc != 0:
            assert now == before, (sorted(now), sorted(before), where)
        else:
            new = set(now) - set(before)
            assert new == set(produced), (sorted(new), where)
            assert all(now[k] == v for k, v in before.items() if k not in produced), where


# ---------------------------------------------------------------------------
# The base scene: every hostile stage case breaks one thing of it
# ---------------------------------------------------------------------------

V_PROFILE = [(-0.01, 0.0), (0.0, -0.01), (0.01, 0.0)]


def base_stage(path, edit=None) -> str:
    """A grooved plane, a perspective camera, a distant light and render
    settings (8x8, that camera): renders in a fraction of a second. `edit`
    (stage -> None) plants the defect before the stage is saved."""
    stage = new_stage(path)
    mesh = plane(stage, "/World/Plane", size=1.0)
    bind(mesh, preview_material(stage, "/World/Mat", diffuseColor=(0.6, 0.5, 0.4)))
    perspective_camera(stage, "/World/Cam", eye=(0, -3, 3), target=(0, 0, 0), aspect=1.0)
    distant_light(stage, "/World/Sun", elevation_deg=50.0, intensity=2.0)
    prof = authoring.define_profile(stage, "/World/Grooves/Profile", V_PROFILE)
    u = (np.arange(8) + 0.5) / 8
    paths = [np.array([(x, -0.1), (x, 1.1)]) for x in u]
    gset = authoring.define_groove_set(stage, "/World/Grooves/Set", paths, [prof])
    authoring.apply_groove_surface(mesh.GetPrim(), [gset])
    settings = UsdRender.Settings.Define(stage, "/Render/Settings")
    settings.CreateResolutionAttr(Gf.Vec2i(*RES))
    settings.GetCameraRel().SetTargets(["/World/Cam"])
    settings.GetPrim().ApplyAPI("GrooveRenderSettingsAPI")
    stage.SetMetadata("renderSettingsPrimPath", "/Render/Settings")
    if edit:
        edit(stage)
    stage.Save()
    return str(path)


def set_attr(path, name, value, time=None):
    """An edit: set attribute `name` of prim `path` (defined by its schema)."""
    def edit(stage):
        attr = stage.GetPrimAtPath(path).GetAttribute(name)
        assert attr, f"{path}.{name}"
        attr.Set(value) if time is None else attr.Set(value, time)
    return edit


def xform(path, op, value, time=None):
    """An edit: add an xformOp ('translate', 'scale', 'transform', ...) to `path`."""
    def edit(stage):
        xf = UsdGeom.Xformable(stage.GetPrimAtPath(path))
        attr = getattr(xf, f"Add{op[0].upper()}{op[1:]}Op")()
        attr.Set(value) if time is None else attr.Set(value, time)
    return edit


def clear_xform(path):
    def edit(stage):
        UsdGeom.Xformable(stage.GetPrimAtPath(path)).ClearXformOpOrder()
    return edit


def remove(path):
    return lambda stage: stage.RemovePrim(path)


def both(*edits):
    def edit(stage):
        for e in edits:
            e(stage)
    return edit
