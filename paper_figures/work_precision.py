"""Speed against accuracy: energy error against wall time of every method on the standard scenes."""

from __future__ import annotations

import numpy as np

import sim
from paper_figures.context import main_for
from studies import work_precision as wp

NAME = "work_precision"
CAPTION = """Worst relative energy error against wall time of every method on the Hertz traversal, the
3.0 → 2.5 interface and the disordered chain; the star is the VODE baseline (rtol 1e-10), lower-left wins."""


def draw(ctx) -> str:
    # the full grid takes hours (its VODE baselines alone take minutes per scene): the full
    # figure uses it when `qp bench --tables DIR` has written it, else the quick grid
    quick = ctx.quick or not ctx.has_table("work_precision", quick=False)
    table = ctx.table("work_precision", quick=quick)
    fig, axes = ctx.figure(1, len(wp.SCENES), figsize=(14, 4.4))
    colours = {m: f"C{k}" for k, m in enumerate(sim.METHODS)}
    speedups = []
    for ax, scene in zip(axes, wp.SCENES, strict=True):
        rows = wp.ordered_rows(table[table["scene"] == scene])
        for name, method, refined, sel in wp.series(rows[~rows["baseline"]]):
            sel = sel[(sel["energy_error"] > 0) & np.isfinite(sel["energy_error"])]
            if sel.empty:
                continue
            fixed = method in sim.FIXED_STEP_METHODS
            ax.loglog(sel["wall_time"], sel["energy_error"], marker="o" if fixed else "s",
                      ms=4, ls="-." if refined else "--" if fixed else "-",
                      mfc="none" if refined else None, color=colours[method], label=name)
        base = rows[rows["baseline"]]
        if not base.empty:
            ax.loglog(base["wall_time"], base["energy_error"], "k*", ms=14, label="VODE baseline")
            ax.axhline(float(base["energy_error"].iloc[0]), color="k", ls=":", lw=0.8)
        best = wp.best_against_baseline(rows)
        n = int(rows["N"].iloc[0])
        if best is not None and not base.empty:
            ratio = float(base["wall_time"].iloc[0]) / float(best["wall_time"])
            speedups.append(f"{scene} {ratio:.0f}x ({best['method']}, {wp.setting(best)})")
            ax.set_title(f"{scene}, N = {n}: best {ratio:.0f}x the baseline")
        else:
            ax.set_title(f"{scene}, N = {n}")
        ax.set(xlabel="wall time (s)", ylabel="worst relative energy error")
    axes[-1].legend(loc="upper left", bbox_to_anchor=(1.02, 1.0))
    ctx.save(fig, NAME)
    grid = "quick grid" if quick else "full grid"
    return f"{grid}: fastest run at the baseline's energy error: " + ", ".join(speedups)


if __name__ == "__main__":
    raise SystemExit(main_for(__name__))
