"""Speed against accuracy: energy error against wall time of every method on the standard scenes."""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib import ticker

import sim
from paper_figures import style
from paper_figures.context import subplots
from paper_figures.style import PALETTE, TEXT, power_of_ten
from studies import work_precision as wp

NAME = "work_precision"
CAPTION = ("Worst relative energy error against wall time of every method on the Hertz traversal, "
           "the 3.0 → 2.5 interface and the disordered chain (quick grid: shorter chains).\n"
           "The star is the baseline, the dissertation's VODE (Adams) at rtol 1e-10, the dotted "
           "line its error; lower-left wins; open markers: steps refined ×4 at contacts.")

#: The methods as people write them, the baseline (the dissertation's solver) included.
METHOD_NAMES = {**style.METHOD_NAMES, wp.BASELINE["method"]: "VODE (Adams)"}
#: Colour and marker of every method: no two alike (a colour is shared only with another
#: marker). Black is VODE's: the engine's VODE (BDF) and the baseline, the dissertation's VODE
#: (Adams), drawn as a star.
METHOD_STYLES = {"RK45": (PALETTE[5], "v"), "DOP853": (PALETTE[0], "s"),
                 "LSODA": (PALETTE[4], "D"), "Radau": (PALETTE[4], "^"),
                 "BDF": (PALETTE[6], "p"), "VODE": (PALETTE[7], "X"),
                 "verlet": (PALETTE[1], "o"), "pefrl": (PALETTE[3], "h"),
                 "blanes_moan": (PALETTE[2], "P")}
BASELINE_STYLE = {"marker": "*", "ms": 11, "color": PALETTE[7], "ls": "none", "zorder": 5}
#: The scenes as panel headings.
SCENE_TITLES = {"hertz": "Hertz chain ($n$ = 2.5)",
                "interface": "interface $n$ = 3.0 → 2.5",
                "disorder": r"disorder $\bar{n}$ = 2.5, $\varepsilon$ = 0.04"}


BASELINE_LABEL = ("baseline: the dissertation's VODE (Adams), rtol "
                  + power_of_ten(wp.BASELINE["rtol"]))


def method_name(method: str) -> str:
    """``method`` (a code name of :data:`sim.METHODS`, or the baseline's) as people write it."""
    return METHOD_NAMES.get(method, method)


def series_label(label: str, method: str) -> str:
    """A series of :func:`studies.work_precision.series` named as people write it:
    ``blanes_moan x4 at contacts, paced`` becomes ``Blanes–Moan, ×4 at contacts, paced``."""
    rest = label[len(method):]
    return method_name(method) + rest.replace(" x", ", ×", 1)


def draw_series(ax, method, refined, paced, sel, column, label):
    """One method's runs (loosest setting first) on ``ax``: ``column`` against wall time, in the
    method's colour and marker; contact-refined runs open, paced ones dotted."""
    colour, marker = METHOD_STYLES[method]
    fixed = method in sim.FIXED_STEP_METHODS
    edge = "k" if colour == PALETTE[6] and not refined else colour   # yellow needs an edge
    ax.plot(sel["wall_time"], sel[column], marker=marker, color=colour, ms=4.5, lw=0.9,
            ls=":" if paced else "-." if refined else "--" if fixed else "-",
            mfc="none" if refined else colour, mec=edge, mew=0.8, label=label)


def _positive(sel, column):
    return sel[(sel[column] > 0) & np.isfinite(sel[column])]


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
            sel = _positive(sel, "energy_error")
            if not sel.empty:
                series.append((name, method, refined, sel))
        base = rows[rows["baseline"]]
        best = wp.best_against_baseline(rows)
        ratio = (float(base["wall_time"].iloc[0]) / float(best["wall_time"])
                 if best is not None and not base.empty else None)
        scenes.append({"scene": scene, "n": int(rows["N"].iloc[0]), "series": series,
                       "base": base, "best": best, "ratio": ratio})
    return {"quick": quick, "scenes": scenes}


def _wall_time_axis(ax, times):
    """Log wall-time axis; over less than two decades also 2 and 5 times powers of ten."""
    times = times[times > 0]
    narrow = len(times) > 0 and times.max() < 100 * times.min()
    ax.xaxis.set_major_locator(ticker.LogLocator(base=10, subs=(1.0, 2.0, 5.0) if narrow
                                                 else (1.0,)))
    ax.xaxis.set_major_formatter(ticker.LogFormatterSciNotation(labelOnlyBase=not narrow))
    ax.xaxis.set_minor_formatter(ticker.NullFormatter())


def _figure_legend(fig, axes, ncol):
    """One legend below the panels with every series any panel drew, in drawing order."""
    entries = {}
    for ax in np.ravel(axes):
        for handle, label in zip(*ax.get_legend_handles_labels(), strict=True):
            entries.setdefault(label, handle)
    fig.legend(entries.values(), entries.keys(), loc="outside lower center", ncol=ncol)


def plot(data, axes=None):
    fig, axes = subplots(axes, 1, len(data["scenes"]), width=TEXT, aspect=0.62, sharey=True)
    for ax, shown in zip(axes, data["scenes"], strict=True):
        for name, method, refined, sel in shown["series"]:
            draw_series(ax, method, refined, name.endswith("paced"), sel, "energy_error",
                        series_label(name, method))
        base = shown["base"]
        if not base.empty:
            ax.plot(base["wall_time"], base["energy_error"], label=BASELINE_LABEL,
                    **BASELINE_STYLE)
            ax.axhline(float(base["energy_error"].iloc[0]), color="k", ls=":", lw=0.7)
        ax.set_xscale("log")
        ax.set_yscale("log")
        _wall_time_axis(ax, pd.concat([s["wall_time"] for *_, s in shown["series"]]
                                      + [base["wall_time"]]).to_numpy(float))
        title = f"{SCENE_TITLES.get(shown['scene'], shown['scene'])}\n$N$ = {shown['n']}"
        if shown["ratio"] is not None:
            title += f", best {shown['ratio']:.0f}× the baseline"
        ax.set(title=title, xlabel="wall time (s)")
    axes[0].set_ylabel("worst relative energy error")
    _figure_legend(fig, axes, ncol=3)
    return fig


def key(data) -> str:
    speedups = [f"{s['scene']} {s['ratio']:.0f}x ({method_name(s['best']['method'])}, "
                f"{wp.setting(s['best'])})" for s in data["scenes"] if s["ratio"] is not None]
    grid = "quick grid" if data["quick"] else "full grid"
    return f"{grid}: fastest run at the baseline's energy error: " + ", ".join(speedups)


_PANELS = (("energy_error", "worst relative energy error"),
           ("arrival_error",
            r"arrival-time error $|t_a - t_{a,\mathrm{ref}}| / t_{a,\mathrm{ref}}$"),
           ("velocity_error", r"pulse velocity error $\max|v - v_\mathrm{ref}| / v_0$"))


def plot_scene(table: pd.DataFrame, scene: str):
    """The work-precision chart of one ``scene`` of the study's ``table``
    (:func:`studies.work_precision.run`): three log-log panels, the energy, arrival and
    leading-pulse velocity errors against wall time; returns the Figure.
    """
    rows = wp.ordered_rows(table[table["scene"] == scene])
    ref = table.attrs.get("references", {}).get(scene)
    fig, axes = subplots(None, 1, len(_PANELS), width=TEXT, aspect=0.66)
    base = rows[rows["baseline"]]
    for ax, (column, label) in zip(axes, _PANELS, strict=True):
        for name, method, refined, sel in wp.series(rows[~rows["baseline"]]):   # baseline: a star
            sel = _positive(sel, column)
            if not sel.empty:
                draw_series(ax, method, refined, name.endswith("paced"), sel, column,
                            series_label(name, method))
        if not base.empty and float(base[column].iloc[0]) > 0:
            ax.plot(base["wall_time"], base[column], label=BASELINE_LABEL, **BASELINE_STYLE)
            ax.axhline(float(base[column].iloc[0]), color="k", ls=":", lw=0.7)
        ax.set_xscale("log")
        ax.set_yscale("log")
        _wall_time_axis(ax, rows["wall_time"].to_numpy(float))
        ax.set(xlabel="wall time (s)", ylabel=label)
    _figure_legend(fig, axes, ncol=3)
    title = SCENE_TITLES.get(scene, scene)
    if ref is not None:
        title += (f", $N$ = {ref['n_beads']}, until the pulse reaches bead {ref['stop_bead']}\n"
                  f"reference run: {method_name(ref['method'])}, rtol "
                  f"{power_of_ten(ref['rtol'])} (energy drift {ref['energy_error']:.1e})")
    fig.suptitle(title)
    return fig
