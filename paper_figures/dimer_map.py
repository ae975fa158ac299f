"""The dimer map (docs/model.md §7.8): the leading pulse's decay rate over (dn, n_a), its minima.

Top, from the dimer map's table (:mod:`studies.dimer_map`): log10 gamma per bead over the
plane of the first exponent ``n_a`` and the step ``dn = n_b - n_a``, one cell per dimer of the
grid; a cell whose gamma is within two standard errors of zero (or below it) is no measurable
decay and is grey, a cell whose fit was cut short by the trail (or whose run failed) is
hatched, a cell not computed is blank. The minima the grid shows
(:func:`studies.dimer_map.map_minima`) are marked in their rows, and above them the minima
that the dimer study's refined scans locate (:func:`studies.dimer.minima` on its table) at
n_a = 2.5 and 4.0. Bottom: the rows as cuts gamma(dn), each n_a in its colour, with the
standard errors, below-resolution values as upper limits and the grid's minima marked.
"""

from __future__ import annotations

import matplotlib.colors as mcolors
import numpy as np
import pandas as pd
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, Rectangle

from paper_figures.context import subplots
from paper_figures.style import MARKERS, PALETTE, SYMBOLS, TEXT, colour
from studies import dimer
from studies.dimer_map import map_minima

NAME = "dimer_map"
CAPTION = ("Exponent dimers (SI convention): decay rate γ per bead of the leading pulse over "
           "the first exponent n_a and the step dn = n_b − n_a (top, log colour scale; grey: γ "
           "below two standard errors, hatched: fit cut short or run failed; blank: not "
           "computed), and each row as a cut γ(dn) (bottom).\n"
           "Black dots mark the minima of γ along dn that the grid shows (to about one grid "
           "step), stars the dimer study's refined minima at n_a = 2.5 and 4.0; dips narrower "
           "than the grid step are missed; the dashed line is the uniform chain, dn = 0.")
GAMMA, DN = SYMBOLS["decay_rate"], SYMBOLS["dimer_step"]
DN_LABEL = f"dimer step {DN} = $n_b - n_a$"
NA_LABEL = "first exponent $n_a$"
#: A decay rate is resolved when it exceeds this many of its standard errors.
RESOLVED_ERRORS = 2.0
#: The cells' states: coloured by log10 gamma, grey (below resolution), hatched (not used).
RESOLVED, BELOW, UNUSED = "resolved", "below", "unused"
BELOW_GREY = "0.82"
HATCH = "////"
#: The n_a at which the dimer study refines its scans.
REFINED_N_A = tuple(dimer.RANGES)
#: The key lists at most this many minima of one n_a (else their number and the deepest).
KEY_MINIMA = 3
#: Where in its row a refined minimum's star sits (share of the row's height above its centre).
STAR_OFFSET = 0.3
#: The colours of the cuts, one per n_a.
CUT_COLOURS = tuple(c for c in PALETTE if c != "#F0E442")


def _cells(values):
    """Cell centres and edges for sorted grid ``values``: a regular lattice at their smallest
    spacing when every value lies on it (the cells between are then not computed), else the
    values themselves with edges half-way between them."""
    values = np.unique(np.round(np.asarray(values, dtype=float), 6))
    if values.size == 1:
        return values, np.array([values[0] - 0.5, values[0] + 0.5])
    step = float(np.min(np.diff(values)))
    lattice = values[0] + step * np.arange(round((values[-1] - values[0]) / step) + 1)
    if np.all(np.min(np.abs(values[:, None] - lattice[None, :]), axis=1) < 1e-6):
        return lattice, np.r_[lattice - step / 2, lattice[-1] + step / 2]
    mid = 0.5 * (values[1:] + values[:-1])
    return values, np.r_[2 * values[0] - mid[0], mid, 2 * values[-1] - mid[-1]]


def cell_state(row) -> str:
    """A point's cell: :data:`RESOLVED` (a trusted fit, gamma above :data:`RESOLVED_ERRORS`
    standard errors), :data:`BELOW` (a trusted fit within them of zero or below) or
    :data:`UNUSED` (a run that did not succeed, or a fit cut short by the trail)."""
    # a row without the flag (a table written before it) counts its fit as kept, as the
    # dimer study reads it
    kept = True if pd.isna(row.get("fit_ok")) else bool(row["fit_ok"])
    if row.get("status") != "success" or not np.isfinite(row.get("gamma", np.nan)) or not kept:
        return UNUSED
    gamma, err = float(row["gamma"]), float(row["gamma_err"])
    return RESOLVED if gamma > 0 and gamma > RESOLVED_ERRORS * err else BELOW


def compute(ctx) -> dict:
    """The map's cells (log10 gamma and state on the (n_a, dn) lattice), its rows, the minima
    the grid shows and the dimer study's refined minima at :data:`REFINED_N_A`."""
    table = ctx.table("dimer_map")
    dn, dn_edges = _cells(table["dn"])
    n_a, n_a_edges = _cells(table["n_a"])
    log_gamma = np.full((n_a.size, dn.size), np.nan)
    state = np.full((n_a.size, dn.size), "", dtype=object)
    rows = table.assign(state=[cell_state(r) for r in table.to_dict("records")])
    for r in rows.itertuples():
        i, j = int(np.argmin(np.abs(n_a - r.n_a))), int(np.argmin(np.abs(dn - r.dn)))
        state[i, j] = r.state
        if r.state == RESOLVED:
            log_gamma[i, j] = np.log10(r.gamma)
    refined = dimer.minima(ctx.table("dimer"))
    return {"rows": rows, "dn": dn, "dn_edges": dn_edges, "n_a": n_a, "n_a_edges": n_a_edges,
            "log_gamma": log_gamma, "state": state, "minima": map_minima(table),
            "refined": refined[refined["n_a"].isin(REFINED_N_A)]}


def _row_colour(k):
    """The colour of the ``k``-th row (n_a in order): the palette without its yellow, which
    is too pale for markers on white (and the map's colours are viridis, not these)."""
    return CUT_COLOURS[k % len(CUT_COLOURS)]


def _draw_map(ax, data):
    """log10 gamma over (dn, n_a), the grey and hatched cells, dn = 0 and the minima."""
    n_a, state = data["n_a"], data["state"]
    dn_edges, n_a_edges = data["dn_edges"], data["n_a_edges"]
    image = ax.pcolormesh(dn_edges, n_a_edges, np.ma.masked_invalid(data["log_gamma"]),
                          cmap="viridis")
    ax.figure.colorbar(image, ax=ax, pad=0.01, label=r"$\log_{10}\gamma$ (per bead)")
    below = np.where(state == BELOW, 1.0, np.nan)
    ax.pcolormesh(dn_edges, n_a_edges, np.ma.masked_invalid(below),
                  cmap=mcolors.ListedColormap([BELOW_GREY]))
    for i, j in zip(*np.nonzero(state == UNUSED), strict=True):
        ax.add_patch(Rectangle((dn_edges[j], n_a_edges[i]), dn_edges[j + 1] - dn_edges[j],
                               n_a_edges[i + 1] - n_a_edges[i], fc="white", ec="0.35",
                               hatch=HATCH, lw=0))
    if dn_edges[0] < 0 < dn_edges[-1]:
        ax.axvline(0.0, color="k", ls="--", lw=0.9)
    found = data["minima"][data["minima"]["found"]]
    ax.plot(found["dn_min"], found["n_a"], "o", ms=5, color="k", mec="white", mew=1.0,
            ls="none")
    heights = np.diff(n_a_edges)
    refined = data["refined"]
    if not refined.empty:
        rise = STAR_OFFSET * heights[[int(np.argmin(np.abs(n_a - v))) for v in refined["n_a"]]]
        ax.plot(refined["dn_min"], refined["n_a"] + rise, "*", ms=6.5, color=colour(1),
                mec="k", mew=0.5, ls="none")
    ax.set_xlim(dn_edges[0], dn_edges[-1])
    ax.set_ylim(n_a_edges[0], n_a_edges[-1])
    ax.set_yticks(n_a, [f"{v:g}" for v in n_a])
    ax.set_ylabel(NA_LABEL)   # dn is read on the cuts' axis below, which it shares
    ax.grid(False)
    ax.set_title(f"(a) decay rate {GAMMA} over ({DN}, $n_a$)", loc="left")
    drawn = [(not found.empty, Line2D([], [], ls="none", marker="o", ms=5, color="k",
                                      mec="white", mew=1.0, label="minimum on the grid")),
             (not refined.empty, Line2D([], [], ls="none", marker="*", ms=6.5, color=colour(1),
                                        mec="k", mew=0.5, label="refined minimum (dimer study)")),
             (dn_edges[0] < 0 < dn_edges[-1],
              Line2D([], [], color="k", ls="--", lw=0.9, label=f"{DN} = 0: uniform chain")),
             ((state == BELOW).any(),
              Patch(fc=BELOW_GREY, label=rf"below resolution: {GAMMA} < 2$\sigma$")),
             ((state == UNUSED).any(), Patch(fc="white", ec="0.35", hatch=HATCH, lw=0.5,
                                             label="fit cut short or run failed")),
             ((state == "").any(), Patch(fc="white", ec="0.6", lw=0.5, label="not computed"))]
    return [handle for shown, handle in drawn if shown]


def _draw_cuts(ax, data):
    """gamma(dn) of every n_a: trusted fits with errors, upper limits, unused fits, minima."""
    rows, n_a = data["rows"], data["n_a"]
    shown = sorted(rows["n_a"].unique())
    handles = []
    for k, value in enumerate(shown):
        here = rows[(rows["n_a"] == value) & (rows["state"] != "")].sort_values("dn")
        tint, marker = _row_colour(k), MARKERS[k % len(MARKERS)]
        ok = here[here["state"] == RESOLVED]
        ax.errorbar(ok["dn"], ok["gamma"], yerr=ok["gamma_err"], fmt=marker, ms=3.5,
                    color=tint, mec="0.15", mew=0.3, elinewidth=0.7, capsize=1.5)
        low = here[here["state"] == BELOW]
        ax.plot(low["dn"], low["gamma"].clip(lower=0) + RESOLVED_ERRORS * low["gamma_err"], "v",
                ms=4, mfc="white", mec=tint, mew=0.9, ls="none")
        handles.append(Line2D([], [], ls="none", marker=marker, ms=4, color=tint, mec="0.15",
                              mew=0.3, label=f"$n_a$ = {value:g}"))
    unused = rows[rows["state"] == UNUSED]
    finite = unused[np.isfinite(unused["gamma"]) & (unused["gamma"] > 0)]
    ax.plot(finite["dn"], finite["gamma"], "s", ms=3.5, mfc="none", mec="0.45", mew=0.7,
            ls="none")
    found = data["minima"][data["minima"]["found"]]
    depth = np.where(found["gamma_min"] > RESOLVED_ERRORS * found["gamma_err"],
                     found["gamma_min"], found["gamma_upper"])
    ax.plot(found["dn_min"], depth, "o", ms=8, mfc="none", mec="k", mew=1.0, ls="none")
    if (data["dn_edges"][0] < 0 < data["dn_edges"][-1]):
        ax.axvline(0.0, color="k", ls="--", lw=0.9)
    ax.set_yscale("log")
    ax.set_xlim(data["dn_edges"][0], data["dn_edges"][-1])
    ax.set(xlabel=DN_LABEL, ylabel=f"decay rate {GAMMA} (per bead)")
    ax.set_title(f"(b) rows of the map as cuts {GAMMA}({DN})", loc="left")
    missing = [v for v in n_a if v in set(shown)
               and not data["minima"][(data["minima"]["n_a"] == v)]["found"].any()]
    if missing:
        ax.text(0.99, 0.04, "partial: no minimum on this grid for $n_a$ = "
                + ", ".join(f"{v:g}" for v in missing), transform=ax.transAxes, ha="right",
                va="bottom", bbox={"boxstyle": "round", "fc": "white", "ec": "0.7"})
    drawn = [(len(rows[rows["state"] == BELOW]) > 0,
              Line2D([], [], ls="none", marker="v", ms=4, mfc="white", mec="0.2", mew=0.9,
                     label=rf"below resolution: {GAMMA} + 2$\sigma$")),
             (len(finite) > 0, Line2D([], [], ls="none", marker="s", ms=3.5, mfc="none",
                                      mec="0.45", mew=0.7, label="fit cut short (not used)")),
             (not found.empty, Line2D([], [], ls="none", marker="o", ms=8, mfc="none", mec="k",
                                      mew=1.0, label="minimum on the grid"))]
    return handles + [handle for shown, handle in drawn if shown]


def plot(data, axes=None):
    """The figure; ``axes``, if given, is a pair (map, cuts) of a figure with a constrained
    layout (the legends go beside, outside)."""
    fig, (map_ax, cut_ax) = subplots(axes, 2, 1, width=TEXT, aspect=0.92, sharex=True)
    map_handles = _draw_map(map_ax, data)
    cut_handles = _draw_cuts(cut_ax, data)
    fig.legend(handles=map_handles, loc="outside right upper")
    fig.legend(handles=cut_handles, loc="outside right lower")
    return fig


def _minimum_text(m) -> str:
    """A grid minimum's place (with its bracket where that spans more than a step on a side)
    and its gamma (or its upper limit, below resolution)."""
    if m.gamma_min > RESOLVED_ERRORS * m.gamma_err:
        depth = f"γ {m.gamma_min:.2g}"
    else:
        depth = f"γ < {m.gamma_upper:.1g}"
    wide = max(m.dn_min - m.dn_low, m.dn_high - m.dn_min) > m.step * (1 + 1e-6)
    return f"{m.dn_min:+.2f}" + (f" in [{m.dn_low:+.2f}, {m.dn_high:+.2f}]" if wide else "") \
        + f" ({depth})"


def key(data) -> str:
    """Per n_a the grid's minima of gamma(dn) (up to :data:`KEY_MINIMA` of them, else their
    number and the deepest), with the grid's step."""
    minima = data["minima"]
    parts = []
    for n_a, here in minima.groupby("n_a"):
        found = here[here["found"]]
        if found.empty:
            text = "none on the grid"
        elif len(found) <= KEY_MINIMA:
            text = ", ".join(_minimum_text(m) for m in found.itertuples())
        else:
            deepest = found.loc[found["gamma_min"].idxmin()]
            text = f"{len(found)} minima, the deepest {_minimum_text(deepest)}"
        parts.append(f"n_a = {n_a:g}: {text}")
    step = minima["step"].min()
    return ("minima of γ(dn) on the grid, dn (γ per bead): " + "; ".join(parts)
            + (f"; bracket: one grid step ({step:.2g}) either side unless given"
               if np.isfinite(step) else ""))
