"""Array attributes of USD prims as numpy arrays (shared by validation and
the scene delegate, so both read groove data the same way)."""
import numpy as np
from pxr import Usd


def read_array(prim: Usd.Prim, name: str, dtype, width: int = 1,
               time=Usd.TimeCode.Default()) -> np.ndarray:
    """The value of attribute `name` at `time` as a numpy array (the default
    time code: the default value, else the earliest time sample).

    Unauthored or absent attributes read as empty. `width` > 1 gives an
    (n, width) array for tuple types such as float2[].
    """
    value = prim.GetAttribute(name).Get(time)
    values = np.asarray([] if value is None else value, dtype=dtype)
    return values.reshape(-1, width) if width > 1 else values.reshape(-1)


def array_length(prim: Usd.Prim, name: str, time=Usd.TimeCode.Default()) -> int:
    """Number of entries of array attribute `name` at `time` (0 when unauthored)."""
    value = prim.GetAttribute(name).Get(time)
    return 0 if value is None else len(value)
