"""The engine's validation (docs/model.md §3 and §8), from the validation study: the energy
drift of every integrator over a run, the convergence orders of the fixed-step schemes, and
the seed-to-seed spread of the disordered chains' decay rate γ."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.lines import Line2D

import sim
from paper_figures.style import METHOD_NAMES, PALETTE, TEXT, figure_size
from studies import validation

NAME = "validation"
CAPTION = ("(a) Relative energy drift |E(t) − E(0)|/E(0) of every integrator over a run on a struck "
           "steel Hertz chain (adaptive: rtol 10⁻⁸; fixed step: 20 steps per bead transit); "
           "(b) convergence of the fixed-step schemes; (c) γ of each seed over its point's mean, "
           "disordered chains.\n"
           "The symplectic schemes (dashed) stay bounded (velocity Verlet's error oscillates with "
           "the pulse's position between beads) while the adaptive ones (solid) drift; in "
           "(b) grey lines are slopes 2 and 4, the legend the observed orders; in (c) bars are ±1 "
           "standard deviation over the seeds.")
#: Colour and marker of every method, as on the work-precision charts.
METHOD_STYLES = {"RK45": (PALETTE[5], "v"), "DOP853": (PALETTE[0], "s"),
                 "LSODA": (PALETTE[4], "D"), "Radau": (PALETTE[4], "^"),
                 "BDF": (PALETTE[6], "p"), "VODE": (PALETTE[7], "X"),
                 "verlet": (PALETTE[1], "o"), "pefrl": (PALETTE[3], "h"),
                 "blanes_moan": (PALETTE[2], "P")}
#: The convergence cases as the legend names them, and their markers.
CASES = {"smooth": ("smooth", "o"), "two-body": ("two-body", "s"), "striker": ("struck", "^")}
#: The kinds of scheme as the key names them.
KIND_NAMES = {"fixed-step": "symplectic", "adaptive": "adaptive"}
#: The slope guides of panel (b): order and line style.
GUIDES = {2: "--", 4: ":"}


def compute(ctx) -> dict:
    """The drift table, the convergence orders (:func:`studies.validation.convergence_orders`)
    and the seed spread of the disorder table (:func:`studies.validation.seed_spread`)."""
    drift = ctx.table("validation")
    return {"drift": drift, "worst": validation.worst_final_drift(drift),
            "convergence": validation.convergence_orders(quick=ctx.quick),
            "spread": validation.seed_spread(ctx.table("disorder"))}


def plot(data, axes=None):
    """(a) the drift over the run, (b) the convergence, (c) the seed spread of γ; ``axes``, if
    given, those three (the figure is the first one's)."""
    if axes is None:
        fig = plt.figure(figsize=figure_size(TEXT, 0.9))
        grid = fig.add_gridspec(2, 2, height_ratios=(1.4, 1))
        axes = (fig.add_subplot(grid[0, 0]), fig.add_subplot(grid[0, 1]),
                fig.add_subplot(grid[1, :]))
    else:
        fig = axes[0].figure
    drift, orders, spread = axes
    _plot_drift(drift, data["drift"])
    _plot_convergence(orders, data["convergence"])
    _plot_spread(spread, data["spread"])
    return fig


def _plot_drift(ax, table):
    """Panel (a): one line per method over the sampled fractions of the run."""
    ok = table[table["status"] == "success"]
    for method in sim.METHODS:
        rows = ok[ok["method"] == method]
        if rows.empty:
            continue
        colour, marker = METHOD_STYLES[method]
        fixed = method in sim.FIXED_STEP_METHODS
        drift = rows.iloc[0][list(validation.DRIFT_COLUMNS)].to_numpy(float)
        ax.plot(validation.FRACTIONS, np.where(drift > 0, drift, np.nan), color=colour,
                marker=marker, ms=3.5, lw=0.9, ls="--" if fixed else "-",
                mfc="none" if fixed else colour, mec="k" if colour == PALETTE[6] else colour,
                mew=0.7, label=METHOD_NAMES[method])
    missing = sorted(set(sim.METHODS) - set(ok["method"]))
    if missing:
        ax.text(0.03, 0.03, "partial data: no successful run of "
                + ", ".join(METHOD_NAMES[m] for m in missing), transform=ax.transAxes)
    n_beads = int(table["n_beads"].iloc[0]) if len(table) else 0
    ax.set(yscale="log", xlim=(0, 1.02), xlabel=r"time $t/t_{\mathrm{end}}$",
           ylabel=r"energy drift $|E(t) - E(0)|\,/\,E(0)$",
           title=f"(a) energy drift, Hertz chain, N = {n_beads}")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=3, handlelength=2.4,
              columnspacing=1.0)


def _plot_convergence(ax, orders):
    """Panel (b): error against the step per scheme and case, the fitted power laws, the
    slope guides and a legend table of the observed orders."""
    schemes = list(sim.FIXED_STEP_METHODS)
    for (case, method), rows in orders.groupby(["case", "method"], sort=False):
        colour, marker = METHOD_STYLES[method][0], CASES[case][1]
        ax.plot(rows["dt"], rows["fitted"], color=colour, lw=0.7, alpha=0.7)
        ax.plot(rows["dt"], rows["error"], ls="none", marker=marker, color=colour, ms=4)
    if len(orders):
        # short guides in the empty lower right: below the smallest error, over the largest steps
        dt = orders["dt"].max() * np.array([0.4, 1.0])
        for order, style in GUIDES.items():
            ax.plot(dt, orders["error"].min() / 3 * (dt / dt[0]) ** order, color="0.45",
                    ls=style, lw=0.9)
    else:
        ax.text(0.05, 0.05, "partial data: no convergence rows", transform=ax.transAxes)
    ax.set(xscale="log", yscale="log", xlabel=r"step $\Delta t$ (units of $m = a = 1$)",
           ylabel=r"final velocity error / $v_{\max}$", title="(b) convergence, fixed step")
    # a table of the observed orders: the schemes in the first column (their colours), a
    # column per case (its marker), each cell the order measured there
    blank = Line2D([], [], ls="none")
    handles = [blank] + [Line2D([], [], color=METHOD_STYLES[m][0], lw=1.2) for m in schemes]
    labels = [""] + [METHOD_NAMES[m] for m in schemes]
    for case, (name, marker) in CASES.items():
        handles.append(blank)
        labels.append(name)
        for method in schemes:
            row = orders[(orders["case"] == case) & (orders["method"] == method)]
            handles.append(Line2D([], [], ls="none", marker=marker, ms=4,
                                  color=METHOD_STYLES[method][0]))
            labels.append(f"{row['observed'].iloc[0]:.2f}" if len(row) else "–")
    # the slope guides' legend sits inside, over the empty upper left; the table below
    guides = ax.legend([Line2D([], [], color="0.45", ls=s, lw=0.9) for s in GUIDES.values()],
                       [f"slope {p}" for p in GUIDES], loc="upper left", handlelength=2.2)
    ax.add_artist(guides)
    ax.legend(handles, labels, ncol=1 + len(CASES), loc="upper center",
              bbox_to_anchor=(0.5, -0.2), handlelength=1.2, columnspacing=0.9,
              title="observed order")

def _plot_spread(ax, spread):
    """Panel (c): γ over its seeds' mean per seed, grouped by ε, one colour per n̄."""
    if spread.empty:
        ax.text(0.5, 0.5, "partial data: no (ε, n̄) point of the disorder table has two "
                "seeds with a trusted fit", transform=ax.transAxes, ha="center")
        ax.set(xlabel=r"disorder $\varepsilon$", ylabel=r"$\gamma\,/\,\langle\gamma\rangle$")
        return
    eps = sorted(spread["eps"].unique())
    means = sorted(spread["n_mean"].unique())
    colours = plt.get_cmap("viridis")(np.linspace(0.0, 0.85, len(means)))
    width = 0.7 / len(means)   # each ε's share of the axis, split among the n̄
    for j, (n_mean, colour) in enumerate(zip(means, colours, strict=True)):
        rows = spread[spread["n_mean"] == n_mean]
        centre = rows["eps"].map(eps.index) + (j - (len(means) - 1) / 2) * width
        seeds = rows.groupby("eps")["seed"].rank().to_numpy() - 1
        count = rows["seeds"].to_numpy()
        jitter = (seeds - (count - 1) / 2) / np.maximum(count - 1, 1) * 0.5 * width
        points = rows.drop_duplicates("eps")
        ax.errorbar(points["eps"].map(eps.index) + (j - (len(means) - 1) / 2) * width,
                    np.ones(len(points)), yerr=points["cv"], fmt="none", ecolor=colour,
                    elinewidth=1.0, capsize=2.5)
        ax.plot(centre + jitter, rows["ratio"], ls="none", marker="o", ms=4, color=colour,
                mec="k", mew=0.4, label=rf"$\bar{{n}} = {n_mean:g}$")
    ax.axhline(1.0, color="0.45", lw=0.7, zorder=0)
    seeds = sorted(set(spread["seeds"]))
    counted = f"{seeds[0]}" if len(seeds) == 1 else f"{seeds[0]}–{seeds[-1]}"
    ax.set(xticks=range(len(eps)), xticklabels=[f"{e:g}" for e in eps],
           xlim=(-0.5, len(eps) - 0.5), xlabel=r"disorder $\varepsilon$",
           ylabel=r"$\gamma\,/\,\langle\gamma\rangle_{\mathrm{seeds}}$",
           title=f"(c) decay rate per seed over its mean ({counted} seeds per point)")
    ax.legend(loc="center left", bbox_to_anchor=(1.0, 0.5))


def key(data) -> str:
    worst, orders, spread = data["worst"], data["convergence"], data["spread"]
    parts = []
    if worst:
        parts.append("worst final relative energy drift: " + " vs ".join(
            f"{drift:.1e} {KIND_NAMES[kind]} ({METHOD_NAMES[method]})"
            for kind, (method, drift) in sorted(worst.items(), reverse=True)))
    smooth = orders.drop_duplicates(["case", "method"])
    smooth = smooth[smooth["case"] == "smooth"]
    if len(smooth):
        parts.append("observed orders on the smooth case: " + ", ".join(
            f"{METHOD_NAMES[r.method]} {r.observed:.2f}" for r in smooth.itertuples()))
    points = spread.drop_duplicates(["n_mean", "eps"])
    if len(points):
        parts.append(f"seed spread of γ: coefficient of variation {100 * points['cv'].median():.1f}% "
                     f"(median; max {100 * points['cv'].max():.1f}%) over {len(points)} (ε, n̄) "
                     "points")
    return "; ".join(parts) if parts else "no successful rows"
