"""What the two command lines (python -m dsmc, python -m dsmc.validation) share: signals,
warnings shown as one line, the version string."""
from __future__ import annotations

import os
import signal
import sys
import threading
import warnings
from pathlib import Path

import tracerdiff

from .engine import NumbaMissingWarning
from .runner import ENGINE_VERSION, SCHEME, VERSION

#: exit status after a signal, as a shell reports a process killed by it (128 + number)
_SIGNALLED: list[int] = []
#: a KeyboardInterrupt raised while the interpreter runs a finalizer is printed as "Exception
#: ignored" and lost (seen in CI: SIGINT during the ZipFile.__del__ of an np.load, and the run went
#: on to exit 0): the signal is sent again every REDELIVER_S seconds until the command has taken
#: one (`interrupted_status`)
REDELIVER_S = 0.5
_TAKEN = threading.Event()
#: ... and such a lost KeyboardInterrupt is not printed (its "Exception ignored" traceback came
#: out of dask's Future.__del__ in CI, around the run's one line): it is counted here instead
_LOST: list[str] = []


def _on_signal(signum, frame):
    if _TAKEN.is_set() or isinstance(sys.exc_info()[1], KeyboardInterrupt):
        return                    # taken, the run over, or one on its way (an except or finally block)
    _SIGNALLED.append(signum)
    if len(_SIGNALLED) == 1:
        threading.Thread(target=_redeliver, args=(signum,), daemon=True).start()
    raise KeyboardInterrupt       # → the run stops its workers and says what it kept


def _redeliver(signum):
    while not _TAKEN.wait(REDELIVER_S):
        os.kill(os.getpid(), signum)


def finished() -> None:
    """The run has returned: a signal now (or one sent again) has nothing left to stop."""
    _TAKEN.set()


def signalled() -> bool:
    """Whether a signal arrived (taken or lost in a finalizer)."""
    return bool(_SIGNALLED)


def _unraisable(args) -> None:
    """sys.unraisablehook: our own interrupt, raised in a finalizer and lost there, is counted
    (`_LOST`) and sent again (`_redeliver`), not printed; anything else as Python prints it."""
    if isinstance(args.exc_value, KeyboardInterrupt) and _SIGNALLED:
        _LOST.append(repr(args.object))
        return
    sys.__unraisablehook__(args)


def install_signal_handlers() -> None:
    """SIGTERM behaves like Ctrl-C: the run stops every worker and reports what is stored."""
    signal.signal(signal.SIGTERM, _on_signal)
    signal.signal(signal.SIGINT, _on_signal)
    sys.unraisablehook = _unraisable


def unwritable(path) -> str | None:
    """Why an output file could not be written at `path` (None: it can, or no path given)."""
    if not path:
        return None
    p = Path(path)
    if p.is_dir():
        return f"{p} is a directory"
    parent = p.parent
    if not parent.is_dir():
        return f"the directory {parent} does not exist"
    if not os.access(parent, os.W_OK) or (p.exists() and not os.access(p, os.W_OK)):
        return f"{p} is not writable"
    return None


def interrupted_status() -> int:
    """128 + the signal's number (SIGINT where none was recorded); the interrupt counts as taken."""
    _TAKEN.set()
    return 128 + (_SIGNALLED[-1] if _SIGNALLED else signal.SIGINT)


def show_warnings_as_lines(prog: str, quiet: bool) -> None:
    """Warnings as one 'prog: warning: …' line (no source line); with quiet, the notice that
    numba is missing is dropped (a stored file rejected is still said)."""
    def show(message, category, filename, lineno, file=None, line=None):
        (file or sys.stderr).write(f"{prog}: warning: {message}\n")

    warnings.showwarning = show
    if quiet:
        warnings.filterwarnings("ignore", category=NumbaMissingWarning)


def version_string(prog: str) -> str:
    """What `--version` prints: the package version (tracerdiff.__version__, from its metadata),
    then the DSMC scheme and engine version that a stored replica records."""
    return f"{prog} {tracerdiff.__version__} (dsmc {VERSION}, engine {ENGINE_VERSION}, scheme {SCHEME})"

