"""Dask distributed for replicas and campaign points (optional extra ``[distributed]``).

`dsmc.run(..., executor=client)` accepts a `distributed.Client` directly; `client_for`
makes one from a command-line ``--scheduler`` value.  Tasks carry fixed keys
(settings hash + replica index) and deterministic seeds, so a task dask reruns after losing a
worker gives the same numbers, and the parent stores each replica once, as it arrives.
"""
from __future__ import annotations

import contextlib
import logging
import socket


def _import():
    try:
        import distributed
    except ImportError as exc:
        raise ValueError("scheduler: dask distributed is not installed; "
                         "pip install 'tracerdiff[distributed]'") from exc
    return distributed


def check_address(scheduler: str, timeout: float = 5.0) -> None:
    """ValueError naming `scheduler` unless it is 'local' or a TCP address that accepts a
    connection now — checked before any work starts, so a typo fails in seconds with one line
    rather than after dask's 30 s connection timeout with a traceback."""
    if not isinstance(scheduler, str) or not scheduler:
        raise ValueError(f"scheduler must be 'local' or a scheduler address, got {scheduler!r}")
    _import()
    if scheduler == "local":
        return
    from distributed.comm.addressing import parse_address, parse_host_port
    try:
        proto, loc = parse_address(scheduler)
        if proto not in ("tcp", "tls"):
            return                      # inproc, ucx …: left to dask
        host, port = parse_host_port(loc)
    except (ValueError, TypeError) as exc:
        raise ValueError(f"scheduler: {scheduler!r} is not a scheduler address ({exc})") from None
    try:
        with socket.create_connection((host, int(port)), timeout=timeout):
            pass
    except socket.gaierror as exc:
        raise ValueError(f"scheduler: cannot resolve host {host!r} of {scheduler!r} ({exc.strerror})") from None
    except OSError as exc:
        why = exc.strerror or type(exc).__name__
        raise ValueError(f"scheduler: nothing answers at {scheduler!r} ({why})") from None


def _ignore_sigint_plugin(distributed):
    """A worker plugin by which the worker processes ignore SIGINT.  Why: Ctrl-C goes to the
    whole process group; the run's own process stops the cluster and says what it kept, while
    each worker of a LocalCluster would otherwise print a KeyboardInterrupt traceback.
    Registered with the scheduler, so workers the nanny restarts get it too.  (Defined here
    because dask is optional; cloudpickle sends the class by value.)"""

    class IgnoreSigint(distributed.WorkerPlugin):
        name = "dsmc-ignore-sigint"

        def setup(self, worker):
            import signal as _signal
            import threading
            if threading.current_thread() is threading.main_thread():
                _signal.signal(_signal.SIGINT, _signal.SIG_IGN)

    return IgnoreSigint()


@contextlib.contextmanager
def client_for(scheduler: str, workers: int = 2):
    """A Client: scheduler 'local' starts a LocalCluster of `workers` single-threaded
    processes (closed on exit); anything else is the address of a running scheduler."""
    distributed = _import()
    if not isinstance(scheduler, str) or not scheduler:
        raise ValueError(f"scheduler must be 'local' or a scheduler address, got {scheduler!r}")
    if scheduler == "local":
        # its workers log at ERROR only: a run stopped by a signal cancels their tasks and kills
        # them, which dask reports as warnings that say nothing the run's own message does not
        # (no dashboard; the scheduler's HTTP server on a free port, not 8787, which another
        # cluster may hold: dask would print a warning about it)
        cluster = distributed.LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                           dashboard_address=None, scheduler_kwargs={"dashboard_address": ":0"},
                                           silence_logs=logging.ERROR)
        try:
            client = distributed.Client(cluster)
            try:
                client.register_plugin(_ignore_sigint_plugin(distributed))
                yield client
            finally:
                client.close()
        finally:
            cluster.close()
    else:
        check_address(scheduler)
        try:
            client = distributed.Client(scheduler, timeout="10s")
        except (OSError, TimeoutError) as exc:
            raise ValueError(f"scheduler: cannot connect to {scheduler!r} ({exc})") from None
        try:
            yield client
        finally:
            client.close()
