"""Input size limits: groove data beyond them is refused with a clear error
before it can exhaust memory. Each limit is an environment variable."""
import os
from dataclasses import dataclass

from ..errors import FurrowError

_VARS = {
    "profile_points": ("FURROW_MAX_PROFILE_POINTS", 10_000),
    "path_vertices": ("FURROW_MAX_PATH_VERTICES", 10_000_000),
    "paths_per_set": ("FURROW_MAX_PATHS_PER_SET", 1_000_000),
}


@dataclass(frozen=True)
class Limits:
    profile_points: int
    path_vertices: int
    paths_per_set: int

    @classmethod
    def from_env(cls) -> "Limits":
        values = {}
        for field, (var, default) in _VARS.items():
            text = os.environ.get(var, "")
            try:
                values[field] = int(text) if text else default
            except ValueError:
                raise FurrowError(f"environment variable {var}={text!r} is not an integer") \
                    from None
        return cls(**values)

    def check(self, field: str, size: int, prim, prop: str) -> None:
        limit = getattr(self, field)
        if size > limit:
            var = _VARS[field][0]
            raise FurrowError(f"{size} entries exceed the limit of {limit} (raise {var} to allow "
                              "more)", prim=str(prim.GetPath()), prop=prop)
