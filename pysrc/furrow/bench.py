"""furrow bench accuracy: error against render time, the grooves method
beside the geometry method (the paper's Table 1 comparison, measured).

The reference is the geometry method (grooves built as triangles,
furrow.geometry) at --reference-spp. The sweep renders the grooves method
over its quality settings (spp, footprint oversampling tolerance / max k,
effects on or off) and the geometry method over spp, plain and adaptive
(the paper's baseline: pixels whose first samples differ get all of them).
Errors over the pixels the reference covers, linear RGB: relative RMSE
sqrt(mean((a - r)^2)) / sqrt(mean(r^2)) and the largest absolute error of
one pixel channel. Writes accuracy.csv, accuracy.md and accuracy.png.
"""
import argparse
import csv
import math
import os
import pathlib
import sys
import time
from dataclasses import dataclass, field

import numpy as np

from .errors import FurrowError
from .interrupts import run_interruptible
from .outputs import publish_image

GEOMETRY_SPP = (1, 4, 16, 64, 256, 1024)
GROOVES_SPP = (1, 4, 16)
EFFECTS = ("masking", "shadowing", "peaks", "intersections", "ends", "oversampling",
           "indirect", "transmission", "glossy_indirect")
FLOOR_ERROR = 0.01  # equal-error target: the grooves method's error, or 1% if larger

_HELP = """\
Measure accuracy against render time on STAGE (the paper's Table 1).

Reference: the geometry method (grooves built into the mesh as triangles)
at --reference-spp, seed 1 (the sweep uses seed 0, so even a sweep render
at the reference's spp shows its noise), with Bezier paths tessellated to
--reference-chordal-tolerance (a chord's facets turn the highlights of a
curved groove into sectors: 1e-3 UV is far from converged on a vinyl
record). Stages with Bezier paths also get geometry renders at the stage's
chordal tolerance and at 1e-4, which show that floor. Sweep: the grooves method at spp
1/4/16 for three footprint-oversampling settings (the stage's, tolerance
0.1 with k <= 8, and k = 1) plus all effects off at 1 spp; the geometry
method at spp 1, 4, 16, ... up to --max-spp, plain and adaptive. Prints the
time gain at equal error (the geometry spp and render seconds needed to
reach the grooves method's 1-spp error, or 1% if larger) and the memory
gain; writes DIR/accuracy.csv, DIR/accuracy.md, DIR/accuracy.png.

--peer mitsuba adds Mitsuba 3 (llvm_ad_rgb, an optional dependency) as a
second geometry renderer: the same triangles, camera, lights and
UsdPreviewSurface BRDF, direct lighting, box filter, stratified samples,
the same spp sweep (each timed after a warm-up render of the same spp:
no scene load or JIT compilation in its seconds). Its render at the
largest spp must agree with furrow's within their noise; the time gain is
then also given against the faster of the two geometry renderers, and
furrow's throughput against Mitsuba's (geometry seconds per spp, and the
grooves method at 1 spp against Mitsuba's 1-spp render of the stage
without grooves)."""


@dataclass
class Run:
    method: str
    label: str
    spp: int
    adaptive: bool = False
    tolerance: float = float("nan")
    max_k: int = 0
    effects: str = "stage"
    render_seconds: float = 0.0
    rel_rmse: float = float("nan")
    max_abs: float = float("nan")
    refined_pixels: int = 0
    memory_bytes: int = 0
    build_seconds: float = 0.0  # geometry runs: building their triangles (not render seconds)
    extra: dict = field(default_factory=dict)


def add_bench_parser(sub):
    bench = sub.add_parser("bench", help="benchmarks: accuracy against render time, overhead, "
                           "farm throughput, instancing, section-5 cost, kernel rate, "
                           "pixel filters")
    kinds = bench.add_subparsers(dest="bench", required=True, metavar="BENCH",
                                 parser_class=type(bench))
    p = kinds.add_parser("accuracy", help="error vs render time, grooves vs geometry",
                         description=_HELP, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("stage", metavar="STAGE", help="USD stage with grooved surfaces")
    p.add_argument("--out", metavar="DIR", default="bench-accuracy",
                   help="output folder (created; default ./bench-accuracy)")
    p.add_argument("--res", nargs=2, type=int, metavar=("W", "H"),
                   help="resolution (default: the stage's render settings, else 512x512)")
    p.add_argument("--reference-spp", type=int, default=4096, metavar="N",
                   help="samples per pixel of the geometry reference (default 4096, four "
                   "times the sweep's largest)")
    p.add_argument("--max-spp", type=int, default=1024, metavar="N",
                   help="largest geometry spp of the sweep (default 1024)")
    p.add_argument("--reference-chordal-tolerance", type=float, default=1e-5, metavar="UV",
                   help="chordal tolerance of Bezier paths in the reference and the geometry "
                   "sweep (default 1e-5 UV units)")
    p.add_argument("--threads", type=int, default=0, help="worker threads (default: all cores)")
    p.add_argument("--camera", metavar="PRIM_PATH", help="camera prim (default: settings)")
    p.add_argument("--peer", choices=["mitsuba"],
                   help="also render the geometry method's triangles with Mitsuba 3 "
                   "(pip install mitsuba==3.9.1; see above)")
    p.set_defaults(func=_run_accuracy)
    from .bench_overhead import add_overhead_parser
    add_overhead_parser(kinds)
    from .bench_farm import add_farm_bench_parser
    add_farm_bench_parser(kinds)
    from .bench_instancing import add_instancing_parser
    add_instancing_parser(kinds)
    from .bench_section5 import add_section5_parser
    add_section5_parser(kinds)
    from .bench_section5_modes import add_section5_modes_parser
    add_section5_modes_parser(kinds)
    from .bench_kernel import add_kernel_parser
    add_kernel_parser(kinds)
    from .bench_filters import add_filters_parser
    add_filters_parser(kinds)
    from .bench_reference import add_reference_parser
    add_reference_parser(kinds)
    from .bench_glossy import add_glossy_parser
    add_glossy_parser(kinds)


def add_view_parser(kinds, name, summary, doc):
    """A bench command that renders one view of STAGE: its --help is `doc`,
    with the resolution, threads, camera and JSON options (added last)."""
    p = kinds.add_parser(name, help=summary, description=doc,
                         formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("stage", metavar="STAGE", help="USD stage with grooved surfaces")
    return p


def add_view_options(p):
    """The resolution, threads, camera and JSON options of add_view_parser."""
    p.add_argument("--res", nargs=2, type=int, metavar=("W", "H"),
                   help="resolution in pixels (default: the stage's render settings)")
    p.add_argument("--threads", type=int, default=0, help="worker threads (default: all cores)")
    p.add_argument("--camera", metavar="PRIM_PATH", help="camera prim (default: settings)")
    p.add_argument("--json", metavar="FILE", help="also write the figures as JSON")


# -- metrics --------------------------------------------------------------------

def errors(image, reference):
    """(relative RMSE, max absolute channel error) over covered pixels."""
    covered = reference[..., 3] > 0
    if not covered.any():
        raise FurrowError("the reference covers no pixel: nothing to compare")
    a = image[..., :3][covered].astype(np.float64)
    r = reference[..., :3][covered].astype(np.float64)
    norm = math.sqrt(float(np.mean(r * r)))
    rmse = math.sqrt(float(np.mean((a - r) ** 2)))
    return (rmse / norm if norm > 0 else float("inf")), float(np.abs(a - r).max())


def equal_error(curve, target):
    """Render seconds and spp at which a geometry curve [(spp, seconds,
    error)] reaches `target`, interpolated in log-log between sweep points;
    (None, None) if it never does."""
    pts = sorted(curve)
    for i, (spp, sec, err) in enumerate(pts):
        if err <= target:
            if i == 0:
                return sec, float(spp)
            s0, t0, e0 = pts[i - 1]
            f = (math.log(target) - math.log(e0)) / (math.log(err) - math.log(e0))
            return (math.exp(math.log(t0) + f * (math.log(sec) - math.log(t0))),
                    math.exp(math.log(s0) + f * (math.log(spp) - math.log(s0))))
    return None, None


# -- rendering --------------------------------------------------------------------

class _Progress:
    def __init__(self, total, enabled):
        self.total, self.done, self.enabled = total, 0, enabled

    def step(self, what):
        if not self.enabled:
            return
        width = 30
        filled = int(width * self.done / max(1, self.total))
        sys.stderr.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {self.done}/{self.total} "
                         f"{what:<40.40}")
        sys.stderr.flush()

    def advance(self):
        self.done += 1

    def close(self):
        if self.enabled:
            sys.stderr.write("\r" + " " * 80 + "\r")
            sys.stderr.flush()


def _translate(stage, method, camera, resolution, chordal_tolerance=None, core=None):
    from pxr import Usd

    from .delegate import SceneDelegate
    t0 = time.perf_counter()
    delegate = SceneDelegate(stage, Usd.TimeCode.EarliestTime(), method=method)
    if chordal_tolerance is not None:
        delegate.settings.grooves.chordal_tolerance = chordal_tolerance
    scene = delegate.translate(camera, resolution, core=core)
    return delegate, scene, time.perf_counter() - t0


# Renders shorter than this are repeated (QUICK_REPEATS in all) and the
# fastest counts: a 0.07 s render varies by ~20% from run to run, as much
# as the settings being compared. Renders are deterministic, so the image
# is the same each time.
QUICK_SECONDS, QUICK_REPEATS = 1.0, 3


def fastest(once):
    """once() -> (image, seconds): the image and the fastest seconds of
    QUICK_REPEATS calls when the first takes under QUICK_SECONDS."""
    image, seconds = once()
    if seconds < QUICK_SECONDS:
        seconds = min([seconds] + [once()[1] for _ in range(QUICK_REPEATS - 1)])
    return image, seconds


def _render(core, scene, spp, seed, threads, adaptive=False):
    w, h = scene.resolution
    runs = []

    def once():
        image, stats = run_interruptible(core.render, scene.core, w, h, spp=spp, seed=seed,
                                         threads=threads, adaptive=adaptive,
                                         jitter=scene.jitter)
        runs.append(stats)
        return image, stats["render_seconds"]
    image, seconds = fastest(once)
    stats = runs[0]
    stats["render_seconds"] = seconds
    return image, stats


def _memory(stats, method):
    m = stats["memory_bytes"]
    return int(m["meshes"] + m["bvh"] + (m["grooves"] if method == "grooves" else 0))


def _grooves_configs(settings):
    """(label, tolerance, max k, disabled effects, spp list) of the sweep."""
    base = sorted(settings.disabled)
    tol, k = settings.oversampling_tolerance, settings.max_oversampling
    configs = [(f"grooves tol {tol:g} k {k}", tol, k, base, GROOVES_SPP)]
    if (tol, k) != (0.1, 8):
        configs.append(("grooves tol 0.1 k 8", 0.1, 8, base, GROOVES_SPP))
    if k != 1:
        configs.append(("grooves k 1", tol, 1, base, GROOVES_SPP))
    configs.append(("grooves effects off", tol, k, list(EFFECTS), (1,)))
    return configs


def _has_bezier(stage):
    return any(p.GetTypeName() == "GrooveSet" and p.GetAttribute("type").Get() == "bezier"
               for p in stage.Traverse())


def run_accuracy(stage_path, out_dir, resolution=None, reference_spp=4096, max_spp=1024,
                 threads=0, camera=None, progress=False, log=print,
                 reference_tolerance=1e-5, peer=None):
    from . import _core
    from .stage_io import open_stage
    if reference_spp < 1 or max_spp < 1:
        raise FurrowError("--reference-spp and --max-spp must be at least 1")
    recorded = None
    if peer:  # before any work: says how to install Mitsuba when it is absent
        from . import bench_peer_mitsuba as mitsuba
        mitsuba.mitsuba_module()
        recorded = mitsuba.RecordingScene()
    if not reference_tolerance > 0:
        raise FurrowError("--reference-chordal-tolerance must be > 0 (UV units)")
    out = pathlib.Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    stage = open_stage(stage_path)
    t_start = time.perf_counter()

    g_delegate, g_scene, g_load = _translate(stage, "grooves", camera, resolution)
    curved = _has_bezier(stage)
    stage_tolerance = g_delegate.settings.grooves.chordal_tolerance
    m_delegate, m_scene, m_load = _translate(stage, "geometry", camera, resolution,
                                             reference_tolerance if curved else None, recorded)
    if not m_delegate.geometry_info:
        raise FurrowError("the stage has no grooved mesh to compare", file=stage_path)
    triangles = sum(i["triangles"] for i in m_delegate.geometry_info)
    build_seconds = sum(i["build_seconds"] for i in m_delegate.geometry_info)
    peak_bytes = max(i["peak_bytes"] for i in m_delegate.geometry_info)
    chordal = m_delegate.chordal_tolerance

    geo_spp = [s for s in GEOMETRY_SPP if s <= max_spp]
    floor_spp = [s for s in (64, 256) if s <= max_spp] or [max_spp]
    floor_tols = sorted({stage_tolerance, 1e-4} - {chordal}, reverse=True) if curved else []
    floor_tols = [t for t in floor_tols if t > chordal]
    configs = _grooves_configs(g_delegate.settings.grooves)
    total = (1 + 2 * len(geo_spp) - (1 if 1 in geo_spp else 0) + sum(len(c[4]) for c in configs)
             + len(floor_tols) * len(floor_spp) + (len(geo_spp) + 1 if peer else 0))
    bar = _Progress(total, progress)

    bar.step(f"reference: geometry {reference_spp} spp")
    reference, ref_stats = _render(_core, m_scene, reference_spp, 1, threads)
    bar.advance()
    runs = []

    def measure(run, image, stats):
        run.render_seconds = stats["render_seconds"]
        run.rel_rmse, run.max_abs = errors(image, reference)
        run.refined_pixels = int(stats["counters"]["refined_pixels"])
        run.memory_bytes = _memory(stats, run.method)
        runs.append(run)
        bar.advance()

    for spp in geo_spp:
        for adaptive in ((False, True) if spp > 1 else (False,)):
            label = "geometry adaptive" if adaptive else "geometry"
            bar.step(f"{label} {spp} spp")
            image, stats = _render(_core, m_scene, spp, 0, threads, adaptive)
            measure(Run("geometry", label, spp, adaptive, build_seconds=build_seconds), image,
                    stats)

    peer_plain = None
    if peer:  # the same triangles in Mitsuba, then its 1-spp render of the plain stage
        bar.step(f"{mitsuba.LABEL}: exporting")
        peer_runs = mitsuba.sweep(
            mitsuba.MitsubaPeer(mitsuba.peer_scene(recorded, m_scene.resolution,
                                                   m_scene.light_paths), threads),
            geo_spp, reference, errors, bar, fastest)
        for spp, seconds, rel_rmse, max_abs in peer_runs:
            runs.append(Run("mitsuba", mitsuba.LABEL, spp, render_seconds=seconds,
                            rel_rmse=rel_rmse, max_abs=max_abs))
        bar.step(f"{mitsuba.LABEL}: the stage without grooves, 1 spp")
        plain = mitsuba.MitsubaPeer(mitsuba.plain_peer_scene(stage_path, camera, resolution),
                                    threads)
        peer_plain = fastest(lambda: plain.render(1))[1]
        bar.advance()

    for tol in floor_tols:  # the tessellation's own error, at the stage's tolerance and 1e-4
        bar.step(f"geometry: tessellating to {tol:g}")
        f_delegate, f_scene, _ = _translate(stage, "geometry", camera, resolution, tol)
        label = f"geometry tol {tol:g}"
        for spp in floor_spp:
            bar.step(f"{label} {spp} spp")
            image, stats = _render(_core, f_scene, spp, 0, threads)
            measure(Run("geometry", label, spp,
                        build_seconds=sum(i["build_seconds"] for i in f_delegate.geometry_info)),
                    image, stats)
            runs[-1].extra["triangles"] = sum(i["triangles"] for i in f_delegate.geometry_info)
        del f_scene

    first_grooves = None
    for label, tol, k, disabled, spps in configs:
        _core.set_groove_settings(g_scene.core, disabled=disabled, oversampling_tolerance=tol,
                                  max_oversampling=k)
        for spp in spps:
            bar.step(f"{label} {spp} spp")
            image, stats = _render(_core, g_scene, spp, 0, threads)
            effects = "off" if len(disabled) == len(EFFECTS) else (
                "stage" if not disabled else "-" + "-".join(disabled))
            measure(Run("grooves", label, spp, False, tol, k, effects), image, stats)
            if first_grooves is None:
                first_grooves = image
    bar.close()
    bench_seconds = time.perf_counter() - t_start

    w, h = g_scene.resolution
    publish_image(out / "reference.png", reference)
    publish_image(out / "grooves.png", first_grooves)
    summary = _summary(runs, configs[0][0], ref_stats)
    if peer:
        summary["peer"] = _peer_summary(runs, summary, peer_plain)
    summary.update(stage=str(stage_path), resolution=(w, h), reference_spp=reference_spp,
                   triangles=triangles, chordal_tolerance=chordal, bench_seconds=bench_seconds,
                   geometry_build_seconds=build_seconds, geometry_peak_bytes=peak_bytes,
                   threads=ref_stats["threads"], geometry_load_seconds=m_load,
                   grooves_load_seconds=g_load, reference_seconds=ref_stats["render_seconds"])
    _write_csv(out / "accuracy.csv", runs)
    _write_md(out / "accuracy.md", runs, summary)
    _write_png(out / "accuracy.png", runs, summary)
    for line in _summary_lines(summary):
        log(line)
    return runs, summary


def _summary(runs, default_label, ref_stats):
    """Time and memory gain at equal error (the grooves method at 1 spp and
    its stage settings against the geometry curves)."""
    grooves = next(r for r in runs if r.label == default_label and r.spp == 1)
    target = max(grooves.rel_rmse, FLOOR_ERROR)
    s = {"grooves": grooves, "target_error": target}
    for label in ("geometry", "geometry adaptive"):
        curve = [(r.spp, r.render_seconds, r.rel_rmse) for r in runs
                 if r.label == label or (label == "geometry adaptive" and r.label == "geometry"
                                         and r.spp == 1)]
        geo_mem = next(r.memory_bytes for r in runs if r.label == "geometry")
        s[label] = dict(_equal_error_entry(curve, target, grooves.render_seconds),
                        memory_bytes=geo_mem, memory_gain=geo_mem / max(1, grooves.memory_bytes))
    # Memory at equal error: the coarsest tessellation whose error floor (its
    # best render) reaches the target; a coarser one that does not bounds it.
    tess = {}
    for r in runs:
        if r.label == "geometry" or r.label.startswith("geometry tol "):
            best = tess.get(r.label, (r.memory_bytes, float("inf")))
            tess[r.label] = (r.memory_bytes, min(best[1], r.rel_rmse))
    reach = sorted((mem, label) for label, (mem, err) in tess.items() if err <= target)
    short = sorted((mem, label) for label, (mem, err) in tess.items() if err > target)
    mem, label = reach[0] if reach else (tess["geometry"][0], "geometry")
    below = [m for m in short if m[0] < mem]
    s["memory_at_equal_error"] = {
        "label": label, "memory_bytes": mem, "memory_gain": mem / max(1, grooves.memory_bytes),
        "reached": bool(reach),
        "gain_above": below[-1][0] / max(1, grooves.memory_bytes) if below else None,
        "above_label": below[-1][1] if below else None}
    return s


def _equal_error_entry(curve, target, grooves_seconds):
    """A geometry curve [(spp, seconds, error)] at the target error: its spp,
    seconds and the grooves method's time gain there."""
    seconds, spp = equal_error(curve, target)
    longest = max(c[1] for c in curve)
    return {"seconds": seconds, "spp": spp, "longest_seconds": longest,
            "time_gain": seconds / grooves_seconds if seconds else None,
            # not reached: the gain exceeds that of the sweep's longest render
            "time_gain_above": None if seconds else longest / grooves_seconds,
            "max_spp": max(c[0] for c in curve)}


def _peer_summary(runs, s, plain_seconds):
    """Mitsuba's curve beside furrow's geometry method (bench_peer_mitsuba):
    its agreement with furrow's, its equal-error point, the time gain against
    the faster geometry renderer, and the throughput ratios."""
    from . import bench_peer_mitsuba as mitsuba
    g = s["grooves"]
    geo = {r.spp: r for r in runs if r.label == "geometry"}
    mit = {r.spp: r for r in runs if r.method == "mitsuba"}
    p = _equal_error_entry([(r.spp, r.render_seconds, r.rel_rmse) for r in mit.values()],
                           s["target_error"], g.render_seconds)
    p.update(label=mitsuba.LABEL, plain_seconds=plain_seconds,
             agreement=mitsuba.agreement({k: r.rel_rmse for k, r in geo.items()},
                                         {k: r.rel_rmse for k, r in mit.items()}),
             throughput=mitsuba.throughput({k: r.render_seconds for k, r in geo.items()},
                                           {k: r.render_seconds for k, r in mit.items()}),
             grooves_over_plain=g.render_seconds / plain_seconds, faster=None)
    if p["agreement"]["agree"]:
        e = s["geometry"]
        p["faster"] = mitsuba.gain_against_faster(g.render_seconds, {
            "furrow geometry": (e["seconds"], e["longest_seconds"]),
            mitsuba.LABEL: (p["seconds"], p["longest_seconds"])})
    return p


def _peer_lines(s):
    from .bench_peer_mitsuba import AGREE_RATIO
    p, g = s["peer"], s["grooves"]
    a = p["agreement"]
    lines = [f"  {p['label']}: at {a['spp']} spp {a['mitsuba_error']:.4f} off the reference, "
             f"furrow's geometry {a['furrow_error']:.4f} (ratio {a['ratio']:.2f}, their noise "
             f"allows {AGREE_RATIO:g}): " + ("the two geometry renders agree" if a["agree"] else
                                  "they DISAGREE, no time gain against Mitsuba is reported")]
    if p["faster"] is not None:
        lines.append(f"  {p['label']}: " + (
            f"~{p['spp']:.0f} spp, {p['seconds']:.3f} s -> time gain {p['time_gain']:.2f}x"
            if p["seconds"] else f"does not reach the target within {p['max_spp']} spp -> "
            f"time gain > {p['time_gain_above']:.2f}x"))
        f = p["faster"]
        lines.append(f"  time gain against the faster geometry renderer ({f['renderer']}): "
                     f"{'' if f['reached'] else '> '}{f['time_gain']:.2f}x")
    lines.append("  throughput, furrow geometry s / Mitsuba s: " + ", ".join(
        f"{spp} spp {r:.2f}x" for spp, r in p["throughput"].items()))
    lines.append(f"  grooves 1 spp {g.render_seconds:.3f} s / Mitsuba's plain (no grooves) 1-spp "
                 f"render {p['plain_seconds']:.3f} s = {p['grooves_over_plain']:.2f}x")
    return lines


def _fmt(x, digits=3):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    return f"{x:.{digits}g}"


def _summary_lines(s):
    g = s["grooves"]
    lines = [
        f"furrow bench accuracy: {s['stage']} at {s['resolution'][0]}x{s['resolution'][1]}, "
        f"{s['threads']} threads; reference = geometry method at {s['reference_spp']} spp "
        f"({s['triangles']} triangles, chordal tolerance {s['chordal_tolerance']:g} UV)",
        f"  grooves method ({g.label}, 1 spp): relative RMSE {g.rel_rmse:.4f}, "
        f"{g.render_seconds:.3f} s, {g.memory_bytes / 1024:.1f} KiB",
        f"  equal-error target: {s['target_error']:.4f}"
        + (" (1% floor)" if s["target_error"] > g.rel_rmse else ""),
    ]
    for label in ("geometry", "geometry adaptive"):
        e = s[label]
        if e["seconds"] is None:
            lines.append(f"  {label}: does not reach the target within {e['max_spp']} spp -> "
                         f"time gain > {e['time_gain_above']:.2f}x")
        else:
            lines.append(f"  {label}: ~{e['spp']:.0f} spp, {e['seconds']:.3f} s -> time gain "
                         f"{e['time_gain']:.2f}x")
    m = s["memory_at_equal_error"]
    line = (f"  memory: geometry {m['memory_bytes'] / 1024:.1f} KiB ({m['label']}"
            f"{'' if m['reached'] else ', does not reach the target'}) vs grooves "
            f"{g.memory_bytes / 1024:.1f} KiB (groove data + base mesh + BVH) -> memory gain "
            f"{m['memory_gain']:.2f}x")
    if m["gain_above"] is not None:
        line += f"; at least {m['gain_above']:.2f}x ({m['above_label']} is not accurate enough)"
    lines.append(line)
    lines.append(f"  scene translation: geometry {s['geometry_load_seconds']:.1f} s (building the "
                 f"triangles {s['geometry_build_seconds']:.3f} s, peak "
                 f"{s['geometry_peak_bytes'] / max(1, s['triangles']):.0f} bytes a triangle), "
                 f"grooves {s['grooves_load_seconds']:.1f} s; not in render seconds")
    if "peer" in s:
        lines += _peer_lines(s)
    lines.append(f"  bench time {s['bench_seconds']:.1f} s (reference {s['reference_seconds']:.1f} s)")
    return lines


def _write_csv(path, runs):
    tmp = path.with_suffix(".csv.tmp")
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["method", "label", "spp", "adaptive", "oversampling_tolerance",
                    "max_oversampling", "effects", "render_seconds", "rel_rmse", "max_abs_error",
                    "refined_pixels", "memory_bytes", "build_seconds"])
        for r in runs:
            w.writerow([r.method, r.label, r.spp, int(r.adaptive),
                        "" if math.isnan(r.tolerance) else f"{r.tolerance:g}",
                        r.max_k or "", r.effects, f"{r.render_seconds:.6f}", f"{r.rel_rmse:.6g}",
                        f"{r.max_abs:.6g}", r.refined_pixels, r.memory_bytes,
                        f"{r.build_seconds:.6f}" if r.method == "geometry" else ""])
    os.replace(tmp, path)


def _write_md(path, runs, s):
    g = s["grooves"]
    lines = ["# Accuracy against render time", "",
             "\n".join("    " + line for line in _summary_lines(s)), "",
             "| method | spp | adaptive | oversampling (tol, k) | effects | render s | "
             "rel. RMSE | max abs err | refined px | memory KiB | build s |",
             "|---|---:|:-:|---|---|---:|---:|---:|---:|---:|---:|"]
    for r in runs:
        over = "" if r.method != "grooves" else f"{r.tolerance:g}, {r.max_k}"
        lines.append(f"| {r.label} | {r.spp} | {'yes' if r.adaptive else ''} | {over} | "
                     f"{r.effects if r.method == 'grooves' else ''} | {r.render_seconds:.3f} | "
                     f"{r.rel_rmse:.4f} | {r.max_abs:.4f} | {r.refined_pixels or ''} | "
                     f"{f'{r.memory_bytes / 1024:.1f}' if r.memory_bytes else ''} | "
                     f"{f'{r.build_seconds:.3f}' if r.method == 'geometry' else ''} |")
    lines += ["", "## Gain at equal error (cf. the paper's Table 1)", "",
              "| | target rel. RMSE | grooves s | geometry spp | geometry s | time gain | "
              "memory gain |", "|---|---:|---:|---:|---:|---:|---:|"]
    m = s["memory_at_equal_error"]
    for label in ("geometry", "geometry adaptive"):
        e = s[label]
        e = dict(e, memory_gain=m["memory_gain"])
        lines.append(f"| {label} | {s['target_error']:.4f} | {g.render_seconds:.3f} | "
                     f"{_fmt(e['spp']) if e['spp'] else '> ' + str(e['max_spp'])} | "
                     f"{_fmt(e['seconds'])} | "
                     f"{_fmt(e['time_gain']) if e['time_gain'] else '> ' + _fmt(e['time_gain_above'])} | "
                     f"{e['memory_gain']:.2f} |")
    p = s.get("peer")
    if p and p["faster"]:
        f = p["faster"]
        reached = p["seconds"] is not None
        lines.append(f"| {p['label']} | {s['target_error']:.4f} | {g.render_seconds:.3f} | "
                     f"{_fmt(p['spp']) if reached else '> ' + str(p['max_spp'])} | "
                     f"{_fmt(p['seconds'])} | "
                     f"{_fmt(p['time_gain']) if reached else '> ' + _fmt(p['time_gain_above'])}"
                     " | |")
        lines.append(f"| faster geometry renderer ({f['renderer']}) | {s['target_error']:.4f} | "
                     f"{g.render_seconds:.3f} | | {_fmt(f['seconds'])} | "
                     f"{'' if f['reached'] else '> '}{_fmt(f['time_gain'])} | |")
    lines += ["", f"Memory gain: geometry as `{m['label']}` (the coarsest tessellation whose "
              "best render reaches the target error), grooves as groove data + base mesh + "
              "BVH." + (f" At least {m['gain_above']:.2f}x: `{m['above_label']}` does not reach "
                        "the target." if m["gain_above"] else ""),
              "", "![error against render time](accuracy.png)", ""]
    tmp = path.with_suffix(".md.tmp")
    tmp.write_text("\n".join(lines))
    os.replace(tmp, path)


def _write_png(path, runs, s):
    """Error against render seconds, one curve per label; each geometry
    curve again, dashed in its colour, at render + build seconds (the
    geometry a user would model costs its build too; the grooves method
    builds nothing)."""
    from .bench_plot import Series, loglog_plot
    labels = list(dict.fromkeys(r.label for r in runs))
    series = []
    for label in labels:
        mine = [r for r in runs if r.label == label]
        series.append(Series(label, [(r.render_seconds, r.rel_rmse) for r in mine]))
        if mine[0].method == "geometry":
            series.append(Series(f"{label} + build",
                                 [(r.render_seconds + r.build_seconds, r.rel_rmse) for r in mine],
                                 dashed=True, color_of=label))
    title = (f"{pathlib.Path(s['stage']).name} {s['resolution'][0]}x{s['resolution'][1]}, "
             f"geometry build {s['geometry_build_seconds']:.3f} s")
    loglog_plot(path, series, "seconds (dashed: render + geometry build)", "relative RMSE",
                title)


def _run_accuracy(args) -> int:
    run_accuracy(args.stage, args.out, tuple(args.res) if args.res else None,
                 args.reference_spp, args.max_spp, args.threads, args.camera,
                 progress=sys.stderr.isatty(),
                 reference_tolerance=args.reference_chordal_tolerance, peer=args.peer)
    return 0
