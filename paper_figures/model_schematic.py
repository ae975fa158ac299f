"""A schematic of the model (docs/model.md §1, §7): the chain, the contact law, and how the
studies lay out interfaces, impurities, dimers and disorder, with the signs of their steps."""

from __future__ import annotations

import matplotlib.cm as mcm
import matplotlib.colors as mcolors
import matplotlib.patches as mpatches
import numpy as np

import sim
from paper_figures.context import subplots
from paper_figures.style import PALETTE, TEXT

NAME = "model_schematic"
CAPTION = """The model: beads joined by contacts of energy V = a δ^n (force n a δ^(n-1) when compressed,
none across a gap), struck at bead 0; below, the studies' exponent layouts and the signs of Δn, δn, dn."""
#: Beads drawn in each layout row, and the base exponent of the layouts.
BEADS = 14
BASE = 3.0
#: Exponents the law panel shows.
LAW_EXPONENTS = (2.0, 2.5, 3.5)


def compute(ctx) -> dict:
    """The exponents of each layout (contact by contact), built by the chain's own
    constructors, and the law on a range of overlaps through a gap."""
    at = BEADS // 2
    interface = sim.Chain.interface(BASE, 2.5, at=at, n_beads=BEADS)
    impurity = sim.Chain.impurity(BASE, 2.5, at=at, s=2, n_beads=BEADS)
    dimer = sim.Chain.dimer(BASE, 3.5, n_beads=BEADS)
    disorder = sim.Chain.disordered(BASE, 0.3, seed=3, n_beads=BEADS, start=0)
    delta = np.linspace(-0.6, 1.3, 300)
    return {
        "at": at,
        "layouts": [
            ("interface", interface.exponents, r"$\Delta n = n_2 - n_1$ (here $3.0 \to 2.5$: "
             r"$\Delta n = -0.5 < 0$)"),
            ("impurity", impurity.exponents, r"$\delta n = n_{\mathrm{imp}} - n$ on $s$ contacts "
             r"(here $s = 2$, $\delta n = -0.5$)"),
            ("dimer", dimer.exponents, r"$dn = n_b - n_a$, contacts alternate $n_a, n_b$ "
             r"(here $+0.5$)"),
            ("disorder", disorder.exponents, r"$n_i = \bar{n} + r_i\,\varepsilon$, $r_i$ "
             r"uniform in $[-1, 1]$ (here $\varepsilon = 0.3$)"),
        ],
        "delta": delta,
        "law": {n: np.where(delta > 0, np.clip(delta, 0, None) ** n, 0.0) for n in LAW_EXPONENTS},
    }


def _chain(ax, exponents, norm, cmap, y, label, note):
    """One layout row: beads as circles, each contact a bar coloured by its exponent."""
    for i in range(len(exponents) + 1):
        ax.add_patch(mpatches.Circle((i, y), 0.36, fc="0.88", ec="0.3", lw=0.6))
    for i, n in enumerate(exponents):
        ax.add_patch(mpatches.Rectangle((i + 0.3, y - 0.12), 0.4, 0.24, fc=cmap(norm(n)),
                                        ec="k", lw=0.4, zorder=3))
    ax.text(-0.7, y, label, ha="right", va="center")
    ax.text(len(exponents) / 2, y - 0.62, note, ha="center", va="top")


def plot(data, axes=None):
    """(a) the chain, (b) the law, (c) the layouts; ``axes``, if given, three of them."""
    if axes is None:
        fig, grid = subplots(None, 1, 1, width=TEXT, aspect=0.8)
        grid.remove()
        spec = fig.add_gridspec(2, 2, height_ratios=(1, 1.9), width_ratios=(1.7, 1))
        chain_ax, law_ax = fig.add_subplot(spec[0, 0]), fig.add_subplot(spec[0, 1])
        layout_ax = fig.add_subplot(spec[1, :])
    else:
        chain_ax, law_ax, layout_ax = axes
        fig = chain_ax.figure

    # (a) five beads, the striker's velocity and one contact's overlap
    for i in range(5):
        chain_ax.add_patch(mpatches.Circle((i, 0), 0.42, fc="0.88", ec="0.3", lw=0.7))
        chain_ax.text(i, 0, f"${i}$" if i < 4 else "$i$", ha="center", va="center")
    chain_ax.annotate("", xy=(-0.1, 0.7), xytext=(-0.9, 0.7),
                      arrowprops={"arrowstyle": "-|>", "color": PALETTE[3], "lw": 1.2})
    chain_ax.text(-0.5, 0.85, r"$v_0$", ha="center", va="bottom", color=PALETTE[3])
    chain_ax.annotate("", xy=(2.5, -0.7), xytext=(1.5, -0.7),
                      arrowprops={"arrowstyle": "<->", "color": "0.3", "lw": 0.8})
    chain_ax.text(2.0, -0.82, r"contact $i$: $\delta_i = \max(u_i - u_{i+1}, 0)$", ha="center",
                  va="top")
    chain_ax.set(xlim=(-1.1, 4.6), ylim=(-1.35, 1.25), aspect="equal",
                 title="(a) the chain, struck at bead 0")
    chain_ax.axis("off")

    # (b) the potential through a gap
    for k, (n, energy) in enumerate(data["law"].items()):
        law_ax.plot(data["delta"], energy, color=PALETTE[k], label=f"$n = {n:g}$")
    law_ax.axvspan(data["delta"][0], 0, color="0.92", lw=0)
    law_ax.text(-0.3, 0.1, "gap:\nno force", ha="center", va="bottom")
    law_ax.set(xlabel=r"overlap $\delta$", ylabel=r"$V/a = \delta^{\,n}$", ylim=(-0.05, 1.6),
               title=r"(b) $V = a\,\delta^{\,n}$, $F = n a\,\delta^{\,n-1}$")
    law_ax.legend(loc="upper left")

    # (c) the layouts, contacts coloured by their exponent
    norm = mcolors.Normalize(BASE - 0.6, BASE + 0.6)
    cmap = mcolors.LinearSegmentedColormap.from_list("exponent", [PALETTE[0], "0.97", PALETTE[3]])
    for row, (label, exponents, note) in enumerate(data["layouts"]):
        _chain(layout_ax, exponents, norm, cmap, -1.6 * row, label, note)
    layout_ax.axvline(data["at"] - 0.5, ymin=0.86, ymax=0.98, color="k", ls="--", lw=0.8)
    layout_ax.set(xlim=(-3.2, BEADS + 0.2), ylim=(-6.1, 0.6), aspect="equal",
                  title="(c) the exponent layouts (each bar a contact)")
    layout_ax.axis("off")
    bar = fig.colorbar(mcm.ScalarMappable(norm, cmap), ax=layout_ax, shrink=0.6, pad=0.02)
    bar.set_label(r"contact exponent $n_i$")
    return fig


def key(data) -> str:
    return ("signs: Δn = n2 - n1 (interface), δn = n_imp - n (impurity), dn = n_b - n_a "
            "(dimer), n_i = n̄ + r_i ε with r_i uniform in [-1, 1] (disorder)")
