"""Opening stages, with errors users can act on."""
import contextlib
import os
import pathlib
import sys
import tempfile

from pxr import Sdf, Tf, Usd

from .errors import EXIT_UNREADABLE, FurrowError
from .interrupts import run_abandoning


def open_stage(path) -> Usd.Stage:
    """Open a stage or raise FurrowError(exit 2) naming the file."""
    p = pathlib.Path(path)
    if not p.is_file():
        raise FurrowError("no such file" if not p.exists() else "not a file", file=str(path),
                          exit_code=EXIT_UNREADABLE)
    def _open():
        layer = Sdf.Layer.FindOrOpen(str(p))
        return Usd.Stage.Open(layer) if layer else None
    try:
        with _usd_warnings_silenced():
            stage = run_abandoning(_open)  # SIGINT/SIGTERM within 0.5 s, also here
    except Tf.ErrorException as e:
        raise FurrowError(f"cannot be parsed as USD ({_parser_message(e)})",
                          file=str(path), exit_code=EXIT_UNREADABLE) from None
    if stage is None:
        raise FurrowError("cannot be opened as USD", file=str(path), exit_code=EXIT_UNREADABLE)
    # Cycles of sublayers or references make no stage worth rendering; a
    # missing layer, reference or payload does (studio assets often lack one):
    # the scene delegate and `furrow validate` warn about those instead.
    errors = [e for e in stage.GetCompositionErrors() if "cycle" in str(e).lower()]
    if errors:
        more = f" (and {len(errors) - 1} more)" if len(errors) > 1 else ""
        raise FurrowError(f"cannot be composed: {' '.join(str(errors[0]).split())}{more}",
                          file=str(path), exit_code=EXIT_UNREADABLE)
    return stage


@contextlib.contextmanager
def _usd_warnings_silenced():
    """USD prints composition problems to stderr as multi-line warnings while
    a stage opens; furrow reports them itself, in one line, from
    GetCompositionErrors. So stderr (fd 2, where USD's C++ writes) goes to
    a scratch file for the duration."""
    sys.stderr.flush()
    saved = os.dup(2)
    try:
        with tempfile.TemporaryFile() as scratch:
            os.dup2(scratch.fileno(), 2)
            try:
                yield
            finally:
                os.dup2(saved, 2)
    finally:
        os.close(saved)


def _parser_message(err: Exception) -> str:
    """The useful tail of a USD parser error ('file:line:col: Expected ...')."""
    text = " ".join(str(err).split())
    tail = text.rsplit(" : ", 1)[-1].strip("' ")
    return tail or text
