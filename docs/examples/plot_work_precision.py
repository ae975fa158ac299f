"""
A work-precision chart
======================

How fast does each integrator reach a given accuracy? The work-precision study
(:mod:`studies.work_precision`, what ``qp bench`` runs) answers it on standard scenes: every
method at a range of tolerances (adaptive schemes) or steps per bead transit (fixed-step
schemes), each run measured against a tight reference (DOP853 at rtol 1e-12) and timed
beside a baseline, the dissertation's own solver as it was written (VODE-Adams through
``scipy.integrate.ode`` at rtol 1e-10, sampled at 2000 times). Each run gives three errors:
the worst relative energy error (docs/model.md §3), the error of the pulse's arrival time at
the stop bead, and the largest velocity error over the leading pulse at the reference's
arrival, over the striker speed.

Here, the quick grid of four methods on the exponent interface 3.0 → 2.5 at bead 50, 150
steel beads in SI units (docs/model.md §7, study 3), up to the pulse's arrival at bead 134.
"""

import matplotlib.pyplot as plt
import pandas as pd

from studies import work_precision as wp

grid = wp.default_grid(quick=True, scenes=["interface"],
                       methods=["RK45", "DOP853", "verlet", "blanes_moan"])
print(f"{len(grid)} runs, the baseline first:")
for point in grid[:4]:
    print("  ", point)
table = wp.run(grid, quick=True)

# %%
# The table
# ---------
# One row per run. ``per_bead`` is the fixed step as steps per bead transit ``tau`` of the
# reference's pulse, ``contact_substeps`` the refinement at contacts, ``pace`` a step that
# follows the stiffest contact being integrated; wall times are seconds, and ``speedup`` is the
# baseline's wall time over the run's, both measured in this process.
pd.set_option("display.width", 130)
columns = ["method", "rtol", "per_bead", "contact_substeps", "pace", "status", "wall_time",
           "energy_error", "arrival_error", "velocity_error", "speedup"]
print(wp.ordered_rows(table)[columns].to_string(index=False, float_format=lambda x: f"{x:.3g}"))

# %%
# The fastest run that is no worse than the baseline on all three errors, and on the energy
# error alone:
best = wp.best_against_baseline(table)
print(f"all three errors: {best['method']} ({wp.setting(best)}), {best['speedup']:.0f}x faster")
best = wp.best_against_baseline(table, errors=["energy_error"])
print(f"energy error alone: {best['method']} ({wp.setting(best)}), {best['speedup']:.0f}x faster")

# %%
# The chart
# ---------
# Error against wall time, one line per method and refinement
# (:func:`studies.work_precision.series` gives them, loosest setting first): solid for the
# adaptive schemes, dashed for the fixed-step ones, open markers for those refined at contacts
# and a square for the paced step. The baseline is the black star and the dotted line its
# error: a point below the line and left of the star is faster and more accurate than the
# dissertation's solver. Down and to the left is better.
fig, axes = plt.subplots(1, 2, figsize=(9, 4.5), layout="constrained")
base = table[table["baseline"]]
rows = table[~table["baseline"]]
colours = {}
for ax, column, label in ((axes[0], "energy_error", "worst relative energy error"),
                          (axes[1], "velocity_error", "pulse velocity error / v0")):
    for name, method, refined, sel in wp.series(rows):
        colour = colours.setdefault(method, f"C{len(colours)}")
        fixed = sel["rtol"].isna().all()
        marker = "s" if name.endswith("paced") else "o"
        ax.loglog(sel["wall_time"], sel[column], ls="--" if fixed else "-", marker=marker,
                  color=colour, mfc="white" if refined else colour,
                  label=name if ax is axes[0] else None)
    ax.loglog(base["wall_time"], base[column], "k*", ms=12,
              label="the dissertation's solver" if ax is axes[0] else None)
    ax.axhline(float(base[column].iloc[0]), color="k", ls=":", lw=0.8)
    ax.set(xlabel="wall time (s)", ylabel=label)
fig.legend(loc="outside lower center", ncol=3, fontsize="small", frameon=False)
fig.suptitle("exponent interface 3.0 → 2.5, 150 beads: accuracy against cost")
plt.show()
