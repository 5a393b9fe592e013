"""Input limits (issue 5, item 6): groove data beyond configurable sizes is
refused with a clear error instead of exhausting memory.

Interface: environment variables FURROW_MAX_PROFILE_POINTS (default 10000),
FURROW_MAX_PATH_VERTICES (default 10,000,000, summed over a surface's sets)
and FURROW_MAX_PATHS_PER_SET (default 1,000,000). Exceeding one makes
`furrow render` exit 1 with one line naming the file, the prim and the
attribute and the limit's variable, and write no output file. Data at the
limit renders. The renders run in child processes (kit.cli_batch).
"""
from __future__ import annotations

import importlib.util

import numpy as np
import pytest
from pxr import Usd, Vt

from stability import kit

V = np.array([(-0.01, 0.0), (0.0, -0.01), (0.01, 0.0)])

_implemented = importlib.util.find_spec("furrow.delegate.limits") is not None
pytestmark = pytest.mark.xfail(not _implemented, reason="limits pending", strict=False)


def _stage(tmp_path, name, profile=V, paths=None):
    case = kit.RenderCase(profile, paths if paths is not None else kit.parallel_paths(4, 0.4, 0.6),
                          res=(8, 8))
    path = kit.unique_path(tmp_path, name)
    case.stage(path)
    return path


def _render(tmp_path, stages, env=None):
    argvs = [["render", str(p), "-o", str(tmp_path / f"{p.stem}.exr"), "--res", "8", "8"]
             for p in stages]
    return kit.cli_batch(argvs, env=env)


def _refused(tmp_path, stage, res, prim, attr, var, limit):
    assert res["rc"] == 1, res
    lines = res["stderr"].strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in res["stderr"], res["stderr"]
    line = lines[0]
    assert str(stage) in line and f"{prim}.{attr}" in line and var in line, line
    assert str(limit) in line, line
    assert not (tmp_path / f"{stage.stem}.exr").exists()


def _many_points_profile(n, width=0.02):
    b = np.linspace(-width / 2, width / 2, n)
    w = -0.005 * np.sin(np.linspace(0, np.pi, n))
    w[0] = w[-1] = 0.0
    return np.stack([b, w], 1)


def test_profile_points_limit(tmp_path):
    at = _stage(tmp_path, "at", profile=_many_points_profile(6))
    over = _stage(tmp_path, "over", profile=_many_points_profile(7))
    ok, bad = _render(tmp_path, [at, over], env={"FURROW_MAX_PROFILE_POINTS": "6"})
    assert ok["rc"] == 0, ok
    _refused(tmp_path, over, bad, "/World/Grooves/Profile", "points",
             "FURROW_MAX_PROFILE_POINTS", 6)


def test_path_vertices_limit(tmp_path):
    at = _stage(tmp_path, "at", paths=kit.parallel_paths(5, 0.4, 0.6))    # 10 vertices
    over = _stage(tmp_path, "over", paths=kit.parallel_paths(6, 0.4, 0.6))  # 12
    ok, bad = _render(tmp_path, [at, over], env={"FURROW_MAX_PATH_VERTICES": "10"})
    assert ok["rc"] == 0, ok
    _refused(tmp_path, over, bad, "/World/Grooves/Set", "points", "FURROW_MAX_PATH_VERTICES", 10)


def test_paths_per_set_limit(tmp_path):
    at = _stage(tmp_path, "at", paths=kit.parallel_paths(3, 0.4, 0.6))
    over = _stage(tmp_path, "over", paths=kit.parallel_paths(4, 0.4, 0.6))
    ok, bad = _render(tmp_path, [at, over], env={"FURROW_MAX_PATHS_PER_SET": "3"})
    assert ok["rc"] == 0, ok
    _refused(tmp_path, over, bad, "/World/Grooves/Set", "curveVertexCounts",
             "FURROW_MAX_PATHS_PER_SET", 3)


def test_default_limits(tmp_path):
    """Without the variables: 10000 profile points render, 10001 do not;
    1,000,001 paths in one set (2,000,002 vertices, authored as arrays) are
    refused at once, before any per-path work."""
    at = _stage(tmp_path, "at", profile=_many_points_profile(10_000))
    over = _stage(tmp_path, "over", profile=_many_points_profile(10_001))
    big = _stage(tmp_path, "big")
    stage = Usd.Stage.Open(str(big))
    n = 1_000_001
    u = np.linspace(0.0, 1.0, n).astype(np.float32)
    pts = np.stack([np.repeat(u, 2), np.tile(np.array([-0.1, 1.1], np.float32), n)], 1)
    gset = stage.GetPrimAtPath("/World/Grooves/Set")
    gset.GetAttribute("curveVertexCounts").Set(Vt.IntArray.FromNumpy(np.full(n, 2, np.int32)))
    gset.GetAttribute("points").Set(Vt.Vec2fArray.FromNumpy(pts))
    gset.GetAttribute("scales").Set(Vt.FloatArray())
    gset.GetAttribute("profileIndices").Set(Vt.IntArray([0]))
    usdc = big.with_suffix(".usdc")
    stage.Export(str(usdc))
    env = {"FURROW_MAX_PROFILE_POINTS": "", "FURROW_MAX_PATH_VERTICES": "",
           "FURROW_MAX_PATHS_PER_SET": ""}
    ok, bad, huge = _render(tmp_path, [at, over, usdc], env=env)
    assert ok["rc"] == 0, ok
    _refused(tmp_path, over, bad, "/World/Grooves/Profile", "points",
             "FURROW_MAX_PROFILE_POINTS", 10000)
    _refused(tmp_path, usdc, huge, "/World/Grooves/Set", "curveVertexCounts",
             "FURROW_MAX_PATHS_PER_SET", 1000000)


def test_bad_limit_value_is_a_clear_error(tmp_path):
    stage = _stage(tmp_path, "s")
    for value in ("lots", "1e3"):
        (res,) = _render(tmp_path, [stage], env={"FURROW_MAX_PATH_VERTICES": value})
        assert res["rc"] == 1, res
        assert "FURROW_MAX_PATH_VERTICES" in res["stderr"] and "Traceback" not in res["stderr"]
        assert len(res["stderr"].strip().splitlines()) == 1
        assert not (tmp_path / "s.exr").exists()
