"""The emitted coefficient tables of generated/: their one decoder and evaluator.

Every table is one dict literal in the layout of `derive.tables` (stated in the emitted file):
prefactor (n, d, k) = n/d √(kπ), half power h, key names, term variables v_1 … v_m and entries
{key: (A, B, ((e_1, …, e_{m−1}, (c_0, c_1, …)), …))} meaning

    entry[key] = n/d √(kπ) τ^(A + h/2) (1 − τ)^B Σ_terms Σ_n c_n v_1^e_1 ⋯ v_{m−1}^e_{m−1} v_m^n.

`Table` decodes it once into dense arrays (coefficients [key, e_1, …, e_m], powers A, B per
key) and evaluates it: `base(τ)` = n/d √(kπ) τ^(h/2), the part every entry shares; `factor` the
whole prefactor per key; `__call__` every entry at points.  The solvers' fast paths (a BLAS
product over the τ powers, Horner with the θ-derivative) contract the same dense arrays; no
prefactor, power or layout is written anywhere else in the runtime.
"""
from dataclasses import dataclass
import math

import numpy as np


@dataclass(frozen=True, eq=False)
class Table:
    """A decoded table.

    keys: the key tuples in emitted order (index: key -> position); A, B: integer arrays of the
    τ and (1 − τ) powers per key; coef[key, e_1, …, e_m]: dense coefficients (zeros where the
    file has none); terms[key]: the emitted terms (leading powers, coefficient tuple) in order.
    """
    name: str
    keys: tuple
    index: dict
    powers: tuple
    prefactor: float
    tau_half: int
    A: np.ndarray
    B: np.ndarray
    coef: np.ndarray
    terms: tuple
    form: str

    @classmethod
    def from_literal(cls, name, spec):
        """Decode the dict literal `spec` of an emitted table (its layout checked)."""
        need = {"form", "prefactor", "tau_half", "keys", "powers", "entries"}
        if set(spec) != need:
            raise ValueError(f"table {name}: fields {sorted(spec)}, the layout has {sorted(need)}")
        n, d, k = spec["prefactor"]
        powers = tuple(spec["powers"])
        m = len(powers)
        keys = tuple(spec["entries"])
        if any(len(key) != len(spec["keys"]) for key in keys):
            raise ValueError(f"table {name}: a key without the components {spec['keys']}")
        terms = tuple(tuple(spec["entries"][key][2]) for key in keys)
        deg = np.zeros(m, dtype=int)
        for ts in terms:
            for t in ts:
                if len(t) != m:
                    raise ValueError(f"table {name}: a term without the powers {powers}")
                deg[:-1] = np.maximum(deg[:-1], t[:-1])
                deg[-1] = max(deg[-1], len(t[-1]) - 1)
        coef = np.zeros((len(keys),) + tuple(int(x) + 1 for x in deg))
        for r, ts in enumerate(terms):
            for t in ts:
                coef[(r,) + tuple(t[:-1]) + (slice(0, len(t[-1])),)] = t[-1]
        A = np.array([spec["entries"][key][0] for key in keys], dtype=int)
        B = np.array([spec["entries"][key][1] for key in keys], dtype=int)
        return cls(name, keys, {key: r for r, key in enumerate(keys)}, powers, n / d * math.sqrt(k * math.pi),
                   int(spec["tau_half"]), A, B, coef, terms, spec["form"])

    @classmethod
    def load(cls, module, name):
        """The table `name` of an emitted module."""
        return cls.from_literal(name, getattr(module, name))

    def base(self, tau):
        """n/d √(kπ) τ^(h/2): the part of the prefactor every entry shares (h ∈ {−1, 0, 1})."""
        if self.tau_half == -1:
            return self.prefactor / np.sqrt(tau)
        if self.tau_half == 1:
            return self.prefactor * np.sqrt(tau)
        if self.tau_half == 0:
            return self.prefactor * np.ones_like(np.asarray(tau, dtype=float))
        raise ValueError(f"table {self.name}: half power {self.tau_half} is not −1, 0 or 1")

    def factor(self, tau, om, rows=None):
        """The whole prefactor n/d √(kπ) τ^(A + h/2) (1 − τ)^B at the points (n,), for the keys at
        positions rows (default all): (n, len(rows)).  om = 1 − τ is passed separately (it
        cancels for heavy impurities)."""
        rows = np.arange(len(self.keys)) if rows is None else np.asarray(rows)
        tau = np.asarray(tau, dtype=float)
        f = self.base(tau)[:, None] * np.asarray(om, dtype=float)[:, None] ** self.B[rows][None, :]
        if np.any(self.A[rows]):
            f = f * tau[:, None] ** self.A[rows][None, :]
        return f

    def __call__(self, tau, om, rows=None, **variables):
        """Every entry (or those at positions rows) at the points: (n, len(rows)).  variables:
        the term variables by name (arrays of the points' shape); τ itself as 'tau' if it is one."""
        rows = np.arange(len(self.keys)) if rows is None else np.asarray(rows)
        tau = np.asarray(tau, dtype=float)
        vals = {v: (tau if v == "tau" and v not in variables else np.asarray(variables[v], dtype=float))
                for v in self.powers}
        C = self.coef[rows]
        out = np.zeros((tau.size, rows.size))
        for e in np.ndindex(*C.shape[1:]):
            c = C[(slice(None),) + e]
            if not c.any():
                continue
            mono = np.ones(tau.size)
            for v, p in zip(self.powers, e):
                if p:
                    mono = mono * vals[v].ravel() ** p
            out += mono[:, None] * c[None, :]
        return out * self.factor(tau.ravel(), np.asarray(om, dtype=float).ravel(), rows)
