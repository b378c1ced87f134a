"""Progress bars over replicas and campaign points: tqdm when installed, else plain stderr lines."""
from __future__ import annotations

import sys
import time


class _Plain:
    """The stdlib fallback: one line per update at most every 2 s, and a final line."""

    def __init__(self, total, initial, desc):
        self.total, self.n, self.desc = total, initial, desc
        self.t0 = time.monotonic()
        self.last = 0.0
        self.n0 = initial

    def update(self, k=1):
        self.n += k
        now = time.monotonic()
        if now - self.last >= 2.0 or self.n >= self.total:
            self.last = now
            el = now - self.t0
            done = self.n - self.n0
            eta = el * (self.total - self.n) / done if done > 0 else float("nan")
            sys.stderr.write(f"{self.desc}: {self.n:.4g}/{self.total:g}  elapsed {el:.0f}s  "
                             f"eta {eta:.0f}s (tqdm not installed: pip install tqdm for a bar)\n")
            sys.stderr.flush()

    def set_postfix_str(self, s):
        pass

    def close(self):
        pass


class _Null:
    def update(self, k=1):
        pass

    def set_postfix_str(self, s):
        pass

    def close(self):
        pass


def bar(total: float, *, initial: float = 0, desc: str = "replicas", enabled: bool = True):
    """A progress object with update(k), set_postfix_str(s), close()."""
    if not enabled:
        return _Null()
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return _Plain(total, initial, desc)
    return tqdm(total=total, initial=initial, desc=desc, unit="rep" if desc == "replicas" else "it",
                smoothing=0.1, dynamic_ncols=True,
                bar_format="{l_bar}{bar}| {n:.3g}/{total_fmt} [{elapsed}<{remaining}]")
