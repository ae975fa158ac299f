"""Where every method fails: the stability map of the fast-engine study."""

from __future__ import annotations

import math

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.colors import ListedColormap
from matplotlib.patches import Patch

from studies import stability

NAME = "stability_map"
CAPTION = """Outcome of every method (rows: method and step or tolerance) on the hard cases (columns:
n → 2, n < 2, n = 5, precompression, mass ratios): ok, inaccurate (energy error above the bound) or failed."""


#: The outcomes' colours (green ok, amber inaccurate, red failed).
COLOURS = {"ok": "#2e9e44", "inaccurate": "#f0a30a", "failed": "#d62728"}


#: How a failed cell names its failure.
_FAILURE_LABELS = {"step_failed": "step failed", "non_finite": "non-finite",
                   "max_steps": "max steps", "interrupted": "interrupted",
                   "unstable": "blew up", stability.EXCEPTION: "exception"}


def cell_text(cell) -> str:
    """A cell's label: its worst energy error, or what failed."""
    if cell["outcome"] == "failed":
        return _FAILURE_LABELS.get(cell["status"], cell["status"]).replace("_", " ")
    e = cell["energy_error"]
    if not math.isfinite(e):
        return "inf"
    return f"{e:.0e}" if e >= 1e-99 else "0"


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
            f"{counts.get('failed', 0)} failed cells; {data['flagged']} failures returned unflagged")


def plot_map(table: pd.DataFrame, ax=None):
    """The categorical stability map (green ok, amber inaccurate, red failed) of the study's
    ``table`` (:func:`studies.stability.run`), on a new figure or on ``ax``; returns the Figure.
    """
    rows, cases, cells = stability.outcome_matrix(table)
    code = np.full((len(rows), len(cases)), np.nan)
    for i, line in enumerate(cells):
        for j, cell in enumerate(line):
            if cell is not None:
                code[i, j] = stability.OUTCOMES.index(cell["outcome"])
    cmap = ListedColormap([COLOURS[o] for o in stability.OUTCOMES]).with_extremes(bad="#dddddd")
    height = 1.6 + 0.3 * len(rows)
    width = 3.2 + 1.15 * len(cases)
    if ax is None:
        fig, ax = plt.subplots(figsize=(width, height), layout="constrained")
    else:
        fig = ax.figure
    ax.imshow(np.ma.masked_invalid(code), cmap=cmap, vmin=-0.5, vmax=2.5, aspect="auto",
              interpolation="nearest")
    for i, line in enumerate(cells):
        for j, cell in enumerate(line):
            if cell is None:
                continue
            ax.text(j, i, cell_text(cell), ha="center", va="center", fontsize=7,
                    color="white" if cell["outcome"] != "inaccurate" else "black")
    info = table.attrs.get("cases", {})
    labels = [f"{c}\nt_c = {info[c]['t_c']:.3g}" if c in info else c for c in cases]
    ax.set_xticks(range(len(cases)), labels, rotation=0, fontsize=9)
    ax.xaxis.tick_top()
    ax.xaxis.set_label_position("top")
    ax.set_yticks(range(len(rows)), [f"{m}  {s}" for m, s in rows], fontsize=8)
    # white lines between cells, black ones between methods
    ax.set_xticks(np.arange(-0.5, len(cases)), minor=True)
    ax.set_yticks(np.arange(-0.5, len(rows)), minor=True)
    ax.grid(which="minor", color="white", lw=1)
    ax.tick_params(which="minor", length=0)
    for i in range(1, len(rows)):
        if rows[i][0] != rows[i - 1][0]:
            ax.axhline(i - 0.5, color="black", lw=1.5)
    ax.set_xlabel("case (columns)")
    ax.set_ylabel("method and setting (rtol: adaptive; dt in units of the contact time t_c)")
    bound = table.attrs.get("energy_bound", stability.ENERGY_BOUND)
    handles = [Patch(color=COLOURS["ok"], label=f"ok: energy error <= {bound:.0e}"),
               Patch(color=COLOURS["inaccurate"], label="inaccurate: finished, energy error above"),
               Patch(color=COLOURS["failed"], label="failed: blew up (energy error > 1), "
                                                    "non-finite, step failure, max steps, "
                                                    "exception")]
    fig.legend(handles=handles, loc="outside lower center", ncol=1, fontsize=8, frameon=False)
    ns = sorted({v["N"] for v in info.values()})
    title = "Where the methods fail: outcome of each run (label: worst energy error, or what failed)"
    if ns:
        title += (f"\nN = {', '.join(map(str, ns))} beads, m = a = 1, unit striker at bead 0, "
                  f"t_end = {stability.T_PER_BEAD:g} N; max "
                  f"{table.attrs.get('max_steps', stability.MAX_STEPS)} steps")
    fig.suptitle(title, fontsize=9)
    return fig
