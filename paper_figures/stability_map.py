"""Where every method fails: the stability map of the fast-engine study."""

from __future__ import annotations

import math
import re

import numpy as np
import pandas as pd
from matplotlib.colors import ListedColormap
from matplotlib.patches import Patch, Rectangle

from paper_figures.context import subplots
from paper_figures.style import METHOD_NAMES, PALETTE, TEXT, power_of_ten
from studies import stability

NAME = "stability_map"
CAPTION = ("Outcome of every method (rows: method and tolerance, or step in contact times t_c) on "
           "the hard cases (columns: Hertz, n → 2, n < 2, n = 5, precompression, mass ratios).\n"
           "Sky blue: ok; orange, dotted: inaccurate (finished, energy error above the bound); "
           "vermilion, hatched: failed; each cell gives the worst energy error or what failed.")

#: The outcomes' colours (Okabe–Ito: sky blue ok, orange inaccurate, vermilion failed) and
#: hatching, so that an outcome reads without its colour too.
COLOURS = {"ok": PALETTE[5], "inaccurate": PALETTE[1], "failed": PALETTE[3]}
HATCHES = {"ok": None, "inaccurate": "...", "failed": "////"}
#: Cells of no run (a method not run on a case).
EMPTY = "#eeeeee"

#: How a failed cell names its failure.
_FAILURE_LABELS = {"step_failed": "step failed", "non_finite": "non-finite",
                   "max_steps": "max steps", "interrupted": "interrupted",
                   "unstable": "blew up", stability.EXCEPTION: "exception"}
#: The cases as column headings: what is hard, and its parameter.
CASE_LABELS = {"hertz": "Hertz\n$n$ = 2.5", "n2.05": "$n \\to 2$\n$n$ = 2.05",
               "n1.5": "$n < 2$\n$n$ = 1.5", "n5": "stiff\n$n$ = 5",
               "precomp": "precomp.\n$F_0$ = 100", "mass1/8": "lighter\n$m$ ÷ 8",
               "mass8": "heavier\n$m$ × 8", "mass1000": "wall\n$m$ × 1000"}


def cell_text(cell) -> str:
    """A cell's label: its worst energy error, or what failed."""
    if cell["outcome"] == "failed":
        return _FAILURE_LABELS.get(cell["status"], cell["status"]).replace("_", " ")
    e = cell["energy_error"]
    if not math.isfinite(e):
        return "inf"
    return f"{e:.0e}" if e >= 1e-99 else "0"


def setting_text(setting: str) -> str:
    """A row's setting (:func:`studies.stability.setting_label`) in the figures' notation:
    ``rtol 1e-05`` as rtol 10⁻⁵, ``dt 0.3 t_c`` as Δt = 0.3 t_c."""
    rtol = re.fullmatch(r"rtol (\S+)", setting)
    if rtol:
        return f"rtol {power_of_ten(float(rtol.group(1)))}"
    step = re.fullmatch(r"dt (\S+)( t_c)?", setting)
    if step:
        return rf"$\Delta t$ = {step.group(1)}" + (r" $t_c$" if step.group(2) else "")
    return setting


def compute(ctx) -> dict:
    """The stability study's table, its outcome counts and its unflagged failures."""
    table = ctx.table("stability")
    return {"table": table, "counts": table["outcome"].value_counts(),
            "flagged": len(stability.inconsistent(table))}


def plot(data, axes=None):
    return plot_map(data["table"], ax=axes)


def key(data) -> str:
    counts = data["counts"]
    return (f"{counts.get('ok', 0)} ok, {counts.get('inaccurate', 0)} inaccurate, "
            f"{counts.get('failed', 0)} failed cells; {data['flagged']} failures returned "
            "unflagged")


def plot_map(table: pd.DataFrame, ax=None):
    """The categorical stability map (sky blue ok, orange dotted inaccurate, vermilion hatched
    failed) of the study's ``table`` (:func:`studies.stability.run`), on a new figure (the
    text width wide) or on ``ax``; returns the Figure.
    """
    rows, cases, cells = stability.outcome_matrix(table)
    code = np.full((len(rows), len(cases)), np.nan)
    for i, line in enumerate(cells):
        for j, cell in enumerate(line):
            if cell is not None:
                code[i, j] = stability.OUTCOMES.index(cell["outcome"])
    fig, ax = subplots(ax, width=TEXT, aspect=min(1.4, (1.7 + 0.215 * len(rows)) / TEXT))
    cmap = ListedColormap([COLOURS[o] for o in stability.OUTCOMES]).with_extremes(bad=EMPTY)
    ax.imshow(np.ma.masked_invalid(code), cmap=cmap, vmin=-0.5, vmax=2.5, aspect="auto",
              interpolation="nearest")
    for i, line in enumerate(cells):
        for j, cell in enumerate(line):
            if cell is None:
                continue
            hatch = HATCHES[cell["outcome"]]
            if hatch:
                ax.add_patch(Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, hatch=hatch, lw=0,
                                       edgecolor=(1, 1, 1, 0.55)))
            ax.text(j, i, cell_text(cell), ha="center", va="center", color="k",
                    bbox={"boxstyle": "round,pad=0.12", "fc": COLOURS[cell["outcome"]],
                          "ec": "none"})
    info = table.attrs.get("cases", {})
    labels = [CASE_LABELS.get(c, c) + (f"\n$t_c$ = {info[c]['t_c']:.3g}" if c in info else "")
              for c in cases]
    ax.set_xticks(range(len(cases)), labels)
    ax.xaxis.tick_top()
    ax.xaxis.set_label_position("top")
    ax.set_yticks(range(len(rows)),
                  [f"{METHOD_NAMES.get(m, m)}, {setting_text(s)}" for m, s in rows])
    # white lines between cells, black ones between methods
    ax.set_xticks(np.arange(-0.5, len(cases)), minor=True)
    ax.set_yticks(np.arange(-0.5, len(rows)), minor=True)
    ax.grid(which="major", visible=False)
    ax.grid(which="minor", color="white", lw=1, alpha=1.0)
    ax.tick_params(which="both", length=0)
    for i in range(1, len(rows)):
        if rows[i][0] != rows[i - 1][0]:
            ax.axhline(i - 0.5, color="black", lw=1.2)
    ax.set_xlabel("case ($t_c$: contact time of the first collision)")
    ax.set_ylabel("method and setting (rtol: adaptive; $\\Delta t$: fixed step)")
    bound = table.attrs.get("energy_bound", stability.ENERGY_BOUND)
    handles = [Patch(fc=COLOURS["ok"], label=f"ok: energy error ≤ {power_of_ten(bound)}"),
               Patch(fc=COLOURS["inaccurate"], hatch=HATCHES["inaccurate"], ec="white",
                     label="inaccurate: finished, energy error above the bound"),
               Patch(fc=COLOURS["failed"], hatch=HATCHES["failed"], ec="white",
                     label="failed: blew up (energy error > 1), non-finite, step failure, "
                           "max steps, exception")]
    ns = sorted({v["N"] for v in info.values()})
    heading = "cell text: worst relative energy error, or how the run stopped"
    if ns:
        heading += (f"\n$N$ = {', '.join(map(str, ns))} beads, $m = a = 1$, unit striker at "
                    f"bead 0, $t_\\mathrm{{end}}$ = {stability.T_PER_BEAD:g} $N$, at most "
                    f"{table.attrs.get('max_steps', stability.MAX_STEPS)} steps")
    fig.legend(handles=handles, loc="outside lower center", ncol=1, title=heading)
    return fig
