"""Combined mass and exponent interface (docs/model.md §7.6): the reflection map, its onset line."""

from __future__ import annotations

from fractions import Fraction

import matplotlib.colors as mcolors
import matplotlib.pyplot as plt
import numpy as np

from paper_figures.context import subplots
from paper_figures.style import PALETTE, SYMBOLS, TEXT
from studies import combined

NAME = "combined_map"
CAPTION = ("Reflected energy share E_refl/E_in of the interface n1 = 3.0, m1 → n2 = 3.0 + Δn, m2 "
           "(SI) over Δn and m2/m1 (left, coarse grid), with the onset line where reflection "
           "sets in (white); right, the effective mass m_eff read back from every run.\n"
           "Left of the onset line (1% of E_in reflected; bars: the search's bracket) the "
           "right-hand quasi-particle of m_qp beads is lighter than a left bead and nothing "
           "comes back; on it m_qp m2 = m1; m_eff = m1 (1 + r)/(1 - r), r = √(E_refl/E_in).")
DN_LABEL = rf"interface step {SYMBOLS['interface_step']} = $n_2 - n_1$"
RATIO_LABEL = r"mass ratio $m_2/m_1$ (log scale)"
SHARE = r"$E_{\mathrm{refl}}/E_{\mathrm{in}}$"
BALANCE = r"($m_{\mathrm{qp}}\,m_2 = m_1$)"
#: At most this many cells get their value printed, in the upper part of the cell (this share
#: of a Δn step above its centre: the onsets sit on the centre line).
PRINTED_CELLS = 30
VALUE_OFFSET = 0.27
#: The colours of Δn on the effective-mass panel: blue (< 0), grey (0), vermilion (> 0).
DN_COLOURS = mcolors.LinearSegmentedColormap.from_list("dn", [PALETTE[0], "0.75", PALETTE[3]])


def _edges(centres, default_step):
    """Cell edges around sorted grid centres (a single centre gets ``default_step``)."""
    c = np.asarray(centres, dtype=float)
    if c.size == 1:
        return np.array([c[0] - default_step / 2, c[0] + default_step / 2])
    mid = 0.5 * (c[1:] + c[:-1])
    return np.r_[2 * c[0] - mid[0], mid, 2 * c[-1] - mid[-1]]


def _dn(value):
    """``value`` without the sign of a rounding-level zero (no "-0.0" in labels)."""
    return round(float(value), 9) + 0.0


def _dn_label(value) -> str:
    """A Δn tick label: signed, with a typographic minus, and 0 unsigned."""
    value = _dn(value)
    return f"{value:+.1f}".replace("-", "\N{MINUS SIGN}") if value else "0"


def _ratio_label(log2_ratio):
    """``m2/m1`` as a fraction: 1/8, 1/2, 1, 4 ..."""
    return str(Fraction(2.0**log2_ratio).limit_denominator(64))


def _runs_of_neighbours(values, step):
    """Index runs of sorted ``values`` whose neighbours lie at most ``step`` apart (a line
    joins the points of a run, never across a gap)."""
    cut = np.flatnonzero(np.diff(values) > 1.5 * step) + 1
    return np.split(np.arange(len(values)), cut)


def compute(ctx) -> dict:
    """The study's runs, their map over (Δn, log2 m2/m1) on the coarse grid, and the onsets."""
    table = ctx.table("combined")
    ok = table[(table["status"] == "success") & np.isfinite(table["E_refl_frac"])]
    found = combined.balance(table)
    # the map shows the coarse grid (a search's refined ratios differ per dn: holes in a map)
    coarse = ok[ok["stage"] == "coarse"] if "stage" in ok else ok
    grid = coarse.pivot_table(index="dn", columns="mass_ratio", values="E_refl_frac")
    return {"rows": ok, "dn": grid.index.to_numpy(float),
            "x": np.log2(grid.columns.to_numpy(float)), "values": grid.to_numpy(),
            "dn_step": float(np.min(np.diff(combined.GRID_DN))),
            "x_step": float(np.min(np.diff(np.log2(combined.GRID_RATIO)))),
            "found": found, "inside": found[~found["below_grid"].astype(bool)],
            "below": found[found["below_grid"].astype(bool)]}


def _draw_map(ax, data):
    """The reflection map with its values, the onset line and the onsets below the grid."""
    dn, x, values = data["dn"], data["x"], data["values"]
    dn_step, x_step, inside, below = data["dn_step"], data["x_step"], data["inside"], data["below"]
    top = float(np.nanmax(values))
    image = ax.pcolormesh(_edges(x, x_step), _edges(dn, dn_step), values, cmap="viridis",
                          vmin=0.0, vmax=top)
    ax.figure.colorbar(image, ax=ax, pad=0.02, label=SHARE)
    if values.size <= PRINTED_CELLS:
        for (i, j), value in np.ndenumerate(values):
            if np.isfinite(value):
                ax.text(x[j], dn[i] + VALUE_OFFSET * dn_step, f"{value:.2f}", ha="center",
                        va="center", color="w" if value < 0.6 * top else "k")
    if not inside.empty:
        onset = inside.sort_values("dn")
        for run in _runs_of_neighbours(onset["dn"].to_numpy(float), dn_step):
            ax.plot(np.log2(onset["mass_ratio"].iloc[run]), onset["dn"].iloc[run], color="w",
                    lw=1.2)
        ax.errorbar(np.log2(onset["mass_ratio"]), onset["dn"], xerr=onset["log2_err"],
                    color="w", ls="none", marker="o", ms=4.5, mec="k", capsize=2.5, lw=1.2,
                    label=f"onset: {combined.ONSET:.0%} reflected " + BALANCE)
    if not below.empty:
        ax.plot(np.log2(below["mass_ratio"]) - 0.5 * x_step, below["dn"], ls="none", marker="<",
                color="w", ms=6, mec="k", clip_on=False, label="onset below the grid")
    if inside.empty and below.empty:
        ax.text(0.5, 0.5, f"partial data: no onset inside the grid\n(reflection below "
                f"{combined.ONSET:.0%} everywhere)", transform=ax.transAxes, ha="center",
                va="center", bbox={"boxstyle": "round", "fc": "white", "ec": "0.7"})
    ax.set_xticks(x, [_ratio_label(v) for v in x])
    if len(dn) <= 12:
        ax.set_yticks(dn, [_dn_label(v) for v in dn])
    ax.set(xlabel=RATIO_LABEL, ylabel=DN_LABEL, title=f"reflected energy share {SHARE}")
    ax.grid(False)


def _draw_masses(ax, data):
    """The effective mass of the right-hand side read back from every run, coloured by Δn."""
    ok, dn, x = data["rows"], data["dn"], data["x"]
    reach = float(np.max(np.abs(dn))) or 1.0
    norm = mcolors.Normalize(-reach, reach)   # symmetric: grey at Δn = 0
    for value, rows in ok.groupby("dn"):
        ax.plot(np.log2(rows["mass_ratio"]), rows["m_eff"], ls="none", marker="o", ms=4,
                mec="0.2", mew=0.4, color=DN_COLOURS(norm(value)))
    ax.axhline(1.0, color="k", ls="--", lw=0.9, label=r"$m_{\mathrm{eff}} = m_1$ (no reflection)")
    ax.plot(x, 2.0**x, color="0.4", ls=":", lw=1.0, label=r"$m_{\mathrm{eff}} = m_2$")
    ax.set_yscale("log", base=2)
    ax.set_xticks(x, [_ratio_label(v) for v in x])
    ax.yaxis.set_major_formatter(lambda v, _: _ratio_label(np.log2(v)))
    ax.set(xlabel=RATIO_LABEL, ylabel=r"effective mass $m_{\mathrm{eff}}/m_1$ (log scale)",
           title="effective mass read back")
    ax.figure.colorbar(plt.cm.ScalarMappable(norm=norm, cmap=DN_COLOURS), ax=ax, pad=0.02,
                       label=DN_LABEL)


def plot(data, axes=None):
    """The figure; ``axes``, if given, is a pair (map, effective masses) of a figure with a
    constrained layout (the legend goes below, outside)."""
    fig, (mapping, mass_ax) = subplots(axes, 1, 2, width=TEXT, aspect=0.45)
    _draw_map(mapping, data)
    _draw_masses(mass_ax, data)
    handles, labels = mapping.get_legend_handles_labels()
    more, more_labels = mass_ax.get_legend_handles_labels()
    fig.legend(handles + more, labels + more_labels, loc="outside lower center",
               ncol=len(labels) + len(more_labels))
    return fig


def key(data) -> str:
    values, inside, below = data["values"], data["inside"], data["below"]
    if inside.empty:
        return (f"reflection sets in inside the grid for no Δn (E_refl/E_in "
                f"{np.nanmin(values):.2f} to {np.nanmax(values):.2f})")
    parts = [f"Δn = {_dn(r.dn):+.1f}: m2/m1 = {r.mass_ratio:.2f} (x2^±{r.log2_err:.2f}), "
             f"quasi-particle of {r.m_qp:.1f} beads" for r in inside.itertuples()]
    return ("reflection sets in (the balance m_qp m2 = m1) at: " + "; ".join(parts)
            + (f"; below the grid for Δn <= {_dn(below['dn'].max()):+.1f}" if len(below) else ""))
