"""The one specification of the coefficient tables of generated/ (the wire format the runtime reads).

Every polynomial table the derivation emits (the N×N Sonine collision entries, their gas Sonine
terms on the improved reference state, the HCS gas and impurity moment tables) has the form

    entry[key] = n/d · √(k π) · τ^(A + h/2) (1 − τ)^B · Σ_terms Σ_n c_n · v_1^e_1 ⋯ v_{m−1}^e_{m−1} · v_m^n

with τ = θ/(1+θ), the exact prefactor n/d √(kπ) and the half power h shared by the table, the
integer powers A, B per entry, and the coefficients (exact rationals, each rounded once to the
nearest double) dense in the powers n of the last variable v_m.  The emitted file states it as
one dict literal per table,

    NAME = {"form": ..., "prefactor": (n, d, k), "tau_half": h, "keys": (key names),
            "powers": (v_1, …, v_m), "entries": {key: (A, B, ((e_1, …, e_{m−1}, (c_0, c_1, …)), …))}}

and `tracerdiff.numerics.tables` is its one decoder and evaluator (no prefactor, power or
layout is written again in the runtime).  `render_table` is the only writer.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from .emit import float_literal


@dataclass(frozen=True)
class TableSpec:
    """What a table is: its name in the emitted module, the meaning of its keys and variables,
    and the shared prefactor n/d √(kπ) τ^(h/2)."""
    name: str
    keys: tuple            # names of the key components, e.g. ("i", "j")
    powers: tuple          # names of the term variables; the coefficients run over the last
    prefactor: tuple       # (n, d, k): n/d · √(k π)
    tau_half: int          # h: the entries carry τ^(A + h/2)
    meaning: str = ""      # one line: what an entry is

    @property
    def prefactor_expr(self):
        n, d, k = self.prefactor
        return sp.Rational(n, d) * sp.sqrt(k * sp.pi)

    def form(self) -> str:
        """The formula of an entry, as the emitted file states it (n: the power of the last variable)."""
        n, d, k = self.prefactor
        pref = (f"{n}/{d}" if d != 1 else f"{n}") + (f"·√({k}π)" if k != 1 else "·√π")
        h = self.tau_half
        tau = f"τ^(A {'+' if h >= 0 else '−'} {abs(h)}/2)" if h else "τ^A"
        lead = "".join(f"{v}^e{m + 1} " for m, v in enumerate(self.powers[:-1]))
        return (f"{self.name}[{', '.join(self.keys)}] = {pref} {tau} (1−τ)^B Σ_terms Σ_n c_n "
                f"{lead}{self.powers[-1]}^n")


def render_table(spec: TableSpec, entries) -> str:
    """The dict literal of one table.  entries: [(key tuple, A, B, [(leading powers tuple,
    {p: exact coefficient})])] in the order to emit; terms whose coefficients are all zero are
    dropped, the coefficient tuple runs p = 0 … its highest nonzero power."""
    f = float_literal
    out = [f"# {spec.form()}" + (f"\n# {spec.meaning}" if spec.meaning else "") + "\n",
           f"{spec.name} = {{\n",
           f"    \"form\": {spec.form()!r},\n",
           f"    \"prefactor\": {tuple(spec.prefactor)!r},\n",
           f"    \"tau_half\": {spec.tau_half},\n",
           f"    \"keys\": {tuple(spec.keys)!r},\n",
           f"    \"powers\": {tuple(spec.powers)!r},\n",
           "    \"entries\": {\n"]
    for key, A, B, terms in entries:
        if len(key) != len(spec.keys):
            raise ValueError(f"{spec.name}: key {key} has not the components {spec.keys}")
        rows = []
        for lead, coef in terms:
            if len(lead) != len(spec.powers) - 1:
                raise ValueError(f"{spec.name}: term powers {lead} do not match {spec.powers}")
            nz = [p for p, c in coef.items() if c]
            if not nz:
                continue
            cs = ", ".join(f(coef.get(p, 0)) for p in range(max(nz) + 1))
            rows.append("(" + "".join(f"{e}, " for e in lead) + f"({cs},),), ")
        out.append(f"        {tuple(key)!r}: ({A}, {B}, ({''.join(rows)})),\n")
    out.append("    },\n}\n")
    return "".join(out)
