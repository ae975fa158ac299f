"""The reflected energy fraction over (n1, n2) and its collapse onto (n1 - p)/(n2 - p)
(docs/model.md §7.3)."""

from __future__ import annotations

import matplotlib.ticker as mticker
import numpy as np

from paper_figures.context import subplots
from paper_figures.style import PALETTE, TEXT
from studies.interface import collapse_misfit, fit_pivot

NAME = "interface_map"
CAPTION = """Reflected energy fraction of exponent interfaces n₁ → n₂ (SI): (a) map, (b) collapse
on (n₁ - p)/(n₂ - p) at the fitted pivot p (constant on the dotted lines), (c) the misfit in p."""
#: The reflected energy fraction, as the axes name it.
FRACTION = r"$E_\mathrm{refl}/E_\mathrm{in}$"


def compute(ctx) -> dict:
    """The study's runs, their map over (n1, n2), the fitted pivot and the misfit against p."""
    table = ctx.table("interface")
    ok = table[(table["status"] == "success") & np.isfinite(table["E_refl_frac"])]
    fit = fit_pivot(table)
    n1, n2, y = (ok[c].to_numpy(float) for c in ("n1", "n2", "E_refl_frac"))
    # the map: rows n2, columns n1
    grid = ok.pivot_table(index="n2", columns="n1", values="E_refl_frac")
    # the map's rows and columns are the regular grid's: single extra points (the interfaces
    # described in detail) would add rows of holes
    full = grid.notna()
    grid = grid.loc[full.mean(axis=1) >= 0.5, full.mean(axis=0) >= 0.5]
    # the criterion fit_pivot minimises, against p
    upper = min(n1.min(), n2.min()) - 1e-3
    trial = np.linspace(0.0, upper, 300)
    values = np.array([collapse_misfit(q, n1, n2, y) for q in trial])
    flat = np.ptp(values) <= 1e-12 * max(values.max(), 1e-300)   # p is then not determined
    return {"n1": n1, "n2": n2, "y": y, "fit": fit, "grid": grid,
            "x": (n1 - fit["p"]) / (n2 - fit["p"]),   # the collapse variable
            "trial": trial, "misfit": values, "flat": flat}


def plot(data, axes=None):
    """The map, the collapse and the misfit; ``axes``, if given, three of them."""
    n1, y, x, fit, grid = data["n1"], data["y"], data["x"], data["fit"], data["grid"]
    p = fit["p"]
    fig, (mapping, collapse, misfit) = subplots(axes, 1, 3, width=TEXT, aspect=0.36,
                                                gridspec_kw={"width_ratios": [1.1, 1.1, 0.9]})
    x1, x2 = grid.columns.to_numpy(float), grid.index.to_numpy(float)
    image = mapping.pcolormesh(x1, x2, grid.to_numpy(), shading="nearest", cmap="viridis",
                               vmin=0.0, vmax=float(np.nanmax(grid.to_numpy())))
    bar = fig.colorbar(image, ax=mapping, pad=0.02, label=FRACTION)
    if min(grid.shape) >= 5:   # contours of a coarse grid would only show the interpolation
        levels = [level for level in (0.05, 0.1, 0.2, 0.4, 0.6, 0.8) if level < np.nanmax(y)]
        lines = mapping.contour(x1, x2, grid.to_numpy(), levels=levels, colors="w",
                                linewidths=0.8)
        bar.add_lines(lines)   # the levels read off the colour bar, not crowded on the map
    if grid.size <= 16:   # a coarse (quick) grid: print the values
        for (b, a), value in np.ndenumerate(grid.to_numpy()):
            if np.isfinite(value):
                mapping.text(x1[a], x2[b], f"{value:.2f}", ha="center", va="center",
                             color="w" if value < 0.5 * np.nanmax(y) else "k")
    # straight lines through (p, p): the collapse variable is constant on each
    lo, hi = min(x1.min(), x2.min()), max(x1.max(), x2.max())
    for ratio in np.geomspace(x.min(), x.max(), 7)[1:-1]:
        ends = np.array([lo, hi])
        mapping.plot(ends, p + (ends - p) / ratio, color="0.85", ls=":", lw=0.9)
    mapping.set(xlim=(x1.min() - 0.25, x1.max() + 0.25), ylim=(x2.min() - 0.25, x2.max() + 0.25),
                xticks=x1[::_tick_stride(x1)], yticks=x2[::_tick_stride(x2)],
                xlabel=r"$n_1$ (before the interface)", ylabel=r"$n_2$ (after it)",
                title=f"(a) reflected fraction, {len(y)} runs")
    mapping.grid(False)

    # the collapse
    points = collapse.scatter(x, y, c=n1, cmap="plasma", s=24, edgecolor="k", linewidths=0.5,
                              zorder=2)
    fig.colorbar(points, ax=collapse, pad=0.02, label=r"$n_1$")
    collapse.set_xscale("log")
    collapse.xaxis.set_major_locator(mticker.LogLocator(subs=(1.0, 2.0, 5.0)))
    collapse.xaxis.set_major_formatter(mticker.ScalarFormatter())
    collapse.xaxis.set_minor_locator(mticker.NullLocator())
    collapse.set(xlabel=rf"$(n_1 - p)/(n_2 - p)$, $p = {p:.3f}$", ylabel=FRACTION,
                 title=r"(b) collapse: $n_1 > n_2$ reflects")

    # the criterion the pivot fit minimises, against p
    misfit.plot(data["trial"], data["misfit"], color=PALETTE[0], label="misfit")
    misfit.axvline(p, color=PALETTE[3], lw=1, label=rf"$p = {p:.3f}$")
    if np.isfinite(fit["p_low"]) and fit["p_high"] > fit["p_low"]:
        misfit.axvspan(fit["p_low"], fit["p_high"], color=PALETTE[3], alpha=0.15, lw=0,
                       label=f"{fit['confidence']:.0%} interval")
    misfit.set(xlabel=r"pivot $p$", ylabel="residual of one smooth curve",
               title="(c) collapse misfit")
    if data["flat"]:
        misfit.text(0.5, 0.22, "flat in $p$:\nthis grid does not\ndetermine $p$", ha="center",
                    transform=misfit.transAxes, color="0.3")
    misfit.legend(loc="upper center")
    return fig


def _tick_stride(values) -> int:
    """Every how many grid values to tick, so that at most six labels share an axis."""
    return max(1, -(-len(values) // 6))


def _interval(fit) -> str:
    return f"[{fit['p_low']:.3f}, {fit['p_high']:.3f}]"


def key(data) -> str:
    fit, y, n1, n2, flat = data["fit"], data["y"], data["n1"], data["n2"], data["flat"]
    p, interval, largest = fit["p"], _interval(fit), np.argmax(y)
    return (f"pivot p = {p:.3f}, 95% interval {interval} (bootstrap, {fit['points']} runs"
            + ("; misfit flat in p: undetermined on this grid" if flat else "") + "); "
            f"largest reflection {y.max():.3f} at n1 = {n1[largest]:g}, n2 = {n2[largest]:g}")

