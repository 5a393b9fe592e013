"""Shared building blocks of the rules: reading arrays and naming offenders.

Every helper works on whole numpy arrays (no Python loops over vertices), so
a rule stays fast on stages with millions of path vertices.
"""
import numpy as np
from pxr import Usd

from .finding import Finding

_SHOWN = 3  # offending entries named in a message; the rest are counted


def read_array(prim: Usd.Prim, name: str, dtype, width: int = 1) -> np.ndarray:
    """The default-time value of attribute `name` as a numpy array.

    Unauthored or absent attributes read as empty. `width` > 1 gives an
    (n, width) array for tuple types such as float2[].
    """
    value = prim.GetAttribute(name).Get()
    values = np.asarray([] if value is None else value, dtype=dtype)
    return values.reshape(-1, width) if width > 1 else values.reshape(-1)


def array_length(prim: Usd.Prim, name: str) -> int:
    """Number of entries of array attribute `name` (0 when unauthored)."""
    value = prim.GetAttribute(name).Get()
    return 0 if value is None else len(value)


def name_entries(mask: np.ndarray, label: str) -> str:
    """'label[i], label[j] and 5 more' for the True entries of `mask`."""
    (indices,) = np.nonzero(mask)
    names = ", ".join(f"{label}[{i}]" for i in indices[:_SHOWN])
    rest = len(indices) - _SHOWN
    return names + (f" and {rest} more" if rest > 0 else "")


def non_finite(prim: Usd.Prim, name: str, width: int) -> list[Finding]:
    """A finding when float array `name` holds NaN or infinite values."""
    values = read_array(prim, name, np.float64, width)
    bad = ~np.isfinite(values).reshape(len(values), -1).all(axis=1)
    if not bad.any():
        return []
    return [Finding(name, f"{int(bad.sum())} non-finite value(s) at "
                          f"{name_entries(bad, name)}")]


def index_range(name: str, indices: np.ndarray, low: int, count: int,
                of: str) -> list[Finding]:
    """A finding when `indices` (attribute `name`) leave [low, count).

    `of` names the relationship the indices address, e.g. "materials".
    """
    bad = (indices < low) | (indices >= count)
    if not bad.any():
        return []
    return [Finding(name, f"{name_entries(bad, name)} not in [{low}, {count}):"
                          f" {of} has {count} target(s)")]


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
