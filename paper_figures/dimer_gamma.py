"""The decay rate gamma(dn) of exponent dimers and the waves at its minima (docs/model.md §7.8).

Top, from the dimer study's table (:mod:`studies.dimer`): gamma per bead against ``dn = n_b -
n_a`` for each ``n_a`` with the fits' standard errors, and the local minima that
:func:`studies.dimer.minima` finds (searched on each side of dn = 0, standing out by three
combined standard errors, refined by the study's search; each with its interval marked).
Bottom, a run at each minimum (:func:`studies.dimer.run_dimer`): the
velocities of four consecutive beads, on which a wave that travels without decaying changes
its shape periodically. Where no
significant minimum is found the run is at the grid's dn of the smallest gamma (dn = 0,
the uniform chain, left out) and the key line says so.
"""

from __future__ import annotations

import numpy as np

from paper_figures.context import subplots
from studies.dimer import minima, run_dimer

NAME = "dimer_gamma"
CAPTION = ("Exponent dimers (SI convention): leading-pulse decay rate gamma against dn = n_b - n_a for "
           "each n_a (error bars: fit standard errors; stars and bands: the minima the study detects), and "
           "the velocities of four consecutive beads in a run at each minimum.\n"
           "Top: dips in gamma are dn at which the pulse radiates least (symmetric-log axis: below the "
           "dotted line it is linear, gamma ~ 0); bottom: the pulse passing four beads, its shape repeating "
           "every other bead.")
#: The run at a minimum: chain length, first of the four beads shown.
RUN_BEADS = 90
FIRST_BEAD = 60
#: gamma below this is drawn on a linear scale (symmetric log axis).
LINTHRESH = 1e-6


def compute(ctx) -> dict:
    """Per n_a: the study's dimers, the minima found (or the smallest gamma) and the velocities
    of four beads in a run at the deepest of them."""
    table = ctx.table("dimer")
    ok = table[(table["status"] == "success") & np.isfinite(table["gamma"])]
    found = minima(table)
    columns = []
    for n_a in sorted(ok["n_a"].unique()):
        rows = ok[ok["n_a"] == n_a].sort_values("dn")
        here = found[found["n_a"] == n_a]
        if here.empty:
            candidates = rows[rows["dn"] != 0]
            best = candidates.loc[candidates["gamma"].idxmin()]
            runs = [(float(best["dn"]), "smallest gamma (no significant minimum)")]
        else:
            best = None
            runs = [(float(m.dn_min), "minimum") for m in here.itertuples()]
        # the wave at the deepest minimum (or at the smallest gamma)
        dn, what = runs[int(np.argmin([np.interp(d, rows["dn"], rows["gamma"]) for d, _ in runs]))]
        n_b = round(n_a + dn, 4)
        beads = np.arange(FIRST_BEAD, FIRST_BEAD + 4)
        chain, res = run_dimer(n_a, n_b, RUN_BEADS, reach=FIRST_BEAD + 15, beads=beads, snapshots=40)
        probe = res["probe"]
        v = probe.v
        t_peak = probe.t[np.argmax(v, axis=0)]
        rise = t_peak[0] - probe.t[np.argmax(v[:, 0] > 0.02 * v[:, 0].max())]
        span = (probe.t >= t_peak[0] - 2 * rise) & (probe.t <= t_peak[-1] + 2 * rise)
        columns.append({"n_a": n_a, "rows": rows, "minima": here, "best": best, "what": what,
                        "dn": dn, "n_b": n_b, "beads": beads, "exponents": chain.exponents[beads],
                        "t": probe.t[span], "v": v[span]})
    return {"columns": columns}


def plot(data, axes=None):
    columns = data["columns"]
    fig, axes = subplots(axes, 2, len(columns), figsize=(5.5 * len(columns), 8), squeeze=False)
    for col, c in enumerate(columns):
        top, bottom = axes[0, col], axes[1, col]
        n_a, rows, here, best = c["n_a"], c["rows"], c["minima"], c["best"]
        for k, branch in enumerate((rows[rows["dn"] < 0], rows[rows["dn"] > 0])):
            top.errorbar(branch["dn"], branch["gamma"], yerr=branch["gamma_err"], fmt="o-", ms=4,
                         lw=1, capsize=2.5, color="C0", label=None if k else "gamma ± standard error")
        uniform = rows[rows["dn"] == 0]
        top.plot(uniform["dn"], uniform["gamma"], "o", mfc="none", mec="0.4", ms=6,
                 label="uniform chain (dn = 0)")
        top.set_yscale("symlog", linthresh=LINTHRESH)
        top.axhline(LINTHRESH, color="0.6", ls=":", lw=0.8)
        top.axvline(0.0, color="0.6", lw=0.8)
        for k, m in enumerate(here.itertuples()):
            top.axvspan(m.dn_low, m.dn_high, color="C3", alpha=0.15, lw=0)
            top.plot(m.dn_min, m.gamma_min, "*", color="C3", ms=12,
                     label=None if k else "minima (and their intervals)")
        if here.empty:
            top.plot(best["dn"], best["gamma"], "s", mfc="none", mec="C3", ms=11, mew=1.5,
                     label="smallest gamma (no significant minimum)")
        top.set(xlabel="dn = n_b - n_a", ylabel=r"decay rate $\gamma$ (per bead)",
                title=f"n_a = {n_a:g}: {len(rows)} dimers, N = {int(rows['n_beads'].iloc[0])}")
        top.legend(loc="best", fontsize=8)
        # the wave at the deepest minimum (or at the smallest gamma)
        v = c["v"]
        for k, bead in enumerate(c["beads"]):
            bottom.plot(c["t"] * 1e3, v[:, k], color=f"C{k}", lw=1.4,
                        label=f"bead {bead} (right contact n = {c['exponents'][k]:g})")
        bottom.set(xlabel="time (ms)", ylabel="velocity (m/s)",
                   title=f"run at the {c['what']}:\nn_a = {n_a:g}, n_b = {c['n_b']:g} (dn = {c['dn']:+.3f})")
        bottom.set_ylim(top=1.35 * v.max())   # room for the legend
        bottom.legend(loc="upper left", fontsize=7.5, ncol=2)
    return fig


def key(data) -> str:
    keys = []
    for c in data["columns"]:
        n_a, here, best = c["n_a"], c["minima"], c["best"]
        if here.empty:
            keys.append(f"n_a = {n_a:g}: no significant minimum of gamma(dn) on this grid; smallest "
                        f"gamma {best['gamma']:.2g} at dn = {best['dn']:+g}")
        else:
            keys.append(f"n_a = {n_a:g}: minima at dn = " + ", ".join(
                f"{m.dn_min:+.4f} in [{m.dn_low:+.4f}, {m.dn_high:+.4f}] (gamma {m.gamma_min:.2g})"
                for m in here.itertuples()))
    return "; ".join(keys)
