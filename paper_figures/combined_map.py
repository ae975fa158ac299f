"""Combined mass and exponent interface (docs/model.md §7.6): the reflection map and its balance line."""

from __future__ import annotations

from fractions import Fraction

import matplotlib.colors as mcolors
import matplotlib.pyplot as plt
import numpy as np

from paper_figures.context import subplots
from studies import combined

NAME = "combined_map"
CAPTION = """Reflected energy of the interface n1 = 3.0, m1 -> 3.0 + Δn, m2 (SI) over Δn and m2/m1 (log axis);
white: where reflection sets in (combined.balance, m_qp m2 = m1); right: m_eff read back per run."""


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


def _ratio_label(log2_ratio):
    """``m2/m1`` as a fraction: 1/8, 1/2, 1, 4 ..."""
    return str(Fraction(2.0**log2_ratio).limit_denominator(64))


def compute(ctx) -> dict:
    """The study's runs, their map over (Δn, log2 m2/m1) on the coarse grid, and the balance line."""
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


def plot(data, axes=None):
    ok, dn, x, values = data["rows"], data["dn"], data["x"], data["values"]
    dn_step, x_step, inside, below = data["dn_step"], data["x_step"], data["inside"], data["below"]
    fig, (mapping, mass_ax) = subplots(axes, 1, 2, figsize=(11, 4.6),
                                       gridspec_kw={"width_ratios": (1.2, 1)})
    image = mapping.pcolormesh(_edges(x, x_step), _edges(dn, dn_step), values, cmap="viridis",
                               vmin=0.0, vmax=float(np.nanmax(values)))
    fig.colorbar(image, ax=mapping, label="E_refl / E_in")
    if values.size <= 30:   # a coarse grid: print the values
        for (i, j), value in np.ndenumerate(values):
            if np.isfinite(value):
                mapping.text(x[j], dn[i], f"{value:.2f}", ha="center", va="center", fontsize=8,
                             color="w" if value < 0.6 * np.nanmax(values) else "k")
    if not inside.empty:
        mapping.errorbar(np.log2(inside["mass_ratio"]), inside["dn"], xerr=inside["log2_err"],
                         color="w", marker="o", ms=5, mec="k", capsize=3, lw=1.5,
                         label="reflection sets in (m_qp m2 = m1)")
    if not below.empty:
        mapping.plot(np.log2(below["mass_ratio"]) - 0.5 * x_step, below["dn"], "w<", ms=7,
                     mec="k", label="onset below the grid")
    if not data["found"].empty:
        mapping.legend(loc="lower right", fontsize=8)
    mapping.set_xticks(x, [_ratio_label(v) for v in x])
    if len(dn) <= 12:
        mapping.set_yticks(dn, [f"{_dn(v):+.1f}" for v in dn])
    mapping.set(xlabel="mass ratio m2 / m1 (log scale)", ylabel="Δn = n2 - n1",
                title=f"E_refl / E_in ({len(ok)} runs); white: where reflection sets in")
    mapping.grid(False)

    # the effective mass of the right-hand side, read back from each reflection
    reach = float(np.max(np.abs(dn))) or 1.0
    norm = mcolors.Normalize(-reach, reach)   # symmetric: grey at Δn = 0
    cmap = mcolors.LinearSegmentedColormap.from_list("dn", ["tab:blue", "0.75", "tab:red"])
    for value, rows in ok.groupby("dn"):
        rows = rows.sort_values("mass_ratio")
        mass_ax.plot(np.log2(rows["mass_ratio"]), rows["m_eff"], marker="o", ms=4, lw=1,
                     color=cmap(norm(value)))
    mass_ax.axhline(1.0, color="k", ls="--", lw=1, label="m_eff = m1 (no reflection)")
    mass_ax.plot(x, 2.0**x, color="0.5", ls=":", lw=1, label="m_eff = m2")
    mass_ax.set_yscale("log", base=2)
    mass_ax.set_xticks(x, [_ratio_label(v) for v in x])
    mass_ax.yaxis.set_major_formatter(lambda v, _: _ratio_label(np.log2(v)))
    mass_ax.set(xlabel="mass ratio m2 / m1 (log scale)", ylabel="effective mass m_eff / m1",
                title="m_eff = m1 (1 + r)/(1 - r), r = sqrt(E_refl / E_in)")
    mass_ax.legend(loc="best", fontsize=8)
    fig.colorbar(plt.cm.ScalarMappable(norm=norm, cmap=cmap), ax=mass_ax, label="Δn = n2 - n1")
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

