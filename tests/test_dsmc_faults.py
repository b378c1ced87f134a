"""Faults and bad input for the DSMC runs: nothing lost, nothing silently reused, no hang, no
orphaned worker, no raw traceback.  Tiny systems (a replica takes ~0.5 s).

Expected outcomes are the contract, not the code's output: a signalled run leaves no process
behind and exactly the replica files it reports; a rerun gives the numbers of an uninterrupted
run (same seeds); a damaged or foreign replica file is named and never changes the result.
"""
from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import dsmc
from dsmc.store import ReplicaFileError, digest

ROOT = Path(__file__).resolve().parents[1]
ENV = dict(os.environ, PYTHONPATH=str(ROOT))      # the worktree's dsmc, whatever is installed
KW = dict(gas=2000, impurities=1000, relax=10.0, measure=40.0)    # floats, as the CLI passes them
CLI = [sys.executable, "-m", "dsmc", "--alpha", "0.9", "--mu", "2", "--omega", "1", "--gas", "2000",
       "--impurities", "1000", "--relax", "10"]
RESULT_KEYS = ("gamma", "a2_gas", "a2_imp", "zeta_star", "D_star", "D_star_gk")

linux_only = pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads /proc")


def _children(pid: int) -> list[int]:
    out = []
    for st in Path("/proc").glob("[0-9]*/stat"):
        try:
            ppid = int(st.read_text().rsplit(")", 1)[1].split()[1])
        except (OSError, IndexError, ValueError):
            continue
        if ppid == pid:
            out.append(int(st.parent.name))
    return out


def _running(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def _same(a, b):
    for key in RESULT_KEYS:
        np.testing.assert_equal(getattr(a, key), getattr(b, key), err_msg=key)


# ----------------------------------------------------------------------------- signals
_LOST_SIGNAL = """
import os, signal, sys, time
from dsmc import _cli
_cli.install_signal_handlers()


class Finalized:
    def __del__(self):
        # the signal arrives while the interpreter runs this finalizer: its KeyboardInterrupt
        # is lost there (Python would print it as "Exception ignored")
        os.kill(os.getpid(), signal.SIGTERM)
        t = time.monotonic()
        while time.monotonic() - t < 0.2:
            pass


try:
    Finalized()
    t = time.monotonic()
    while time.monotonic() - t < 20:
        time.sleep(0.01)
except KeyboardInterrupt:
    print(len(_cli._LOST))
    sys.exit(_cli.interrupted_status())
sys.exit(0)
"""


@linux_only
def test_a_signal_lost_in_a_finalizer_is_delivered_again():
    """CI once saw SIGINT land in the ZipFile.__del__ of an np.load: the KeyboardInterrupt was
    printed as ignored and the run went on to exit 0.  The handler sends the signal again until
    one is taken: the command still stops with 128 + SIGTERM; the lost one is counted, not
    printed (CI saw its traceback from dask's Future.__del__ around the run's one line)."""
    p = subprocess.run([sys.executable, "-c", _LOST_SIGNAL], env=ENV, capture_output=True, text=True,
                       timeout=60)
    assert p.stdout.strip() == "1"                  # the first interrupt was lost, as in CI
    assert p.returncode == 128 + signal.SIGTERM, p.stderr
    assert "Exception ignored" not in p.stderr and "KeyboardInterrupt" not in p.stderr, p.stderr


def test_other_unraisable_exceptions_are_still_printed(capsys):
    """The hook keeps Python's report for everything but a lost interrupt of a signal taken: a
    finalizer's ValueError, and a KeyboardInterrupt where no signal came (not ours to hide)."""
    import gc
    from dsmc import _cli
    assert not _cli.signalled()

    class Raises:
        def __init__(self, exc):
            self.exc = exc

        def __del__(self):
            raise self.exc

    before = sys.unraisablehook
    sys.unraisablehook = _cli._unraisable
    try:
        for exc, text in ((ValueError("boom"), "ValueError: boom"), (KeyboardInterrupt(), "KeyboardInterrupt")):
            Raises(exc)
            gc.collect()
            assert text in capsys.readouterr().err
    finally:
        sys.unraisablehook = before


@linux_only
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_a_signalled_run_stops_its_workers_and_says_what_it_kept(sig, tmp_path):
    d = tmp_path / "runs"
    p = subprocess.Popen([*CLI, "--measure", "200", "--replicas", "6", "--workers", "2", "--engine", "numpy",
                          "--quiet", "--dir", str(d)], env=ENV, cwd=tmp_path,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    kids, t0 = [], time.monotonic()
    while time.monotonic() - t0 < 60:          # both workers busy and one replica stored
        kids = _children(p.pid)
        if len(kids) >= 2 and list(d.glob("*/replica_*.npz")):
            break
        time.sleep(0.05)
    assert len(kids) >= 2, "the pool never started"
    p.send_signal(sig)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 128 + sig, err
    deadline = time.monotonic() + 10
    while any(_running(k) for k in kids) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not [k for k in kids if _running(k)], "a pool worker outlived its run"
    stored = sorted(d.glob("*/replica_*.npz"))
    assert 1 <= len(stored) < 6
    line = [x for x in err.splitlines() if "interrupted" in x]
    assert line and f"{len(stored)} of 6 replicas are stored" in line[0], err
    assert "Traceback" not in err
    assert not list(d.glob("*/*.claim")) and not list(d.glob("*/.*.tmp*"))
    if sig == signal.SIGTERM:
        # the rerun completes from what was kept and equals an uninterrupted run
        # (floats as the command line parses them: 10 and 10.0 hash differently)
        kw = dict(gas=2000, impurities=1000, relax=10.0, measure=200.0, replicas=6, workers=2, engine="numpy")
        resumed = dsmc.run(0.9, 2.0, 1.0, dir=d, **kw)
        assert resumed.stats["replicas_loaded"] == len(stored)
        ref = dsmc.run(0.9, 2.0, 1.0, dir=tmp_path / "ref", **kw)
        _same(resumed, ref)


def _descendants(pid: int) -> list[int]:
    out = []
    for k in _children(pid):
        out += [k, *_descendants(k)]
    return out


@linux_only
def test_ctrl_c_stops_a_dask_cluster_run_with_one_line(tmp_path):
    """Ctrl-C reaches the whole process group, the LocalCluster's worker processes included:
    the run stops them all, prints only its own line (no worker traceback, no dask log), and
    the replicas it reports are stored whole (a strict rerun that computes nothing uses them)."""
    pytest.importorskip("distributed")
    d = tmp_path / "runs"
    p = subprocess.Popen([*CLI, "--measure", "200", "--replicas", "6", "--workers", "2", "--engine", "numpy",
                          "--scheduler", "local", "--quiet", "--dir", str(d)], env=ENV, cwd=tmp_path,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    kids, t0 = [], time.monotonic()
    while time.monotonic() - t0 < 120:        # the cluster up and one replica stored
        kids = _descendants(p.pid)
        if len(kids) >= 2 and list(d.glob("*/replica_*.npz")):
            break
        time.sleep(0.1)
    assert len(kids) >= 2, "the cluster never started"
    os.killpg(p.pid, signal.SIGINT)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 128 + signal.SIGINT, err
    deadline = time.monotonic() + 10
    while any(_running(k) for k in kids) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not [k for k in kids if _running(k)], "a dask worker outlived its run"
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "interrupted:" in lines[0], err
    stored = sorted(d.glob("*/replica_*.npz"))
    assert 1 <= len(stored) < 6 and f"{len(stored)} of 6 replicas are stored" in lines[0]
    kept = dsmc.run(0.9, 2.0, 1.0, gas=2000, impurities=1000, relax=10.0, measure=200.0, replicas=6,
                    engine="numpy", dir=d, max_new=0, strict=True)
    assert kept.stats["replicas_loaded"] == len(stored) and kept.stats["replicas_rejected"] == 0


# ----------------------------------------------------------------------------- replica files
@pytest.fixture(scope="module")
def stored(tmp_path_factory):
    """Three replicas of one run and one of another seed, and their uninterrupted result."""
    d = tmp_path_factory.mktemp("store")
    ref = dsmc.run(0.9, 2.0, 1.0, replicas=3, seed=8, dir=d / "ref", **KW)
    other = dsmc.run(0.9, 2.0, 1.0, replicas=1, seed=9, dir=d / "other", **KW)
    return ref, Path(ref.run_dir), Path(other.run_dir) / "replica_000.npz"


def _copy_run(stored, tmp_path):
    ref, src, _ = stored
    dst = tmp_path / "runs" / src.name
    shutil.copytree(src, dst)
    return ref, dst


def _rewrite(path: Path, change):
    with np.load(path, allow_pickle=False) as z:
        data = {k: z[k] for k in z.files}
    change(data)
    np.savez(path, **data)


def _damage_truncate(p):
    p.write_bytes(p.read_bytes()[: p.stat().st_size // 2])


def _damage_flip(p):
    b = bytearray(p.read_bytes())
    b[len(b) // 2] ^= 0xFF
    p.write_bytes(bytes(b))


def _damage_scale(p):
    # a valid file with the wrong content: every identity field kept, the data edited
    _rewrite(p, lambda d: d.__setitem__("msd_wg", d["msd_wg"] * 10))


@pytest.mark.parametrize("damage", [_damage_truncate, _damage_flip, _damage_scale])
def test_a_damaged_replica_file_is_named_and_recomputed(stored, tmp_path, damage):
    ref, run_dir = _copy_run(stored, tmp_path)
    bad = run_dir / "replica_001.npz"
    damage(bad)
    with pytest.warns(UserWarning, match=r"replica_001\.npz"):
        r = dsmc.run(0.9, 2.0, 1.0, replicas=3, seed=8, dir=tmp_path / "runs", **KW)
    assert r.stats["replicas_loaded"] == 2 and r.stats["replicas_run"] == 1
    assert any("replica_001.npz" in w for w in r.warnings)
    assert (run_dir / "replica_001.npz.rejected").exists()        # the evidence is kept
    _same(r, ref)


def test_a_replica_file_copied_over_another_is_refused(stored, tmp_path):
    ref, run_dir = _copy_run(stored, tmp_path)
    shutil.copy(run_dir / "replica_000.npz", run_dir / "replica_001.npz")
    with pytest.warns(UserWarning, match=r"replica_001\.npz is replica 0"):
        r = dsmc.run(0.9, 2.0, 1.0, replicas=3, seed=8, dir=tmp_path / "runs", **KW)
    _same(r, ref)


def test_a_replica_file_of_another_seed_or_settings_is_refused(stored, tmp_path):
    ref, run_dir, foreign = stored[0], *_copy_run(stored, tmp_path)[1:], stored[2]
    shutil.copy(foreign, run_dir / "replica_000.npz")
    with pytest.warns(UserWarning, match=r"replica_000\.npz is replica 0 of seed 9 under settings"):
        r = dsmc.run(0.9, 2.0, 1.0, replicas=3, seed=8, dir=tmp_path / "runs", **KW)
    _same(r, ref)


def test_strict_refuses_instead_of_recomputing(stored, tmp_path):
    ref, run_dir = _copy_run(stored, tmp_path)
    _damage_scale(run_dir / "replica_002.npz")
    with pytest.raises(ReplicaFileError, match=r"replica_002\.npz .*checksum"):
        dsmc.run(0.9, 2.0, 1.0, replicas=3, seed=8, dir=tmp_path / "runs", strict=True, **KW)
    assert (run_dir / "replica_002.npz").exists()                 # refused, not moved
    p = subprocess.run([*CLI, "--measure", "40", "--replicas", "3", "--seed", "8", "--strict", "--quiet",
                        "--dir", str(tmp_path / "runs")], env=ENV, cwd=tmp_path, capture_output=True,
                       text=True, timeout=120)
    assert p.returncode == 1 and "replica_002.npz" in p.stderr and "Traceback" not in p.stderr


def test_files_without_a_recorded_identity_are_used_with_a_warning_or_refused(stored, tmp_path):
    """Replica files written before the identity was recorded: trusted by their path (said
    so in the result), refused under strict."""
    ref, run_dir = _copy_run(stored, tmp_path)
    for k in range(3):
        _rewrite(run_dir / f"replica_{k:03d}.npz",
                 lambda d: [d.pop(m) for m in [x for x in d if x.startswith("meta_")]])
    r = dsmc.run(0.9, 2.0, 1.0, replicas=3, seed=8, dir=tmp_path / "runs", **KW)
    assert r.stats["replicas_loaded"] == 3 and r.stats["replicas_legacy"] == 3
    assert any("3 replica file(s)" in w and "trusted by their path" in w for w in r.warnings)
    _same(r, ref)
    with pytest.raises(ReplicaFileError, match="replica_000.npz"):
        dsmc.run(0.9, 2.0, 1.0, replicas=3, seed=8, dir=tmp_path / "runs", strict=True, **KW)


def test_a_saved_replica_records_its_identity_and_checksum(stored):
    ref, run_dir, _ = stored
    with np.load(run_dir / "replica_002.npz", allow_pickle=False) as z:
        d = {k: z[k] for k in z.files}
    assert d["meta_index"].item() == 2 and d["meta_seed"].item() == "8"
    assert d["meta_key"].item() == run_dir.name
    assert d["meta_engine"].item() == d["engine"].item() in ("numpy", "numba")
    # the checksum is SHA-256 of the data alone, recomputed here from the arrays on disk
    assert d["meta_digest"].item() == digest({k: v for k, v in d.items() if not k.startswith("meta_")})


# ----------------------------------------------------------------------------- sharing a directory
def test_two_processes_on_one_directory_share_the_work(stored, tmp_path):
    """Started together on one --dir: neither crashes, each replica is computed once, and both
    print the uninterrupted result (replicas = 3 of seed 8 here, as `stored`)."""
    ref = stored[0]
    cmd = [*CLI, "--measure", "40", "--replicas", "3", "--seed", "8", "--workers", "1", "--quiet",
           "--dir", str(tmp_path / "runs")]
    ps = [subprocess.Popen([*cmd, "--json", str(tmp_path / f"{i}.json")], env=ENV, cwd=tmp_path,
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for i in range(2)]
    outs = [p.communicate(timeout=300) for p in ps]
    for p, (_, err) in zip(ps, outs):
        assert p.returncode == 0, err
    res = [json.loads((tmp_path / f"{i}.json").read_text()) for i in range(2)]
    assert sum(r["replicas_run"] for r in res) == 3          # no replica computed twice
    for r in res:
        assert r["replicas_used"] == 3
        for key in RESULT_KEYS:
            assert r[key] == getattr(ref, key) or (r[key] is None and np.isnan(getattr(ref, key)))
    assert not list((tmp_path / "runs").glob("*/*.claim"))


def test_a_claim_left_by_a_dead_process_is_taken_over(stored, tmp_path):
    ref, run_dir = _copy_run(stored, tmp_path)
    os.remove(run_dir / "replica_001.npz")
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    import socket
    (run_dir / "replica_001.claim").write_text(json.dumps({"pid": dead.pid, "host": socket.gethostname()}))
    r = dsmc.run(0.9, 2.0, 1.0, replicas=3, seed=8, dir=tmp_path / "runs", **KW)
    assert r.stats["replicas_run"] == 1
    _same(r, ref)


def test_a_live_claim_is_waited_for_not_recomputed(stored, tmp_path):
    """Another live process holds the claim on replica 1 and finishes it: this call computes
    nothing for it and uses the file it writes."""
    ref, run_dir = _copy_run(stored, tmp_path)
    saved = (run_dir / "replica_001.npz").read_bytes()
    os.remove(run_dir / "replica_001.npz")
    owner = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])   # the other process
    import socket
    import threading
    (run_dir / "replica_001.claim").write_text(json.dumps({"pid": owner.pid, "host": socket.gethostname()}))

    def finish():
        time.sleep(1.0)
        (run_dir / "replica_001.npz").write_bytes(saved)
        (run_dir / "replica_001.claim").unlink()

    th = threading.Thread(target=finish)
    th.start()
    r = dsmc.run(0.9, 2.0, 1.0, replicas=3, seed=8, dir=tmp_path / "runs", **KW)
    th.join()
    owner.kill()
    owner.wait()
    assert r.stats["replicas_run"] == 0 and r.stats["replicas_from_other_processes"] == 1
    _same(r, ref)


# ----------------------------------------------------------------------------- bad settings
@pytest.mark.parametrize("argv,name", [
    (["--dt", "1e9"], "dt"),                      # hung before: 3 sweeps of 1e9 τ
    (["--relax", "0"], "relax"),                  # ran from the Maxwellian start
    (["--relax", "2"], "relax"),
    (["--window", "1e9", "--dt", "1"], "window"),  # would allocate terabytes
    (["--scheduler", "nosuchhost:1"], "scheduler"),
    (["--scheduler", "127.0.0.1:1"], "scheduler"),
    (["--relax", "1e12"], "relax"),                # ran (for years)
    (["--dir", "{tmp}/a-file/runs"], "dir"),       # a traceback before
    (["--json", "{tmp}/no-such-dir/out.json"], "--json"),   # a traceback after the whole run
    (["--series", "{tmp}"], "--series"),
])
def test_bad_settings_exit_2_with_one_line_naming_the_argument(argv, name, tmp_path):
    measure = [] if "--window" in argv else ["--measure", "40"]
    (tmp_path / "a-file").write_text("")
    argv = [x.replace("{tmp}", str(tmp_path)) for x in argv]
    dir_ = [] if "--dir" in argv else ["--dir", str(tmp_path)]
    p = subprocess.run([*CLI, *measure, *dir_, *argv], env=ENV, cwd=tmp_path,
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 2, p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and f"error: {name}" in lines[0], p.stderr
    assert not list(tmp_path.glob("*/replica_*"))


def test_an_automatic_relaxation_beyond_reach_is_refused_not_run(tmp_path):
    """A heavy impurity deep beyond the Santos-Dufty point (μ = 1000, α = 0.9, ω = 1: 36 × the
    Maxwellian μ_c) hardly relaxes, and the Maxwellian τ_v that would size the automatic
    relaxation is meaningless there (a difference of nearly equal rates).  Refused at once."""
    p = subprocess.run([sys.executable, "-m", "dsmc", "--alpha", "0.9", "--mu", "1000", "--omega", "1",
                        "--gas", "2000", "--impurities", "1000", "--dir", str(tmp_path)], env=ENV, cwd=tmp_path,
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 2, p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and "error: relax" in lines[0] and "automatic" in lines[0], p.stderr


@pytest.mark.parametrize("kw,name", [({"lag": 0.01}, "lag"), ({"lag": 1e4}, "lag"), ({"max_new": -1}, "max_new")])
def test_bad_keywords_of_run_name_the_argument(kw, name, tmp_path):
    with pytest.raises(ValueError, match=rf"\b{name}\b"):
        dsmc.run(0.9, 2.0, 1.0, replicas=1, dir=tmp_path, **KW, **kw)


def test_quiet_drops_the_numba_notice_and_warnings_are_one_line(tmp_path):
    fake = tmp_path / "no_numba" / "numba"
    fake.mkdir(parents=True)
    (fake / "__init__.py").write_text("raise ImportError('numba hidden by the test')\n")
    env = dict(ENV, PYTHONPATH=f"{tmp_path / 'no_numba'}{os.pathsep}{ROOT}")
    cmd = [*CLI, "--measure", "40", "--replicas", "1", "--dir", str(tmp_path / "r")]
    loud = subprocess.run(cmd, env=env, cwd=tmp_path, capture_output=True, text=True, timeout=120)
    quiet = subprocess.run([*cmd, "--quiet"], env=env, cwd=tmp_path, capture_output=True, text=True,
                           timeout=120)
    assert loud.returncode == 0 and quiet.returncode == 0
    notice = [x for x in loud.stderr.splitlines() if "numba is not installed" in x]
    assert len(notice) == 1 and notice[0].startswith("python -m dsmc: warning:")
    assert "warnings.warn" not in loud.stderr             # no source line
    assert quiet.stderr == ""
