"""dsmc on dask distributed (extra [distributed]): a LocalCluster, a worker killed mid-run.

Same seeds → the same numbers as in-process; a replica lost with its worker is recomputed by
dask and stored once; finished replicas are on disk as they arrive.  Tiny systems: < 30 s.
"""
from __future__ import annotations

import os
import signal
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import dsmc

distributed = pytest.importorskip("distributed")

KW = dict(gas=1500, impurities=800, replicas=4, relax=10, measure=60, seed=17)


def test_a_killed_worker_loses_no_replica_and_counts_none_twice(tmp_path):
    ref = dsmc.run(0.8, 2, 1, dir=tmp_path / "ref", **KW)
    cluster = distributed.LocalCluster(silence_logs=50, n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=None)
    client = distributed.Client(cluster)
    try:
        out = {}
        th = threading.Thread(target=lambda: out.update(
            r=dsmc.run(0.8, 2, 1, dir=tmp_path / "dask", executor=client, **KW)))
        th.start()
        # wait until a worker is busy with a replica, then kill that worker's process
        victim = None
        t0 = time.monotonic()
        while victim is None and time.monotonic() - t0 < 20:
            busy = [w for w, tasks in client.processing().items() if tasks]
            victim = busy[0] if busy else None
            time.sleep(0.05)
        assert victim is not None, "no replica started on the cluster"
        time.sleep(0.3)
        pid = client.run(os.getpid, workers=[victim])[victim]
        os.kill(pid, signal.SIGKILL)          # the nanny restarts it; dask reruns its task
        th.join(timeout=120)
        assert not th.is_alive()
        r = out["r"]
    finally:
        client.close()
        cluster.close()
    files = sorted(Path(r.run_dir).glob("replica_*.npz"))
    assert len(files) == KW["replicas"]
    assert r.stats["replicas_used"] == KW["replicas"] and r.stats["replicas_run"] == KW["replicas"]
    # the same seeds give the same numbers on the cluster as in-process, bit for bit
    for key in ("gamma", "a2_gas", "a3_imp", "zeta_star", "D_star", "D_star_gk"):
        np.testing.assert_equal(getattr(r, key), getattr(ref, key))
    assert r.stats["collisions"] == ref.stats["collisions"]


def test_disks_on_dask_give_the_in_process_numbers(tmp_path):
    """dim=2 travels with the settings to the workers: the same seeds, the same numbers."""
    kw = dict(gas=1200, impurities=600, replicas=2, relax=10, measure=30, seed=23, dim=2)
    ref = dsmc.run(0.8, 2, 1, dir=tmp_path / "ref", **kw)
    cluster = distributed.LocalCluster(silence_logs=50, n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=None)
    client = distributed.Client(cluster)
    try:
        r = dsmc.run(0.8, 2, 1, dir=tmp_path / "dask", executor=client, **kw)
    finally:
        client.close()
        cluster.close()
    assert r.settings["dim"] == 2 and Path(r.run_dir).name == Path(ref.run_dir).name
    for key in ("gamma", "a2_gas", "zeta_star", "D_star_gk"):
        np.testing.assert_equal(getattr(r, key), getattr(ref, key))
