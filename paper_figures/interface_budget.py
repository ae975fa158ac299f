"""The energy budget at an exponent interface (docs/model.md §7.2-7.3), from the interface
study: reflected and transmitted shares against Δn, what stays near the interface, and the
peaks of the transmitted train."""

from __future__ import annotations

import numpy as np

from paper_figures.context import subplots
from paper_figures.style import MARKERS, TEXT, colour
from studies.interface import transmitted

NAME = "interface_budget"
CAPTION = """Energy budget of an interface n1 -> n2 (SI) against Δn: reflected and transmitted shares (left),
what neither holds (middle, log), the train's peaks over v_in; trains that reached the end left out."""
#: The transmitted pulses whose peaks are drawn (front first).
TRAIN = (1, 2, 3)


def compute(ctx) -> dict:
    """The study's successful rows with the train measured inside the chain, by n1."""
    table = ctx.table("interface")
    ok = table[(table["status"] == "success") & (table["noise"] == 0)].copy()
    ok["dn"] = ok["n2"] - ok["n1"]
    ok = ok[np.isfinite(ok["E_trans_frac"]) & transmitted(ok)].sort_values(["n1", "dn"])
    ok["rest"] = 1.0 - ok["E_refl_frac"] - ok["E_trans_frac"]
    return {"rows": ok, "sides": sorted(ok["n1"].unique())}


def plot(data, axes=None):
    """(a) the shares, (b) the remainder, (c) the train's peaks; ``axes``, if given, three."""
    rows, sides = data["rows"], data["sides"]
    fig, (shares, rest, train) = subplots(axes, 1, 3, width=TEXT, aspect=0.4)
    for k, n1 in enumerate(sides):
        side = rows[rows["n1"] == n1]
        style = {"color": colour(k), "ls": "none"}
        shares.plot(side["dn"], side["E_refl_frac"], marker="o", label=f"$n_1 = {n1:g}$", **style)
        shares.plot(side["dn"], side["E_trans_frac"], marker="s", mfc="none", **style)
        rest.plot(side["dn"], np.abs(side["rest"]), marker="o", **style)
        for j in TRAIN:
            train.plot(side["dn"], side[f"peak_trans_{j}"], marker=MARKERS[j - 1],
                       mfc=colour(k) if j == 1 else "none", **style)
    shares.plot([], [], "ko", label="reflected")
    shares.plot([], [], "ks", mfc="none", label="transmitted")
    shares.set(xlabel=r"$\Delta n = n_2 - n_1$", ylabel=r"share of $E_{\mathrm{in}}$",
               ylim=(-0.03, 1.03), title="(a) reflected and transmitted")
    rest.set(yscale="log", xlabel=r"$\Delta n$",
             ylabel=r"$|E_{\mathrm{in}} - E_{\mathrm{refl}} - E_{\mathrm{trans}}|\,/\,E_{\mathrm{in}}$",
             title="(b) left near the interface")
    for j in TRAIN:
        train.plot([], [], color="k", ls="none", marker=MARKERS[j - 1],
                   mfc="k" if j == 1 else "none", label=f"pulse {j}")
    train.set(yscale="log", xlabel=r"$\Delta n$", ylabel=r"peak velocity / $v_{\mathrm{in}}$",
              title="(c) the transmitted train")
    handles, labels = shares.get_legend_handles_labels()
    more, more_labels = train.get_legend_handles_labels()
    fig.legend(handles + more, labels + more_labels, loc="outside lower center",
               ncols=5)
    for ax in (shares, rest, train):
        ax.axvline(0, color="0.6", lw=0.6)
    return fig


def key(data) -> str:
    rows = data["rows"]
    worst = rows.loc[rows["rest"].abs().idxmax()]
    strongest = rows.loc[rows["E_refl_frac"].idxmax()]
    return (f"largest reflection {strongest['E_refl_frac']:.3f} at {strongest['n1']:g} -> "
            f"{strongest['n2']:g}; reflected + transmitted = 1 within {abs(worst['rest']):.1e} "
            f"over {len(rows)} interfaces")
