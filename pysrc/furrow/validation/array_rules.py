"""Checks of a GrooveSet's procedural array (groove:array:*, docs/grooves.md).

A set with an authored groove:array:count draws its one template path
count times, copy k translated by (phase + k * pitch) along the unit
direction. The copies are paths to the renderer: their number is bounded by
the same limits as authored paths (FURROW_MAX_PATHS_PER_SET,
FURROW_MAX_PATH_VERTICES) and their per-copy storage by the memory limit
(resources.MemoryBudget). NaN and infinity in groove:array:scales are left
to furrow:FiniteValues, as for every float array.
"""
import math

import numpy as np
from pxr import Usd

from ..delegate.limits import Limits
from ..resources import BYTES_PER_ARRAY_COPY, format_bytes, memory_limit
from .checks import array_length, index_range, name_entries, plural, read_array, show, target_count
from .finding import Finding

COUNT, PITCH = "groove:array:count", "groove:array:pitch"
DIRECTION, PHASE = "groove:array:direction", "groove:array:phase"
SCALES, PROFILES = "groove:array:scales", "groove:array:profileIndices"


def array_count(prim: Usd.Prim):
    """The authored groove:array:count, or None for a set of explicit paths."""
    attr = prim.GetAttribute(COUNT)
    return attr.Get() if attr and attr.HasAuthoredValue() else None


def _valid_count(prim: Usd.Prim):
    count = array_count(prim)
    return count if count is not None and count >= 1 else None


def check_count(prim: Usd.Prim) -> list[Finding]:
    """count >= 1, and its copies within what the renderer accepts."""
    count = array_count(prim)
    if count is None:
        return []
    if count < 1:
        return [Finding(COUNT, f"is {count}; an array has at least 1 copy "
                               "(unauthor it for a set of explicit paths)")]
    limits, findings = Limits.from_env(), []
    vertices = count * array_length(prim, "points")
    for size, limit, what, var in (
            (count, limits.paths_per_set, "copies (paths)", "FURROW_MAX_PATHS_PER_SET"),
            (vertices, limits.path_vertices, "path vertices once expanded",
             "FURROW_MAX_PATH_VERTICES")):
        if size > limit:
            findings.append(Finding(COUNT, f"makes {size} {what}, over the limit of {limit} "
                                           f"that furrow render accepts (raise {var})"))
    limit, source = memory_limit()
    if count * BYTES_PER_ARRAY_COPY > limit:
        findings.append(Finding(COUNT, f"needs an estimated "
                                       f"{format_bytes(count * BYTES_PER_ARRAY_COPY)}, over "
                                       f"the memory limit of {format_bytes(limit)} ({source})"))
    return findings


def check_template(prim: Usd.Prim) -> list[Finding]:
    """An array's set holds exactly one (template) path."""
    if array_count(prim) is None:
        return []
    paths = array_length(prim, "curveVertexCounts")
    if paths == 1:
        return []
    return [Finding("curveVertexCounts", f"has {plural(paths, 'path')}; an array set "
                                         "holds exactly 1 template path")]


def check_placement(prim: Usd.Prim) -> list[Finding]:
    """pitch finite > 0, direction finite and non-zero, phase finite."""
    if array_count(prim) is None:
        return []
    findings = []
    pitch = prim.GetAttribute(PITCH).Get()
    if not (pitch is not None and math.isfinite(pitch) and pitch > 0):
        findings.append(Finding(PITCH, f"is {show(pitch)}; it must be finite and > 0 (UV units)"))
    direction = prim.GetAttribute(DIRECTION).Get()
    d = np.array(direction if direction is not None else (0, 0), np.float64)
    if not (np.isfinite(d).all() and np.hypot(*d) > 0):
        findings.append(Finding(DIRECTION, f"is {show(d)}; it must be finite and non-zero"))
    phase = prim.GetAttribute(PHASE).Get()
    if not (phase is not None and math.isfinite(phase)):
        findings.append(Finding(PHASE, f"is {show(phase)}; it must be finite (UV units)"))
    return findings


def _per_copy_length(name: str, values: np.ndarray, count: int) -> list[Finding]:
    if len(values) in (0, count):
        return []
    return [Finding(name, f"has {plural(len(values), 'entry', 'entries')}; expected 0 or "
                          f"one per copy ({count})")]


def check_per_copy(prim: Usd.Prim) -> list[Finding]:
    """scales and profileIndices: empty or one entry per copy, scales >= 0,
    indices into profiles."""
    count = _valid_count(prim)
    if count is None:
        return []  # no array, or a bad count (furrow:ArrayCount)
    scales = read_array(prim, SCALES, np.float64)
    findings = _per_copy_length(SCALES, scales, count)
    negative = np.isfinite(scales) & (scales < 0)
    if negative.any():
        findings.append(Finding(SCALES, "negative at " + name_entries(scales, negative, SCALES)))
    indices = read_array(prim, PROFILES, np.int64)
    findings += _per_copy_length(PROFILES, indices, count)
    profiles = target_count(prim, "profiles")
    if profiles:  # without targets furrow:ProfilesPresent reports the set
        findings += index_range(PROFILES, indices, 0, profiles, "profiles")
    return findings
