"""Array attributes of USD prims as numpy arrays (shared by validation and
the scene delegate, so both read groove data the same way)."""
import numpy as np
from pxr import Usd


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
