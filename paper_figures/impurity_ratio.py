"""Impurity reflection against the two-body picture (docs/model.md §7.4), from the impurity study."""

from __future__ import annotations

import matplotlib.ticker as mticker
import numpy as np

from paper_figures.context import subplots

NAME = "impurity_ratio"
CAPTION = """|v_out/v_in| of s impurity contacts against δn = n_imp - n (left; dashed: two-body s/(s+2));
right the mass M = m(1-r)/(1+r) read back from it (dashed: s + 1 beads; open: the detected cluster)."""
#: Marker per chain exponent n, colour per s.
MARKERS = ("o", "s", "^", "D", "v")
COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple")
LINES = ("-", ":", "-.")   # from the largest n down
#: Below this |v_out/v_in| no reflected pulse was seen at the study's probe (the study writes 0
#: when none passed it before the run ended).
UNSEEN = 0.01


def compute(ctx) -> dict:
    """The study's successful runs by δn, which of them saw no reflection, their n and s."""
    table = ctx.table("impurity")
    ok = table[table["status"] == "success"].sort_values("dn")
    # the study writes v_ratio = 0 when no reflected pulse passed its probe before the run ended
    unseen = (ok["v_ratio"] < UNSEEN) & (ok["dn"] != 0)
    return {"rows": ok, "unseen": unseen, "exponents": sorted(ok["n"].unique()),
            "sizes": sorted(ok["s"].unique())}


def plot(data, axes=None):
    ok, unseen, exponents, sizes = data["rows"], data["unseen"], data["exponents"], data["sizes"]
    fig, (ratio_ax, mass_ax) = subplots(axes, 1, 2, figsize=(10, 4.8))
    for (n, s), rows in ok[~unseen].groupby(["n", "s"]):
        colour = COLOURS[sizes.index(s) % len(COLOURS)]
        k = exponents.index(n)
        line = LINES[(len(exponents) - 1 - k) % len(LINES)]
        style = {"marker": MARKERS[k % len(MARKERS)], "ls": line, "color": colour, "ms": 5, "lw": 1.1}
        ratio_ax.plot(rows["dn"], rows["v_ratio"], label=f"s = {s}, n = {n:g}", **style)
        reflected = rows[np.isfinite(rows["m_eff"])]
        mass_ax.plot(reflected["dn"], reflected["m_eff"], **style)
        clustered = rows[np.isfinite(rows["m_cluster"])]
        mass_ax.plot(clustered["dn"], clustered["m_cluster"], ls="none", marker=style["marker"], ms=10,
                     mfc="none", color=colour, mew=1.2)
    if unseen.any():
        ratio_ax.plot(ok.loc[unseen, "dn"], ok.loc[unseen, "v_ratio"], ls="none", marker="x", ms=7,
                      color="0.3", label=f"no reflection at the probe (< {UNSEEN:g} v_in; any s, n)")
    for k, s in enumerate(sizes):
        colour = COLOURS[k % len(COLOURS)]
        ratio_ax.axhline(s / (s + 2), color=colour, ls="--", lw=0.9,
                         label=f"two-body s/(s+2), s = {s}: {s / (s + 2):.3f}")
        mass_ax.axhline(s + 1, color=colour, ls="--", lw=0.9)
    for ax in (ratio_ax, mass_ax):
        ax.axvline(0, color="0.5", lw=0.8)
        ax.set_xlabel("δn = n_imp - n")
    top = max(ok["v_ratio"].max(), max(s / (s + 2) for s in sizes))
    ratio_ax.set(ylabel="|v_out / v_in|", ylim=(-0.02, 1.1 * top),
                 title="reflection; dashed: a bead hitting s + 1 beads")
    mass_ax.plot([], [], ls="none", marker="o", ms=10, mfc="none", color="0.3",
                 label="open: mass of the detected cluster")
    seen = ok[~unseen]
    heaviest = np.nanmax(np.r_[seen["m_eff"], seen["m_cluster"], [s + 1 for s in sizes]])
    mass_ax.set_yscale("log")
    ticks = [t for t in (1, 1.5, 2, 3, 4, 6, 8, 12, 16, 24, 32) if t <= 1.2 * heaviest]
    mass_ax.set_yticks(ticks, [f"{t:g}" for t in ticks])
    mass_ax.yaxis.set_minor_locator(mticker.NullLocator())
    mass_ax.set(ylabel="mass / bead mass m (log scale)", ylim=(0.9, 1.2 * heaviest),
                title="M = m (1 - r)/(1 + r) read back; dashed: s + 1")
    handles, labels = ratio_ax.get_legend_handles_labels()
    more, more_labels = mass_ax.get_legend_handles_labels()
    fig.legend(handles + more, labels + more_labels, loc="outside lower center",
               ncol=min(4, len(labels) + len(more_labels)), frameon=False)
    return fig


def key(data) -> str:
    ok, sizes = data["rows"], data["sizes"]
    parts = []
    for s in sizes:
        rows = ok[ok["s"] == s]
        low = rows.loc[rows["dn"].idxmin()]
        parts.append(f"s = {s}: {low['v_ratio']:.3f} vs {s / (s + 2):.3f} (n = {low['n']:g}, "
                     f"δn = {low['dn']:+.2f}, M = {low['m_eff']:.2f} m)")
    return "|v_out/v_in| at the most negative δn against s/(s+2): " + "; ".join(parts)

