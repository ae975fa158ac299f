"""Speed against accuracy: energy error against wall time of every method on the standard scenes."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib import ticker

import sim
from paper_figures.context import subplots
from studies import work_precision as wp

NAME = "work_precision"
CAPTION = """Worst relative energy error against wall time of every method on the Hertz traversal, the
3.0 → 2.5 interface and the disordered chain; the star is the VODE baseline (rtol 1e-10), lower-left wins."""


def compute(ctx) -> dict:
    """Per scene: the methods' series (positive, finite energy errors), the baseline and the
    fastest run at the baseline's energy error."""
    # the full grid takes hours (its VODE baselines alone take minutes per scene): the full
    # figure uses it when `qp bench --tables DIR` has written it, else the quick grid
    quick = ctx.quick or not ctx.has_table("work_precision", quick=False)
    table = ctx.table("work_precision", quick=quick)
    scenes = []
    for scene in wp.SCENES:
        rows = wp.ordered_rows(table[table["scene"] == scene])
        series = []
        for name, method, refined, sel in wp.series(rows[~rows["baseline"]]):
            sel = sel[(sel["energy_error"] > 0) & np.isfinite(sel["energy_error"])]
            if not sel.empty:
                series.append((name, method, refined, sel))
        base = rows[rows["baseline"]]
        best = wp.best_against_baseline(rows)
        ratio = (float(base["wall_time"].iloc[0]) / float(best["wall_time"])
                 if best is not None and not base.empty else None)
        scenes.append({"scene": scene, "n": int(rows["N"].iloc[0]), "series": series,
                       "base": base, "best": best, "ratio": ratio})
    return {"quick": quick, "scenes": scenes}


def plot(data, axes=None):
    fig, axes = subplots(axes, 1, len(data["scenes"]), figsize=(14, 4.4))
    colours = {m: f"C{k}" for k, m in enumerate(sim.METHODS)}
    for ax, shown in zip(axes, data["scenes"], strict=True):
        for name, method, refined, sel in shown["series"]:
            fixed = method in sim.FIXED_STEP_METHODS
            ax.loglog(sel["wall_time"], sel["energy_error"], marker="o" if fixed else "s",
                      ms=4, ls="-." if refined else "--" if fixed else "-",
                      mfc="none" if refined else None, color=colours[method], label=name)
        base = shown["base"]
        if not base.empty:
            ax.loglog(base["wall_time"], base["energy_error"], "k*", ms=14, label="VODE baseline")
            ax.axhline(float(base["energy_error"].iloc[0]), color="k", ls=":", lw=0.8)
        if shown["ratio"] is not None:
            ax.set_title(f"{shown['scene']}, N = {shown['n']}: best {shown['ratio']:.0f}x the baseline")
        else:
            ax.set_title(f"{shown['scene']}, N = {shown['n']}")
        ax.set(xlabel="wall time (s)", ylabel="worst relative energy error")
    axes[-1].legend(loc="upper left", bbox_to_anchor=(1.02, 1.0))
    return fig


def key(data) -> str:
    speedups = [f"{s['scene']} {s['ratio']:.0f}x ({s['best']['method']}, {wp.setting(s['best'])})"
                for s in data["scenes"] if s["ratio"] is not None]
    grid = "quick grid" if data["quick"] else "full grid"
    return f"{grid}: fastest run at the baseline's energy error: " + ", ".join(speedups)


_PANELS = (("energy_error", "energy error (worst, relative)"),
           ("arrival_error", "arrival-time error |t_a - t_a,ref| / t_a,ref"),
           ("velocity_error", "leading-pulse velocity error max|v - v_ref| / v0 at t_ref"))


def plot_scene(table: pd.DataFrame, scene: str):
    """The work-precision chart of one ``scene`` of the study's ``table``
    (:func:`studies.work_precision.run`): three log-log panels, the energy, arrival and
    leading-pulse velocity errors against wall time; returns the Figure.
    """
    rows = wp.ordered_rows(table[table["scene"] == scene])
    ref = table.attrs.get("references", {}).get(scene)
    fig, axes = plt.subplots(1, len(_PANELS), figsize=(16, 5), layout="constrained")
    colours = plt.get_cmap("tab10")
    markers = "osD^v<>ph"
    base = rows[rows["baseline"]]
    for ax, (column, label) in zip(axes, _PANELS, strict=True):
        for name, method, refined, sel in wp.series(rows[~rows["baseline"]]):   # baseline: a star
            sel = sel[(sel[column] > 0) & np.isfinite(sel[column])]
            if sel.empty:
                continue
            k = list(sim.METHODS).index(method)
            kind = "fixed step" if method in sim.FIXED_STEP_METHODS else "adaptive"
            ax.plot(sel["wall_time"], sel[column], marker=markers[k % len(markers)],
                    ls=":" if name.endswith("paced") else "-." if refined
                    else "--" if kind == "fixed step" else "-",
                    color=colours(k % 10), ms=6, mfc="none" if refined else None,
                    label=f"{name} ({kind})")
        if not base.empty and float(base[column].iloc[0]) > 0:
            ax.plot(base["wall_time"], base[column], marker="*", ms=18, color="black",
                    ls="none", label="baseline: the dissertation's solver", zorder=5)
            ax.axhline(float(base[column].iloc[0]), color="black", ls=":", lw=1)
        ax.set_xscale("log")
        ax.set_yscale("log")
        # wall times often span less than a decade: then label 1, 2, 5 times powers of ten
        times = rows["wall_time"][rows["wall_time"] > 0]
        narrow = len(times) > 0 and times.max() < 100 * times.min()
        ax.xaxis.set_major_locator(ticker.LogLocator(base=10, subs=(1.0, 2.0, 5.0) if narrow
                                                     else (1.0,)))
        ax.xaxis.set_major_formatter(ticker.FuncFormatter(lambda x, _: f"{x:g}"))
        ax.xaxis.set_minor_formatter(ticker.NullFormatter())
        ax.set_xlabel("wall time (s)")
        ax.set_ylabel(label)
        ax.grid(True, which="major", alpha=0.3)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside right center", fontsize=9)
    title = f"work-precision, {scene}"
    if ref is not None:
        title += (f": {ref['description']}, N = {ref['n_beads']}, until the pulse reaches bead "
                  f"{ref['stop_bead']}; reference {ref['method']} rtol {ref['rtol']:.0e} "
                  f"(energy error {ref['energy_error']:.1e})")
    fig.suptitle(title, fontsize=10)
    return fig
