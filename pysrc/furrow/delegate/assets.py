"""Asset paths the C++ core can open: OpenImageIO reads files, so assets
inside packages (a .usdz's "pkg.usdz[tex.png]") or served by another Ar
resolver are copied once to a temporary folder removed at exit."""
import atexit
import os
import shutil
import tempfile

from pxr import Ar

_copies = {}
_folder = None


def local_file(resolved: str) -> str:
    """A file system path with the asset's bytes, or '' when it cannot be read."""
    if not resolved:
        return ""
    if os.path.isfile(resolved):
        return resolved
    if resolved in _copies:
        return _copies[resolved]
    asset = Ar.GetResolver().OpenAsset(Ar.ResolvedPath(resolved))
    if asset is None:
        return ""
    global _folder
    if _folder is None:
        _folder = tempfile.mkdtemp(prefix="furrow-assets-")
        atexit.register(shutil.rmtree, _folder, True)
    inner = resolved.rsplit("[", 1)[-1].rstrip("]")
    path = os.path.join(_folder, f"{len(_copies)}-{os.path.basename(inner)}")
    with open(path, "wb") as f:
        f.write(bytes(asset.GetBuffer()))
    _copies[resolved] = path
    return path
