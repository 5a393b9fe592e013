"""SIGINT and SIGTERM: stop within a fraction of a second, clean up, exit
128 + the signal number (130, 143).

The command line installs raise_on_signals() for the whole command, so
either signal raises Interrupted in the main thread: `with` blocks unwind
(OutputSet removes its temporaries) and cli.main returns the exit code.
Python runs signal handlers only in the main thread and only between
bytecodes, so a long core call runs in a worker thread (run_interruptible)
while the main thread waits in short joins: the handler raises there, and
the core is told to stop through its CancelToken (polled once per tile).
USD's stage open cannot be cancelled: it runs in a worker that an
interrupt abandons (run_abandoning).
"""
import contextlib
import signal
import threading

SIGNALS = (signal.SIGINT, signal.SIGTERM)


class Interrupted(BaseException):
    """A SIGINT or SIGTERM. A BaseException, as KeyboardInterrupt is, so that
    no `except Exception` handler swallows it."""

    def __init__(self, signum: int):
        super().__init__(signal.Signals(signum).name)
        self.signum = signum
        self.exit_code = 128 + signum


def _raise(signum, frame):
    raise Interrupted(signum)


@contextlib.contextmanager
def raise_on_signals():
    """SIGINT and SIGTERM raise Interrupted (SIGTERM's default action would
    end the process without removing temporaries)."""
    old = {s: signal.signal(s, _raise) for s in SIGNALS}
    try:
        yield
    finally:
        for s, handler in old.items():
            signal.signal(s, handler)


@contextlib.contextmanager
def deferred():
    """Hold SIGINT and SIGTERM back for the block (several renames that must
    happen together) and deliver them afterwards to the previous handlers.
    Blocking the signal mask is not enough: the kernel then delivers to
    another thread (TBB's), and Python still runs the handler in the main
    thread."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    pending = []
    old = {s: signal.signal(s, lambda signum, frame: pending.append(signum)) for s in SIGNALS}
    try:
        yield
    finally:
        for s, handler in old.items():
            signal.signal(s, handler)
        for signum in dict.fromkeys(pending):
            signal.raise_signal(signum)


def _in_worker(call, stop):
    """call() in a daemon worker thread while the main thread waits in short
    joins, so that a signal handler runs (and raises) between them; any
    exception in the main thread meanwhile calls stop(worker) before it
    propagates. The worker's result or exception is the caller's."""
    result = {}

    def work():
        try:
            result["value"] = call()
        except BaseException as e:  # handed to the main thread below
            result["error"] = e

    worker = threading.Thread(target=work, name="furrow-core", daemon=True)
    worker.start()
    try:
        while worker.is_alive():
            worker.join(0.02)  # the signal handler runs (and raises) between joins
    finally:
        if worker.is_alive():
            stop(worker)
    if "error" in result:
        raise result["error"]
    return result["value"]


def run_interruptible(core_call, *args, **kwargs):
    """core_call(*args, cancel=token, **kwargs) in a worker thread (it must
    release the GIL), returning its result. Any exception in the main thread
    while it runs (Interrupted, KeyboardInterrupt) cancels the token and waits
    for the core to return before propagating."""
    from . import _core  # loaded by the commands that render only (it takes ~0.3 s)
    token = _core.CancelToken()
    if threading.current_thread() is not threading.main_thread():
        return core_call(*args, cancel=token, **kwargs)  # signals cannot reach this thread
    def stop(worker):
        token.cancel()
        worker.join()
    return _in_worker(lambda: core_call(*args, cancel=token, **kwargs), stop)


def run_abandoning(call, *args):
    """call(*args) for a long library call that releases the GIL but cannot
    be cancelled (USD opening a stage of 10^6 prims takes seconds): in a
    worker thread, so that an interrupt propagates at once. The worker is
    left behind, a daemon that dies with the process (an interrupted command
    exits through os._exit, cli.run); it only ever reads."""
    if threading.current_thread() is not threading.main_thread():
        return call(*args)
    return _in_worker(lambda: call(*args), lambda worker: None)
