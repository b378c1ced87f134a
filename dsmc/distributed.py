"""Dask distributed for replicas and campaign points (optional extra ``[distributed]``).

`dsmc.run(..., executor=client)` accepts a `distributed.Client` directly; `client_for`
makes one from a command-line ``--scheduler`` value.  Tasks carry fixed keys
(settings hash + replica index) and deterministic seeds, so a task dask reruns after losing a
worker gives the same numbers, and the parent stores each replica once, as it arrives.
"""
from __future__ import annotations

import contextlib


def _import():
    try:
        import distributed
    except ImportError as exc:
        raise ValueError("scheduler: dask distributed is not installed; "
                         "pip install 'tracerdiff[distributed]'") from exc
    return distributed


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
        client = distributed.Client(scheduler)
        try:
            yield client
        finally:
            client.close()
