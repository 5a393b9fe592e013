"""Output files of one command, published together or not at all.

OutputSet checks every output before any work (extension, folder, write
permission: it creates each one's hidden temporary at once, which is the
only reliable permission test), the command writes into the temporaries,
and publish() renames them all into place with SIGINT/SIGTERM held back
(interrupts.deferred), so an interrupt leaves either every new file or none. Leaving the `with` block any
other way (an error, an interrupt) removes every temporary; existing files
at the output paths are never touched until publish().

Temporaries are `.NAME.PID-RANDOM.tmpEXT` in the output's own folder: hidden
(a `*.exr` glob does not pick them up), on the same file system (so the
rename is atomic), and keeping the extension (OpenImageIO picks the format
from it). They are created with mode 0666 minus the umask, as any new file.
"""
import os
import pathlib
import uuid

from .errors import EXIT_UNREADABLE, FurrowError
from .interrupts import deferred


class OutputSet:
    """outputs: {path: allowed extensions (lower case, with the dot)}."""

    def __init__(self, outputs: dict):
        self._temporaries = {}
        seen = {}
        for path, extensions in outputs.items():
            p = pathlib.Path(path)
            if p.is_dir():
                raise FurrowError("is a folder, not a file name", file=str(path),
                                  exit_code=EXIT_UNREADABLE)
            if p.suffix.lower() not in extensions:
                raise FurrowError(f"unsupported file extension '{p.suffix}' (use "
                                  f"{' or '.join(sorted(extensions))})", file=str(path))
            key = os.path.realpath(p)
            if key in seen:
                raise FurrowError(f"is given twice (also as {seen[key]})", file=str(path))
            seen[key] = str(path)
        try:
            for path in outputs:
                self._temporaries[str(path)] = _create_temporary(pathlib.Path(path))
        except BaseException:
            self.discard()
            raise

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.discard()  # after publish() there is nothing left to remove
        return False

    def temporary(self, path) -> str:
        """Where to write output `path` until publish()."""
        return self._temporaries[str(path)]

    def publish(self) -> None:
        """Rename every temporary over its output, with SIGINT and SIGTERM held
        back until all are in place (they are then delivered as usual)."""
        with deferred():
            while self._temporaries:
                path, tmp = next(iter(self._temporaries.items()))
                try:
                    os.replace(tmp, path)
                except OSError as e:
                    raise FurrowError(f"cannot be written ({e.strerror})", file=path,
                                      exit_code=EXIT_UNREADABLE) from None
                del self._temporaries[path]

    def discard(self) -> None:
        """Remove every temporary not yet published."""
        for tmp in self._temporaries.values():
            try:
                os.unlink(tmp)
            except FileNotFoundError:
                pass
        self._temporaries.clear()


def _create_temporary(path: pathlib.Path) -> str:
    folder = path.parent
    if not folder.is_dir():
        raise FurrowError("output folder does not exist" if not folder.exists() else
                          "output folder is not a folder", file=str(path),
                          exit_code=EXIT_UNREADABLE)
    tmp = folder / f".{path.stem}.{os.getpid()}-{uuid.uuid4().hex[:8]}.tmp{path.suffix}"
    try:
        os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
    except OSError as e:
        raise FurrowError(f"cannot be written in its folder ({e.strerror})", file=str(path),
                          exit_code=EXIT_UNREADABLE) from None
    return str(tmp)


IMAGE_EXTENSIONS = frozenset({".exr", ".png"})


def write_json(path, data) -> None:
    """Write `data` as indented JSON to exactly `path` (an OutputSet temporary)."""
    import json
    with open(path, "w") as f:
        json.dump(data, f, indent=2, sort_keys=True)
        f.write("\n")


def publish_json(path, data) -> None:
    """Write one .json file atomically."""
    with OutputSet({path: {".json"}}) as out:
        write_json(out.temporary(path), data)
        out.publish()


def publish_image(path, image) -> None:
    """Write one .exr/.png image atomically (rgba float array (H, W, 4))."""
    from . import _core
    with OutputSet({path: IMAGE_EXTENSIONS}) as out:
        _core.write_image(out.temporary(path), image)
        out.publish()
