"""
Fixed steps, the active window and ``method="auto"``
====================================================

Besides scipy's adaptive solvers, the engine has fixed-step symplectic schemes
(``"verlet"``, ``"pefrl"``, ``"blanes_moan"``, :data:`sim.FIXED_STEP_METHODS`), which run each
step in one compiled call. Three options matter for them:

- ``contact_substeps``: a contact's force is not smooth where it opens or closes
  (docs/model.md §8), which costs a high-order scheme its order there; with
  ``contact_substeps=4`` a step in which a contact opens or closes fast is retaken in four
  sub-steps around it;
- ``window="auto"`` (the default): only the beads where something happens are integrated;
  beads ahead of the pulse, and those left behind it, coast exactly (docs/model.md §8: a
  pulse's front decays faster than exponentially);
- ``keep="none"`` with :class:`sim.Probe` observers and a ``t_end`` instead of a stop rule:
  the run never leaves its compiled loop.

``method="auto"`` with an ``energy_tol`` picks the scheme and step that meet that energy error
on the scene (trial runs of the windowed Blanes–Moan scheme, DOP853 as the fallback).

Here a chain of 400 steel Hertz beads (docs/model.md §2) is struck at 0.11 m/s and every run
goes to the moment a reference (DOP853 at rtol 1e-11) sees the pulse reach bead 380. The
accuracy figures are the worst relative energy error over the run (docs/model.md §3) and the
largest velocity difference from the reference at the end, over the striker speed; the
cost is the wall time in :func:`sim.simulate` and the force evaluations.
"""

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import sim

chain, state = sim.DISSERTATION_SI.scene("uniform", exponent=2.5, n_beads=400)
v0 = sim.DISSERTATION_SI.striker_velocity
reference = sim.simulate(chain, state, method="DOP853", rtol=1e-11, stop=sim.PulseReaches(380),
                         keep="none")
t_end, v_ref = reference.t_end, reference.final_state.v
scales = sim.Scales.for_scene(chain, state)
print(f"reference: t_end = {t_end * 1e3:.4f} ms, energy error {reference.energy_error_max:.1e}")
print(f"the scene's time unit T = {scales.time:.3g} s; the pulse takes "
      f"{t_end / 380 / scales.time:.2f} T per bead")

# %%
# The runs
# --------
# Each is asked for the same thing: the chain's state at ``t_end``, through a probe, with
# nothing else kept. The fixed step is a tenth of the scene's time unit ``T``. The
# ``energy_tol`` given to the fixed-step and adaptive runs only silences the warning for an
# energy error above the default of 1000 rtol; ``method="auto"`` reads it as its target. The
# first fixed-step run of a kind in a process loads its compiled loop from numba's cache (or
# compiles it, once, after an install), so each of those is run twice and the second timed.
dt = scales.time / 10
settings = {
    "DOP853 rtol 1e-8": {"method": "DOP853", "rtol": 1e-8},
    "RK45 rtol 1e-7": {"method": "RK45", "rtol": 1e-7},
    "Blanes–Moan, whole chain": {"method": "blanes_moan", "dt": dt, "window": False},
    "Blanes–Moan, window": {"method": "blanes_moan", "dt": dt},
    "Blanes–Moan, window, x4 at contacts": {"method": "blanes_moan", "dt": dt,
                                            "contact_substeps": 4},
    "auto, energy_tol 1e-6": {"method": "auto", "energy_tol": 1e-6},
    "auto, energy_tol 1e-8": {"method": "auto", "energy_tol": 1e-8},
}


def measure(setting):
    """The run of ``setting`` to ``t_end``, and its probe."""
    probe = sim.Probe(beads=[380], times=[t_end])
    run = sim.simulate(chain, state, t_end, observers=[probe], keep="none",
                       **{"energy_tol": 1e-2, **setting})
    return run, probe


rows, picked = [], {}
for name, setting in settings.items():
    if setting["method"] not in sim.ADAPTIVE_METHODS:
        measure(setting)   # loads its compiled kernels from numba's cache: not to be timed
    run, probe = measure(setting)
    error = np.max(np.abs(probe.snapshots[t_end].v - v_ref)) / v0
    rows.append({"run": name, "steps": run.stats.n_steps, "force evaluations": run.stats.n_fev,
                 "beads per step": run.stats.window_mean, "wall time (s)": run.stats.wall_time,
                 "energy error": run.energy_error_max, "velocity error": error})
    if run.stats.picked:
        picked[name] = run.stats.picked
table = pd.DataFrame(rows).set_index("run")
print(table.to_string(float_format=lambda x: f"{x:.3g}"))

# %%
# ``run.stats.picked`` says what ``method="auto"`` chose, and why.
for name, text in picked.items():
    print(f"{name}: {text}")

# %%
# What the numbers say: at a tenth of ``T`` per step, Blanes–Moan alone makes an energy error
# some ten times DOP853's at rtol 1e-8; the sub-steps at contacts bring it below DOP853's for
# under one percent more force evaluations, the sign that its error comes from the contacts
# opening and closing. The window integrates some nine beads per step instead of all 400,
# and the compiled loop does the rest: a few milliseconds against half a second. RK45, of
# lower order, needs more steps for less accuracy. ``method="auto"`` lands on the refined
# scheme for 1e-6 and shortens the step for 1e-8. Wall times vary from run to run and from
# machine to machine: read them as rough ratios, the steps and force evaluations as exact
# counts.
fig, (left, right) = plt.subplots(1, 2, figsize=(9, 4.8), layout="constrained")
markers = dict(zip(table.index, "osD^v*P", strict=True))
for name, row in table.iterrows():
    for ax, column in ((left, "energy error"), (right, "velocity error")):
        ax.loglog(row["wall time (s)"], abs(row[column]), markers[name], ms=8,
                  label=name if ax is left else None)
left.set(xlabel="wall time (s)", ylabel="worst relative energy error")
right.set(xlabel="wall time (s)", ylabel="max |v - v_ref| / v0 at t_end")
fig.legend(loc="outside lower center", ncol=3, fontsize="small", frameon=False)
fig.suptitle("400 steel Hertz beads, the pulse to bead 380: accuracy against cost")
plt.show()

# %%
# The same fixed-step run with a stop rule and the dense output kept (``keep="dense"``, the
# default) leaves the compiled loop after every step to hand it to Python: the same steps,
# much slower. The stop rule also makes it end at a step end a little after ``t_end``.
dense = sim.simulate(chain, state, method="blanes_moan", dt=dt, contact_substeps=4,
                     stop=sim.PulseReaches(380), energy_tol=1e-2)
fast = table.loc["Blanes–Moan, window, x4 at contacts", "wall time (s)"]
print(f"with a stop rule and dense output: {dense.stats.n_steps} steps, "
      f"{dense.stats.wall_time:.3f} s, against {fast:.4f} s in the compiled loop")
