"""The decay rate of exponent disorder and its law log gamma = alpha log eps + B n_mean + C
(docs/model.md §7.7).

From the disorder study's table (:mod:`studies.disorder`): gamma per bead against the disorder
strength eps for each mean exponent, every seed and the seed mean, with the law fitted by
:func:`studies.disorder.fit_law` (least squares on log gamma, standard errors from the
residual variance); right, gamma against n_mean at each eps with the same law.
"""

from __future__ import annotations

import matplotlib.ticker
import numpy as np

from paper_figures.context import subplots
from studies.disorder import fit_law, law_rows

NAME = "disorder_law"
CAPTION = ("Leading-pulse decay rate gamma (per bead) of exponent disorder against ε (left) and n̄ (right): "
           "single seeds (dots), seed means (error bars), the fitted law log gamma = alpha log ε + B n̄ + C.\n"
           "Parallel straight lines on log-log axes mean the law holds; alpha is their slope, B the vertical "
           "shift per unit n̄ (on the log scale).")


def seed_means(ok):
    """Mean gamma over seeds per (n_mean, eps), with its error: the seeds' standard error, or
    the single fit's ``gamma_err`` when there is one seed."""
    rows = []
    for (n_mean, eps), g in ok.groupby(["n_mean", "eps"]):
        k = len(g)
        err = g["gamma"].std(ddof=1) / np.sqrt(k) if k > 1 else float(g["gamma_err"].iloc[0])
        rows.append((n_mean, eps, g["gamma"].mean(), err, k))
    return rows


def compute(ctx) -> dict:
    """The law's rows of the disorder study, their seed means and the fitted law (or why none)."""
    table = ctx.table("disorder")
    ok = law_rows(table)   # the law's range, trusted fits (the breakdown is the study's table)
    dropped = int((table["status"] == "success").sum()) - len(ok)
    try:
        law, failure = fit_law(table), None
    except ValueError as error:
        law, failure = None, str(error)
    return {"rows": ok, "dropped": dropped, "law": law, "failure": failure,
            "means": seed_means(ok), "n_values": sorted(ok["n_mean"].unique()),
            "eps_values": sorted(ok["eps"].unique())}


def plot(data, axes=None):
    ok, law, failure, means = data["rows"], data["law"], data["failure"], data["means"]
    n_values, eps_values = data["n_values"], data["eps_values"]
    fig, (by_eps, by_n) = subplots(axes, 1, 2, figsize=(10.5, 4.3))
    eps_grid = np.geomspace(min(eps_values) / 1.3, max(eps_values) * 1.3, 50)
    n_grid = np.linspace(min(n_values) - 0.15, max(n_values) + 0.15, 50)
    for k, n_mean in enumerate(n_values):
        c = f"C{k}"
        seeds = ok[ok["n_mean"] == n_mean]
        by_eps.loglog(seeds["eps"], seeds["gamma"], ".", color=c, alpha=0.35, ms=5)
        m = np.array([r[1:4] for r in means if r[0] == n_mean])
        by_eps.errorbar(m[:, 0], m[:, 1], yerr=m[:, 2], fmt="o", color=c, ms=5, capsize=3,
                        label=f"n̄ = {n_mean:g}")
        if law:
            by_eps.plot(eps_grid, np.exp(law["alpha"] * np.log(eps_grid) + law["B"] * n_mean
                                         + law["C"]), "-", color=c, lw=1.2)
    for k, eps in enumerate(eps_values):
        c = f"C{k + len(n_values)}"
        m = np.array([(r[0], r[2], r[3]) for r in means if r[1] == eps])
        by_n.errorbar(m[:, 0], m[:, 1], yerr=m[:, 2], fmt="s", color=c, ms=5, capsize=3,
                      label=f"ε = {eps:g}")
        if law:
            by_n.plot(n_grid, np.exp(law["alpha"] * np.log(eps) + law["B"] * n_grid + law["C"]),
                      "-", color=c, lw=1.2)
    by_n.set_yscale("log")
    if law:
        fig.suptitle(r"fitted law: ln $\gamma$ = $\alpha$ ln ε + B n̄ + C with "
                     rf"$\alpha$ = {law['alpha']:.2f} ± {law['alpha_err']:.2f}, "
                     f"B = {law['B']:.2f} ± {law['B_err']:.2f}, C = "
                     f"{law['C']:.2f} ± {law['C_err']:.2f} ({law['points']} runs, rms "
                     rf"{law['residual']:.2f} in ln $\gamma$)", fontsize=10)
        title = "lines: the fitted law"
    else:
        fig.suptitle(f"no law fit: {failure}", fontsize=9.5)
        title = "no law fit on this grid"
    gammas = ok["gamma"].to_numpy(float)
    for ax in (by_eps, by_n):
        ax.set_ylim(gammas.min() / 1.6, gammas.max() * 1.6)
    by_eps.set_xlim(eps_grid[0], eps_grid[-1])
    by_eps.set_xticks(eps_values, [f"{e:g}" for e in eps_values])
    by_eps.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    by_n.set_xlim(n_grid[0], n_grid[-1])
    by_eps.set(xlabel="disorder strength ε", ylabel=r"decay rate $\gamma$ (per bead)",
               title=rf"$\gamma$ against ε; {title}")
    by_n.set(xlabel="mean exponent n̄", ylabel=r"decay rate $\gamma$ (per bead)",
             title=rf"$\gamma$ against n̄ (seed means); {title}")
    by_eps.legend(loc="lower right")
    by_n.legend(loc="center left", bbox_to_anchor=(1.0, 0.5))
    return fig


def key(data) -> str:
    law, failure, means, dropped = data["law"], data["failure"], data["means"], data["dropped"]
    note = (f" ({dropped} successful rows outside the law's range, flagged, without gamma > 0 "
            "or transfer runs left out)") if dropped else ""
    if law:
        return (f"log gamma = alpha log ε + B n̄ + C: alpha = {law['alpha']:.3f} ± {law['alpha_err']:.3f}, "
                f"B = {law['B']:.3f} ± {law['B_err']:.3f}, C = {law['C']:.3f} ± {law['C_err']:.3f} "
                f"({law['points']} runs, rms residual {law['residual']:.2f} in ln gamma){note}")
    slopes = []
    for n_mean in data["n_values"]:
        m = np.array([r[1:3] for r in means if r[0] == n_mean])
        if len(m) >= 2:
            slopes.append(f"d ln gamma / d ln ε = {np.polyfit(np.log(m[:, 0]), np.log(m[:, 1]), 1)[0]:.2f} "
                          f"at n̄ = {n_mean:g}")
    return f"no law fit on this grid ({failure}); " + "; ".join(slopes) + note

