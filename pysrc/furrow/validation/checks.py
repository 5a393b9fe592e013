"""Shared building blocks of the rules: reading arrays and naming offenders.

Every helper works on whole numpy arrays (no Python loops over vertices), so
a rule stays fast on stages with millions of path vertices.
"""
import numpy as np
from pxr import Usd

from ..usd_arrays import array_length, read_array  # noqa: F401 (re-exported for rules)
from .finding import Finding

_SHOWN = 3  # offending entries named in a message; the rest are counted


def name_entries(values: np.ndarray, mask: np.ndarray, label: str) -> str:
    """'label[i] = v, label[j] = w and 5 more' for the True entries of `mask`."""
    (indices,) = np.nonzero(mask)
    names = ", ".join(f"{label}[{i}] = {show(values[i])}" for i in indices[:_SHOWN])
    rest = len(indices) - _SHOWN
    return names + (f" and {rest} more" if rest > 0 else "")


def show(value) -> str:
    """A number, or a row of numbers as "(b, w)", in short %g form."""
    if np.ndim(value):
        return "(" + ", ".join(map(show, value)) + ")"
    return "unset" if value is None else f"{value:g}"


def plural(count: int, word: str, words: str = "") -> str:
    """'1 point', '3 points'; `words` is the plural when not word + 's'."""
    return f"{count} {word if count == 1 else words or word + 's'}"


def non_finite(prim: Usd.Prim, name: str, width: int) -> list[Finding]:
    """A finding when float array `name` holds NaN or infinite values."""
    values = read_array(prim, name, np.float64, width)
    bad = ~np.isfinite(values.reshape(-1, width)).all(axis=1)
    if not bad.any():
        return []
    return [Finding(name, f"{plural(int(bad.sum()), 'non-finite entry', 'non-finite entries')}: "
                          f"{name_entries(values, bad, name)}")]


def index_range(name: str, indices: np.ndarray, low: int, count: int,
                of: str) -> list[Finding]:
    """A finding when `indices` (attribute `name`) leave [low, count).

    `of` names the relationship the indices address, e.g. "materials".
    """
    bad = (indices < low) | (indices >= count)
    if not bad.any():
        return []
    return [Finding(name, f"{name_entries(indices, bad, name)} not in "
                          f"[{low}, {count}): {of} has {plural(count, 'target')}")]


def bad_targets(prim: Usd.Prim, rel_name: str, tf_type) -> list[Finding]:
    """One finding per target of `rel_name` that is missing or not a `tf_type`."""
    stage = prim.GetStage()
    type_name = Usd.SchemaRegistry.GetSchemaTypeName(tf_type)
    findings = []
    for path in prim.GetRelationship(rel_name).GetTargets():
        target = stage.GetPrimAtPath(path)
        if not target:
            findings.append(Finding(rel_name, f"target <{path}> does not exist"))
        elif not target.IsA(tf_type):
            kind = target.GetTypeName() or "untyped prim"
            findings.append(Finding(
                rel_name, f"target <{path}> is a {kind}, not a {type_name}"))
    return findings


def target_count(prim: Usd.Prim, rel_name: str) -> int:
    """How many targets relationship `rel_name` has."""
    return len(prim.GetRelationship(rel_name).GetTargets())
