"""The replica files of one run directory: verified loads, atomic saves, claims between processes.

<dir>/<settings hash>/replica_KKK.npz holds replica k's arrays and, since ENGINE_VERSION 4's
store format 2, its identity — the settings hash, the index k, the user seed, the engine — and
a SHA-256 of its arrays.  Why: a file is only worth reusing if it is the replica this call
would compute; a truncated file, one copied over another, one edited by hand or one from other
settings would otherwise change the result without a word.  Such a file is reported by name,
kept aside as ``replica_KKK.npz.rejected`` and recomputed (``strict``: refused with an error).
Files written before the identity was stored ("legacy") are identified by their path alone;
they are used with a warning, or refused under ``strict``.

Saving writes a temporary file unique to the process and renames it over the final name, so
a replica file is whole or absent and two processes never write the same temporary.  Before
computing replica k a process creates ``replica_KKK.claim`` exclusively (O_EXCL); another
process sees the claim and waits for the file instead of computing it too.  A claim whose
owner no longer runs (same host, dead pid) is stale and taken over.
"""
from __future__ import annotations

import hashlib
import json
import os
import socket
import time
import uuid
import warnings
from pathlib import Path

import numpy as np

STORE_FORMAT = 2

#: arrays of a replica (everything else is a scalar or the engine name)
ARRAY_KEYS = ("tau_w", "msd_wg", "gk_I", "gk_C", "gk_n", "gk_tau", "group_size", "m_tau", "m_gamma",
              "m_a2_gas", "m_a2_imp", "sweep_dtau", "sweep_lnE", "r_tau", "r_coll", "r_gamma",
              "r_a2_gas", "r_a2_imp", "m_a3_gas", "m_a3_imp", "speed_hist", "speed_hist_edges")
#: what analysis and the runner read: a file without one of these is damaged
REQUIRED_KEYS = ARRAY_KEYS + ("n_gg", "n_ig", "n_candidates", "majorant_violations", "coll_relax",
                              "coll_total", "tau_relax", "tau_total", "wall_s")
_META = ("meta_format", "meta_key", "meta_index", "meta_seed", "meta_engine", "meta_digest")


class ReplicaFileError(RuntimeError):
    """A stored replica file that is damaged or belongs to another run (raised under strict)."""


class ReplicaFileWarning(UserWarning):
    """A stored replica file was rejected (and will be recomputed) or is trusted by its path."""


def digest(rep: dict) -> str:
    """SHA-256 over the replica's data (names, dtypes, shapes and bytes, in name order)."""
    h = hashlib.sha256()
    for k in sorted(rep):
        if k.startswith("meta_"):
            continue
        a = np.ascontiguousarray(np.asarray(rep[k]))
        h.update(f"{k}|{a.dtype.str}|{a.shape}|".encode())
        h.update(a.tobytes())
    return h.hexdigest()


def _alive(pid: int) -> bool:
    """Whether process `pid` runs on this host (a zombie counts as dead)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return True


class ReplicaStore:
    """Replica files of one settings hash `key`, for the run with user seed `seed`."""

    def __init__(self, run_dir: Path, key: str, seed: int, strict: bool = False):
        self.dir = Path(run_dir)
        self.key, self.seed, self.strict = key, int(seed), bool(strict)
        self.notes: list[str] = []          # what was rejected or trusted, for the result
        self.legacy: list[int] = []
        self._claimed: set[int] = set()
        self._host = socket.gethostname()

    def path(self, k: int) -> Path:
        return self.dir / f"replica_{k:03d}.npz"

    def _claim_path(self, k: int) -> Path:
        return self.dir / f"replica_{k:03d}.claim"

    # ------------------------------------------------------------------ load
    def load(self, k: int) -> dict | None:
        """Replica k if its file exists and is the replica this run would compute, else None.

        A damaged or foreign file is reported (warning + `notes`), moved aside and gives None;
        under strict it raises ReplicaFileError instead."""
        p = self.path(k)
        if not p.exists():
            return None
        try:
            with np.load(p, allow_pickle=False) as z:
                raw = {name: z[name] for name in z.files}
        except Exception as exc:     # truncated zip, bad CRC, not an npz at all
            return self._reject(k, f"cannot be read ({type(exc).__name__}: {exc})")
        missing = [name for name in REQUIRED_KEYS if name not in raw]
        if missing:
            return self._reject(k, f"lacks {', '.join(missing[:3])}{' …' if len(missing) > 3 else ''}")
        if "meta_digest" not in raw:
            if self.strict:
                raise ReplicaFileError(f"{p}: written before replica files recorded their seed, index "
                                       f"and settings hash; refused (strict)")
            self.legacy.append(k)
        else:
            meta = {name: raw[name].item() for name in _META if name in raw}
            if digest(raw) != meta.get("meta_digest"):
                return self._reject(k, "does not match its checksum (damaged or edited)")
            want = {"meta_key": self.key, "meta_index": k, "meta_seed": str(self.seed)}
            got = {"meta_key": meta.get("meta_key"), "meta_index": meta.get("meta_index"),
                   "meta_seed": meta.get("meta_seed")}
            if got != want:
                return self._reject(k, f"is replica {got['meta_index']} of seed {got['meta_seed']} under "
                                       f"settings {got['meta_key']}, not replica {k} of seed {self.seed} "
                                       f"under {self.key}")
        return {name: (v if name in ARRAY_KEYS else v.item()) for name, v in raw.items()
                if not name.startswith("meta_")}

    def _reject(self, k: int, why: str):
        p = self.path(k)
        msg = f"replica file {p} {why}"
        if self.strict:
            raise ReplicaFileError(msg + "; refused (strict)")
        aside = p.with_name(p.name + ".rejected")
        try:
            os.replace(p, aside)
            msg += f"; moved to {aside.name} and recomputed"
        except FileNotFoundError:     # another process moved it first
            msg += "; recomputed"
        self.notes.append(msg)
        warnings.warn(msg, ReplicaFileWarning, stacklevel=3)
        return None

    def legacy_note(self) -> str | None:
        if not self.legacy:
            return None
        return (f"{len(self.legacy)} replica file(s) in {self.dir} predate the recorded seed, index and "
                f"settings hash and are trusted by their path (strict refuses them)")

    # ------------------------------------------------------------------ save
    def save(self, k: int, rep: dict, engine: str) -> None:
        """Write replica k with its identity and checksum: unique temporary, atomic rename."""
        data = {name: np.asarray(v) for name, v in rep.items()}
        data.update(meta_format=np.asarray(STORE_FORMAT), meta_key=np.asarray(self.key),
                    meta_index=np.asarray(k), meta_seed=np.asarray(str(self.seed)),
                    meta_engine=np.asarray(str(engine)), meta_digest=np.asarray(digest(rep)))
        tmp = self.dir / f".replica_{k:03d}.{os.getpid()}.{uuid.uuid4().hex[:8]}.tmp.npz"
        try:
            np.savez(tmp, **data)
            os.replace(tmp, self.path(k))
        finally:
            if tmp.exists():
                tmp.unlink()
        self.release(k)

    # ------------------------------------------------------------------ claims
    def claim(self, k: int) -> bool:
        """Claim replica k for this process; False if a live process holds it."""
        cp = self._claim_path(k)
        body = json.dumps({"pid": os.getpid(), "host": self._host, "time": time.time()}).encode()
        for _ in range(2):
            try:
                fd = os.open(cp, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
            except FileExistsError:
                if not self.claim_is_stale(k):
                    return False
                try:                   # stale: take it over (a race here costs a duplicate
                    cp.unlink()        # computation of the same numbers, never a wrong file)
                except FileNotFoundError:
                    pass
                continue
            with os.fdopen(fd, "wb") as fh:
                fh.write(body)
            self._claimed.add(k)
            return True
        return False

    def claim_is_stale(self, k: int) -> bool:
        """A claim is stale when its owner is this process from before, or dead on this host.
        Claims from other hosts are honoured (no way to see their processes)."""
        try:
            c = json.loads(self._claim_path(k).read_text() or "{}")
        except FileNotFoundError:
            return True
        except (OSError, ValueError):
            return False               # being written right now
        if c.get("host") != self._host:
            return False
        pid = int(c.get("pid", -1))
        return pid == os.getpid() and k not in self._claimed or pid <= 0 or not _alive(pid)

    def release(self, k: int) -> None:
        if k in self._claimed:
            self._claimed.discard(k)
            try:
                self._claim_path(k).unlink()
            except FileNotFoundError:
                pass

    def release_all(self) -> None:
        for k in list(self._claimed):
            self.release(k)

    def stored(self) -> list[int]:
        """Indices with a replica file on disk now (unverified)."""
        out = []
        for p in self.dir.glob("replica_*.npz"):
            try:
                out.append(int(p.stem.split("_")[1]))
            except (IndexError, ValueError):
                pass
        return sorted(out)
