"""The decay rate of exponent disorder and its law ln gamma = alpha ln eps + B n_mean + C
(docs/model.md §7.7).

From the disorder study's table (:mod:`studies.disorder`): gamma per bead against the disorder
strength eps for each mean exponent, every seed and the seed mean, with the law fitted by
:func:`studies.disorder.fit_law` (least squares on ln gamma, standard errors from the
residual variance); right, gamma against n_mean at each eps with the same law. Where the grid
holds too few trusted runs for the law, the axes say so and show the data alone.
"""

from __future__ import annotations

import matplotlib.ticker
import numpy as np

from paper_figures.context import subplots
from paper_figures.style import MARKERS, SYMBOLS, TEXT, colour
from studies.disorder import fit_law, law_rows

NAME = "disorder_law"
CAPTION = ("Leading-pulse decay rate γ (per bead) of exponent disorder against ε (left) and n̄ "
           "(right): single seeds (open markers), seed means (filled, error bars: the seeds' "
           "standard error), and the fitted law ln γ = α ln ε + B n̄ + C (lines).\n"
           "Parallel straight lines on log-log axes mean the law holds; α is their slope, "
           "B the vertical shift per unit n̄ (on the log scale).")
GAMMA, EPS, NBAR = SYMBOLS["decay_rate"], SYMBOLS["disorder"], SYMBOLS["mean_exponent"]
GAMMA_LABEL = f"decay rate {GAMMA} (per bead)"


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


def law_gamma(law, eps, n_mean):
    """gamma of the fitted ``law`` at ``eps`` and ``n_mean`` (arrays broadcast)."""
    return np.exp(law["alpha"] * np.log(eps) + law["B"] * n_mean + law["C"])


def _law_heading(law) -> str:
    """The fitted law and its coefficients, two lines."""
    values = ",   ".join(f"{symbol} = {law[name]:.2f} ± {law[name + '_err']:.2f}".replace("-", "−")
                         for name, symbol in (("alpha", r"$\alpha$"), ("B", "$B$"), ("C", "$C$")))
    return (rf"fitted law: ln {GAMMA} = $\alpha$ ln {EPS} + $B$ {NBAR} + $C$ "
            f"({law['points']} runs, rms {law['residual']:.2f} in ln {GAMMA})\n{values}")


def _partial_note(data) -> str:
    """Why no law is drawn: the trusted runs the grid holds against what the fit needs."""
    return (f"partial data, no law fitted:\n{len(data['rows'])} trusted runs at "
            f"{len(data['n_values'])} {NBAR} and {len(data['eps_values'])} {EPS};\n"
            f"the fit needs 5 runs at 2 {NBAR} and 2 {EPS} at least")


def plot(data, axes=None):
    ok, law, means = data["rows"], data["law"], data["means"]
    n_values, eps_values = data["n_values"], data["eps_values"]
    fig, (by_eps, by_n) = subplots(axes, 1, 2, width=TEXT, aspect=0.46)
    if ok.empty:   # nothing to draw: the note alone
        by_eps.text(0.5, 0.5, _partial_note(data), ha="center", va="center",
                    transform=by_eps.transAxes)
        for ax in (by_eps, by_n):
            ax.set_axis_off()
        return fig
    eps_grid = np.geomspace(min(eps_values) / 1.3, max(eps_values) * 1.3, 50)
    n_grid = np.linspace(min(n_values) - 0.15, max(n_values) + 0.15, 50)
    for k, n_mean in enumerate(n_values):
        c, marker = colour(k), MARKERS[k % len(MARKERS)]
        seeds = ok[ok["n_mean"] == n_mean]
        by_eps.plot(seeds["eps"], seeds["gamma"], marker, mfc="none", mec=c, ms=5, mew=0.7,
                    ls="none", alpha=0.8)
        m = np.array([r[1:4] for r in means if r[0] == n_mean])
        by_eps.errorbar(m[:, 0], m[:, 1], yerr=m[:, 2], fmt=marker, color=c, ms=4, capsize=2.5,
                        elinewidth=0.8, label=f"{NBAR} = {n_mean:g}")
        if law:
            by_eps.plot(eps_grid, law_gamma(law, eps_grid, n_mean), "-", color=c, lw=0.9)
    for k, eps in enumerate(eps_values):
        c, marker = colour(k + len(n_values)), MARKERS[(k + len(n_values)) % len(MARKERS)]
        m = np.array([(r[0], r[2], r[3]) for r in means if r[1] == eps])
        by_n.errorbar(m[:, 0], m[:, 1], yerr=m[:, 2], fmt=marker, color=c, ms=4, capsize=2.5,
                      elinewidth=0.8, label=f"{EPS} = {eps:g}")
        if law:
            by_n.plot(n_grid, law_gamma(law, eps, n_grid), "-", color=c, lw=0.9)
    # legend entries of what every colour shares: a single seed, a seed mean, the law
    grey = "0.35"
    by_eps.plot([], [], "o", mfc="none", mec=grey, ms=5, mew=0.7, ls="none", label="single seed")
    by_eps.errorbar([], [], yerr=[], fmt="o", color=grey, ms=4, capsize=2.5, elinewidth=0.8,
                    label="seed mean")
    if law:
        by_eps.plot([], [], "-", color=grey, lw=0.9, label="fitted law")
        fig.suptitle(_law_heading(law))
    else:
        by_eps.text(0.97, 0.04, _partial_note(data), ha="right", va="bottom",
                    transform=by_eps.transAxes)
    gammas = ok["gamma"].to_numpy(float)
    below = 1.8 if law else 12.0   # without a law: room for the note below the data
    for ax in (by_eps, by_n):
        ax.set_yscale("log")
        ax.set_ylim(gammas.min() / below, gammas.max() * 2.5)
    by_eps.set_xscale("log")
    by_eps.set_xlim(eps_grid[0], eps_grid[-1])
    by_eps.set_xticks(eps_values, [f"{e:g}" for e in eps_values])
    by_eps.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    by_n.set_xlim(n_grid[0], n_grid[-1])
    by_eps.set(xlabel=f"disorder strength {EPS}", ylabel=GAMMA_LABEL,
               title=f"(a) {GAMMA} against {EPS}")
    by_n.set(xlabel=f"mean exponent {NBAR}", ylabel=GAMMA_LABEL,
             title=f"(b) {GAMMA} against {NBAR} (seed means)")
    handles, labels = by_eps.get_legend_handles_labels()
    order = sorted(range(len(labels)), key=lambda k: not labels[k].startswith(NBAR))
    by_eps.legend([handles[k] for k in order], [labels[k] for k in order], loc="upper left")
    by_n.legend(loc="upper right")
    return fig


def key(data) -> str:
    law, failure, means, dropped = data["law"], data["failure"], data["means"], data["dropped"]
    note = (f" ({dropped} successful rows outside the law's range, flagged, without γ > 0 "
            "or transfer runs left out)") if dropped else ""
    if law:
        return (f"ln γ = α ln ε + B n̄ + C: α = {law['alpha']:.3f} ± {law['alpha_err']:.3f}, "
                f"B = {law['B']:.3f} ± {law['B_err']:.3f}, C = {law['C']:.3f} ± "
                f"{law['C_err']:.3f} ({law['points']} runs, rms residual "
                f"{law['residual']:.2f} in ln γ){note}")
    slopes = []
    for n_mean in data["n_values"]:
        m = np.array([r[1:3] for r in means if r[0] == n_mean])
        if len(m) >= 2:
            slope = np.polyfit(np.log(m[:, 0]), np.log(m[:, 1]), 1)[0]
            slopes.append(f"d ln γ / d ln ε = {slope:.2f} at n̄ = {n_mean:g}")
    return f"no law fit on this grid ({failure}); " + "; ".join(slopes) + note
