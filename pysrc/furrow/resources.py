"""Memory limits: estimate before allocating, refuse in one line.

Render and author add up what their big allocations will need (image
buffers, groove grids, mesh geometry, authored layers) in a MemoryBudget
before making them, and refuse with the estimate when the sum exceeds the
limit: FURROW_MAX_MEMORY (bytes, or with a K/M/G/T suffix, powers of 1024),
else half the physical memory, and never more than the process's own
RLIMIT_AS / RLIMIT_DATA (so a render under `ulimit -v` refuses cleanly
instead of dying in std::bad_alloc). The estimates are per-item costs
measured on this implementation (bytes per pixel, per grid cell, per
triangle, per authored path vertex), not the exact peak.
"""
import math
import os
import resource

from .errors import FurrowError

ENV = "FURROW_MAX_MEMORY"
_SUFFIX = {"": 1, "K": 2 ** 10, "M": 2 ** 20, "G": 2 ** 30, "T": 2 ** 40}

# Bytes per pixel of a render: the core's float RGBA (16), its numpy copy
# (16), the coverage-edge centre ids (4), the PNG's 8-bit copy (3) and
# OpenImageIO's EXR scanline conversion (16).
BYTES_PER_PIXEL = 55
# A groove grid cell: CSR start and fill cursors (uint32 each).
BYTES_PER_GRID_CELL = 8
# A mesh face-vertex index through the delegate and the core (a triangle
# has 3): numpy fan and corner primvar temporaries, the core's copy and
# Embree's BVH.
BYTES_PER_FACE_VERTEX = 192
# A groove path vertex: the adapter's float64 arrays, the core's float32
# copy, its pieces and bounds.
BYTES_PER_PATH_VERTEX = 128
# A straight groove piece of the geometry method (cpp/src/geometry): its
# strips, cells and triangles in the builder and the core. Measured on the C++
# builder: 230-770 bytes a triangle at its peak (geometry.peak_bytes,
# docs/geometry.md) and 10 to 2 200 triangles a piece (figure 14: 14, a
# 448 x 448 tiled floor: 2 200), so 128 KB a piece stays a bound for all but
# the densest crossings.
BYTES_PER_GEOMETRY_PIECE = 128 * 1024
# A copy of a procedural groove array (groove:array:count) in the grooves
# method: its per-copy scale and profile (the adapter's float64 / int64 and
# the core's float32 / int32: 24) and every render thread's found-path stamp
# and slot (8 each; 40 for up to 5 threads). The geometry method expands the
# copies into paths and counts their vertices as BYTES_PER_PATH_VERTEX.
BYTES_PER_ARRAY_COPY = 64
# An authored groove path vertex: numpy pattern arrays, the Vt arrays and the
# layer's text while it is exported (measured ~150 on `author parallel`).
BYTES_PER_AUTHORED_VERTEX = 256


def format_bytes(n: float) -> str:
    for unit in ("bytes", "KB", "MB", "GB"):
        if n < 1024 or unit == "GB":
            return f"{n:.0f} {unit}" if unit == "bytes" else f"{n:.1f} {unit}"
        n /= 1024
    raise AssertionError


def _parse_size(text: str):
    """'4G' -> 4 * 2**30, '1500000000' -> 1500000000; None if malformed."""
    unit = text[-1].upper() if text[-1].isalpha() else ""
    if unit not in _SUFFIX:
        return None
    try:
        value = float(text[:len(text) - len(unit)]) * _SUFFIX[unit]
    except ValueError:
        return None
    return int(value) if math.isfinite(value) and value >= 1 else None


def memory_limit() -> tuple:
    """(bytes, where the limit comes from) for this process."""
    text = os.environ.get(ENV, "").strip()
    if text:
        value = _parse_size(text)
        if value is None:
            raise FurrowError(f"environment variable {ENV}={text!r} is not a positive size "
                              "(bytes, or a number with K, M, G or T)")
        return value, ENV
    physical = os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    limit, source = physical // 2, f"half the physical memory; set {ENV} to change"
    for rlim in (resource.RLIMIT_AS, resource.RLIMIT_DATA):
        soft = resource.getrlimit(rlim)[0]
        if soft != resource.RLIM_INFINITY and soft * 3 // 4 < limit:
            # The interpreter, USD and the libraries take the rest.
            limit, source = soft * 3 // 4, f"3/4 of the process's memory rlimit; set {ENV}"
    return limit, source


class MemoryBudget:
    """Adds up estimated allocations; add() refuses the one that goes over."""

    def __init__(self):
        self.limit, self.source = memory_limit()
        self.total = 0

    def add(self, nbytes: float, what: str, **where) -> None:
        """Count `nbytes` for `what` (e.g. "60000x60000 image buffers"); raise
        FurrowError(exit 1) naming where (file, prim, prop) when over."""
        self.total += nbytes
        if self.total > self.limit:
            raise FurrowError(f"estimated memory {format_bytes(nbytes)} for {what}"
                              + (f" ({format_bytes(self.total)} with what came before)"
                                 if self.total > 1.01 * nbytes else "")
                              + f" exceeds the memory limit of {format_bytes(self.limit)} "
                              f"({self.source})", **where)
