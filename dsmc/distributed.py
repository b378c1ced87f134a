"""Dask distributed for replicas and campaign points (optional extra ``[distributed]``).

`dsmc.run(..., executor=client)` accepts a `distributed.Client` directly; `client_for`
makes one from a command-line ``--scheduler`` value.  Tasks carry fixed keys
(settings hash + replica index) and deterministic seeds, so a task dask reruns after losing a
worker gives the same numbers, and the parent stores each replica once, as it arrives.
"""
from __future__ import annotations

import contextlib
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


@contextlib.contextmanager
def client_for(scheduler: str, workers: int = 2):
    """A Client: scheduler 'local' starts a LocalCluster of `workers` single-threaded
    processes (closed on exit); anything else is the address of a running scheduler."""
    distributed = _import()
    if not isinstance(scheduler, str) or not scheduler:
        raise ValueError(f"scheduler must be 'local' or a scheduler address, got {scheduler!r}")
    if scheduler == "local":
        cluster = distributed.LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                           dashboard_address=None)
        client = distributed.Client(cluster)
        try:
            yield client
        finally:
            client.close()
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
