"""Where the Sonine HCS stops converging: hcs_order="auto" over (α, μ).

For ω = 1/2, 1, 2 and α = α22 on a grid, prints per α: the Santos–Dufty Maxwellian estimate
μ_c + 1 = (1+α)(1+ω)²/(√2(1−α²)) and the range of μ (log grid 1/64 … 64) where
auto (hcs_rtol = 1e-3) returns OK, with the statuses elsewhere; and, for the gas alone, the
coefficients a_2 … a_5 at order 5 (their growth marks the asymptotic expansion).

    python benchmarks/hcs_map.py
"""
import numpy as np

import tracerdiff as td
from tracerdiff.solvers.maxwellian import mu_c_estimate

NAMES = {td.OK: "ok", td.HCS_SERIES_DIVERGING: "div", td.HCS_SERIES_NOT_CONVERGED: "nc",
         td.HCS_NOT_CONVERGED: "newton", td.HCS_NO_SOLUTION: "nosol"}


def main():
    alphas = np.array([0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95])
    print("gas, hcs_order=5: a2 … a5")
    r = td.temperature_ratio(alphas, 1.0, 1.0, hcs_order=5, full_output=True)
    for al, a in zip(alphas, r.reference.gas_sonine):
        print(f"  alpha={al:4.2f}  " + "  ".join(f"{x:+.5f}" for x in a[2:]))
    mus = 2.0 ** np.arange(-6, 6.5, 0.5)
    for om in (0.5, 1.0, 2.0):
        print(f"\nomega = {om}: auto (hcs_rtol=1e-3) status along mu = 2^-6 … 2^6 (step 2^0.5)")
        for al in alphas:
            mu_c = float(mu_c_estimate(al, al, om))
            res = td.temperature_ratio(al, mus, om, hcs_order="auto", hcs_rtol=1e-3, full_output=True)
            ok = res.status == td.OK
            top = mus[ok].max() if ok.any() else np.nan
            codes = "".join({td.OK: ".", td.HCS_SERIES_DIVERGING: "D", td.HCS_SERIES_NOT_CONVERGED: "N",
                         td.HCS_NOT_A_DISTRIBUTION: "n",
                             td.HCS_NOT_CONVERGED: "x", td.HCS_NO_SOLUTION: "s"}.get(int(s), "?")
                            for s in res.status)
            print(f"  alpha={al:4.2f} mu_c={mu_c:7.2f}  {codes}  largest OK mu={top:g}"
                  f"  orders used: {sorted(set(res.reference.order[ok].tolist()))}")
    print("\nlegend: . ok, D HCS_SERIES_DIVERGING, N HCS_SERIES_NOT_CONVERGED, x HCS_NOT_CONVERGED, "
          "s HCS_NO_SOLUTION, n HCS_NOT_A_DISTRIBUTION")


if __name__ == "__main__":
    main()
