"""furrow bench filters: how much of the box filter's moire each pixel
filter removes, and at what cost.

The far rows of the stage (the ROWS rows below the first fully covered row:
where grooves are finest in the image) are rendered at spp 1 with each
filter, and once, as the exact reference, at SUPERSAMPLE times the
resolution with the box (the groove kernel integrates each fine pixel
exactly). From the reference, each filter's exact image is its 2-D weight
integrated over the fine pixels around each pixel centre (the profile's
exact cdf differences); its spectrum over the region (mean removed,
mirror-extended so the region's borders add no edges) gives the share of
the energy above the pixel Nyquist frequency (0.5 cycles per pixel in x or
y), which sampling folds back as moire. Each render's aliasing energy is
then measured against the reference's alias-free image (the filter's exact
image low-passed at Nyquist, then sampled): the energy of their
difference over the alias-free image's variance. render_seconds are of
whole-image renders in this one run, one after another.
"""
import argparse
import time

import numpy as np

from .contract import integer
from .errors import FurrowError
from .interrupts import run_interruptible
from .outputs import publish_json
from .pixel_filter import FILTERS, parse_filter
from .stage_io import open_stage

LUMA = np.array([0.2126, 0.7152, 0.0722])


def _luma(rgba):
    return np.asarray(rgba[..., :3], np.float64) @ LUMA


def _cell_weights(name, width, m):
    """The filter's exact mass over each fine pixel of one axis around a
    pixel centre (a fine-pixel boundary: m is even), fine pixel k of
    [-r m, r m) covering offsets [k, k + 1) / m pixels."""
    from . import _core
    n = int(round(width / 2 * m))
    if abs(n - width / 2 * m) > 1e-9:
        raise FurrowError(f"filter width {width:g} x supersample {m} is not a whole number of "
                          "fine pixels per radius")
    edges = np.arange(-n, n + 1) / n
    cdf = _core.kernel.filter_profile(name, width, edges)[1]
    return np.diff(cdf), n


def _filtered(fine, weights, n):
    """sum_k w_k fine[p + k] along both axes, at every fine-pixel boundary p
    with the whole support inside (rows and columns shrink by 2 n)."""
    out = fine
    for axis in (0, 1):
        size = out.shape[axis] - 2 * n
        acc = np.zeros(out.shape[:axis] + (size,) + out.shape[axis + 1:])
        for k, w in enumerate(weights):
            acc += w * np.take(out, np.arange(k, k + size), axis=axis)
        out = acc
    return out


def _mirror_spectrum(img):
    """Power spectrum of the mean-removed image extended by its mirror
    images (periodic without border jumps) and the frequencies in cycles
    per sample along rows and columns."""
    x = img - img.mean()
    ext = np.block([[x, x[:, ::-1]], [x[::-1, :], x[::-1, ::-1]]])
    spec = np.fft.fft2(ext)
    fy = np.fft.fftfreq(ext.shape[0])[:, None]
    fx = np.fft.fftfreq(ext.shape[1])[None, :]
    return spec, fy, fx


def _low_passed(img, nyquist):
    """img with every frequency above `nyquist` (cycles per sample, either
    axis) removed, on the mirror extension."""
    spec, fy, fx = _mirror_spectrum(img)
    spec[(np.abs(fy) > nyquist) | (np.abs(fx) > nyquist)] = 0
    return np.real(np.fft.ifft2(spec))[:img.shape[0], :img.shape[1]] + img.mean()


def filters_bench(stage_path, res, m=4, rows=48, threads=0, filters=None) -> dict:
    from . import _core
    from .delegate import SceneDelegate
    if m % 2:
        raise FurrowError("--supersample must be even (pixel centres on fine-pixel boundaries)")
    filters = filters or [(name, width) for name, width in FILTERS.items()]
    W, H = res
    coarse = SceneDelegate(open_stage(stage_path)).translate(resolution=res)
    renders = {}
    for name, width in filters:
        img, st = run_interruptible(_core.render, coarse.core, W, H, threads=threads,
                                    filter=name, filter_width=width)
        renders[(name, width)] = (img, st["render_seconds"])
    alpha = renders[filters[0]][0][..., 3]
    full = np.flatnonzero((alpha >= 1.0).all(axis=1))
    if not len(full):
        raise FurrowError("no image row is fully covered: no far rows to measure",
                          file=str(stage_path))
    y0 = int(full[0])
    y1 = min(H, y0 + rows)
    pad = int(np.ceil(max(w for _, w in filters) / 2)) * m
    fy0, fy1 = max(0, y0 * m - pad), min(H * m, y1 * m + pad)
    fine_scene = SceneDelegate(open_stage(stage_path)).translate(resolution=(W * m, H * m))
    t0 = time.perf_counter()
    fine_img, fine_stats = run_interruptible(_core.render, fine_scene.core, W * m, H * m,
                                             threads=threads, region=(0, fy0, W * m, fy1))
    fine = _luma(fine_img)
    table = []
    for name, width in filters:
        weights, n = _cell_weights(name, width, m)
        exact = _filtered(fine, weights, n)  # at fine boundaries from (fy0 + n, n)
        # Pixel (x, y)'s centre is the boundary (m x + m / 2, m y + m / 2).
        xs = np.arange(W) * m + m // 2 - n
        ys = np.arange(y0, y1) * m + m // 2 - n - fy0
        ok_x = (xs >= 0) & (xs < exact.shape[1])
        ok_y = (ys >= 0) & (ys < exact.shape[0])
        if not ok_y.all():
            raise FurrowError("the far rows are too close to the image border for the filters")
        cols = xs[ok_x]
        spec, sfy, sfx = _mirror_spectrum(exact)
        power = np.abs(spec) ** 2
        above = (np.abs(sfy) > 0.5 / m) | (np.abs(sfx) > 0.5 / m)
        ref_alias = float(power[above].sum() / power.sum())
        alias_free = _low_passed(exact, 0.5 / m)[np.ix_(ys, cols)]
        exact_px = exact[np.ix_(ys, cols)]
        img, seconds = renders[(name, width)]
        got = _luma(img)[y0:y1][:, ok_x]
        var = float(np.var(alias_free))
        table.append({
            "filter": name, "width": width, "render_seconds": seconds,
            "reference_energy_above_nyquist": ref_alias,
            "render_alias_energy": float(np.mean((got - alias_free) ** 2)) / var,
            "reference_alias_energy": float(np.mean((exact_px - alias_free) ** 2)) / var,
            "render_vs_reference_rel_rmse": float(np.sqrt(np.mean((got - exact_px) ** 2)) /
                                                  np.sqrt(np.mean(exact_px ** 2))),
        })
    box = next((r for r in table if r["filter"] == "box"), table[0])
    for r in table:
        r["alias_removed_vs_box"] = 1.0 - r["render_alias_energy"] / box["render_alias_energy"]
        r["cost_vs_box"] = r["render_seconds"] / box["render_seconds"]
    return {
        "stage": str(stage_path), "resolution": [W, H], "far_rows": [y0, y1],
        "supersample": m, "reference_render_seconds": fine_stats["render_seconds"],
        "threads": fine_stats["threads"], "filters": table,
        "measured_at": time.strftime("%Y-%m-%d %H:%M:%S"),
        "seconds_total": time.perf_counter() - t0,
    }


def format_table(r: dict) -> str:
    lines = [f"{r['stage']} {r['resolution'][0]}x{r['resolution'][1]}, far rows "
             f"{r['far_rows'][0]}-{r['far_rows'][1]}, reference {r['supersample']}x "
             f"({r['reference_render_seconds']:.2f} s), {r['threads']} threads",
             f"{'filter':>18} {'above Nyq (ref)':>15} {'alias (ref)':>11} {'alias (render)':>14}"
             f" {'removed':>8} {'vs ref':>8} {'seconds':>8} {'cost':>6}"]
    for t in r["filters"]:
        lines.append(f"{t['filter'] + ':' + format(t['width'], 'g'):>18} "
                     f"{t['reference_energy_above_nyquist']:>15.4f} "
                     f"{t['reference_alias_energy']:>11.4f} {t['render_alias_energy']:>14.4f} "
                     f"{t['alias_removed_vs_box']:>8.1%} "
                     f"{t['render_vs_reference_rel_rmse']:>8.4f} {t['render_seconds']:>8.3f} "
                     f"{t['cost_vs_box']:>5.2f}x")
    return "\n".join(lines)


def _run_filters(args) -> int:
    try:
        filters = [parse_filter(f) for f in args.filters] if args.filters else None
    except ValueError as e:
        raise FurrowError(f"--filters: {e}") from None
    r = filters_bench(args.stage, tuple(args.res), args.supersample, args.rows, args.threads,
                      filters)
    if args.out:  # the figures first: the table is their summary
        publish_json(args.out, r)
    print(format_table(r))
    return 0


def add_filters_parser(kinds):
    p = kinds.add_parser("filters", help="moire removed by each pixel filter, and its cost",
                         description=__doc__,
                         formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("stage", metavar="STAGE", help="USD stage with grooved surfaces "
                   "(stages/fig14.usda)")
    p.add_argument("--out", metavar="FILE.json", help="also write the figures as JSON")
    p.add_argument("--res", nargs=2, type=integer(8, 8192), default=(640, 360),
                   metavar=("W", "H"), help="resolution in pixels (default 640 360)")
    p.add_argument("--supersample", type=integer(2, 16), default=4, metavar="M",
                   help="the reference's resolution factor, even (default 4)")
    p.add_argument("--rows", type=integer(4, 4096), default=48,
                   help="far rows measured, in pixels (default 48)")
    p.add_argument("--threads", type=integer(0, 1024), default=0,
                   help="worker threads (default 0: all cores)")
    p.add_argument("--filters", nargs="+", metavar="NAME[:WIDTH]",
                   help="the filters compared, as render --filter takes them (default: box, "
                   "tent, gaussian and blackman-harris at their default widths); the first "
                   "renders' coverage finds the far rows, box is the baseline when present")
    p.set_defaults(func=_run_filters)
