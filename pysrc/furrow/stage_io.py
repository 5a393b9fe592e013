"""Opening stages, with errors users can act on."""
import pathlib

from pxr import Sdf, Tf, Usd

from .errors import EXIT_UNREADABLE, FurrowError


def open_stage(path) -> Usd.Stage:
    """Open a stage or raise FurrowError(exit 2) naming the file."""
    p = pathlib.Path(path)
    if not p.is_file():
        raise FurrowError("no such file" if not p.exists() else "not a file", file=str(path),
                          exit_code=EXIT_UNREADABLE)
    try:
        layer = Sdf.Layer.FindOrOpen(str(p))
        stage = Usd.Stage.Open(layer) if layer else None
    except Tf.ErrorException as e:
        raise FurrowError(f"cannot be parsed as USD ({_parser_message(e)})",
                          file=str(path), exit_code=EXIT_UNREADABLE) from None
    if stage is None:
        raise FurrowError("cannot be opened as USD", file=str(path), exit_code=EXIT_UNREADABLE)
    return stage


def _parser_message(err: Exception) -> str:
    """The useful tail of a USD parser error ('file:line:col: Expected ...')."""
    text = " ".join(str(err).split())
    tail = text.rsplit(" : ", 1)[-1].strip("' ")
    return tail or text
