"""
Keeping a run and its analysis, and exporting to xarray
=======================================================

A run with its dense output is worth keeping: :meth:`sim.Run.save` writes it to one ``.npz``
file, losslessly, and :func:`sim.load_run` reads it back as a run whose ``velocities(t)`` and
analyses are identical to the original's. An analysis is kept apart, as tables (parquet) and
its genealogy (JSON) in a folder, by :meth:`quasiparticle.Analysis.save`, and read back by
:func:`quasiparticle.load_analysis`. For other tools a run becomes an
:class:`xarray.Dataset` on any grid of times and beads (:meth:`sim.Run.to_xarray`), which
writes to netCDF. Everything here is written into a temporary folder, removed at the end.

The scene is the named scene ``"interface-down"`` (:func:`sim.scene`): the exponent interface
3.0 → 2.5 at bead 50 of 150 steel beads (docs/model.md §7, study 3), in SI units.
"""

import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import xarray as xr

import quasiparticle as qp
import sim

scene = sim.scene("interface-down")
print(scene.description)
analysis = qp.Analysis()
run = sim.simulate(scene.chain, scene.state, rtol=1e-10, stop=scene.stop, observers=[analysis])
print(f"{run.message}: {run.stats.n_steps} steps, {run.nbytes / 1e6:.2f} MB of dense output")

# %%
# Keeping the run and the analysis
# --------------------------------
# ``run.save`` appends ``.npz`` and returns the path; ``analysis.save`` makes the folder and
# writes ``meta.json`` last, so a folder without it was never written whole.
tmp = tempfile.TemporaryDirectory()
folder = Path(tmp.name)
run_path = run.save(folder / "interface_run")
analysis_path = analysis.save(folder / "interface_analysis")
print(f"{run_path.name}: {run_path.stat().st_size / 1e6:.2f} MB")
for file in sorted(analysis_path.iterdir()):
    print(f"{analysis_path.name}/{file.name}: {file.stat().st_size / 1e3:.1f} kB")

# %%
# Reading them back
# -----------------
# The loaded run interpolates its stored steps exactly as the original does, so its
# velocities agree bit for bit, and analysing it offline (:func:`quasiparticle.analyze`)
# repeats the live analysis event for event.
kept = sim.load_run(run_path)
t = np.linspace(0.0, run.t_end, 200)
print("velocities identical:", np.array_equal(kept.velocities(t), run.velocities(t)))
offline = qp.analyze(kept)
pd.testing.assert_frame_equal(offline.timeline, analysis.timeline)
print(f"offline timeline: {len(offline.timeline)} events, identical to the live one:",
      offline.timeline.equals(analysis.timeline))
print("clusters and pulse tracks identical:", offline.clusters.equals(analysis.clusters),
      offline.pulses.equals(analysis.pulses))


# %%
# The kept analysis has the same tables. Its genealogy comes back from JSON with the same
# lives and links; a life still alive at the end has ``t_death`` NaN, so the node attributes
# are compared as a table, where NaN equals NaN.
def lives(genealogy):
    """The genealogy's node attributes, one row per cluster life."""
    return pd.DataFrame.from_dict(dict(genealogy.nodes(data=True)), orient="index").sort_index()


stored = qp.load_analysis(analysis_path)
print("stored timeline identical:", stored.timeline.equals(analysis.timeline))
print("stored genealogy: same lives", lives(stored.genealogy).equals(lives(analysis.genealogy)),
      "and same links", sorted(stored.genealogy.edges(data="kind"))
      == sorted(analysis.genealogy.edges(data="kind")))

# %%
# Exporting to xarray
# -------------------
# ``to_xarray`` samples the dense output on the times and beads asked for (default: every
# stored step end and every bead). Velocities and displacements are over (time, bead),
# compressions over (time, contact) for the contacts between selected beads, and the chain's
# masses, exponents and prefactors come along; each variable carries its units (CF strings:
# ``s``, ``m``, ``m s-1``, ``kg``) and the dataset how the run was integrated.
ds = kept.to_xarray(times=np.linspace(4e-3, kept.t_end, 300), beads=np.arange(30, 150))
print(ds)
print({name: ds[name].attrs.get("units") for name in ("time", "velocity", "compression", "mass")})

# %%
# netCDF-3 needs nothing beyond SciPy (``engine="scipy"``); the file reads back identical.
nc_path = folder / "interface.nc"
ds.to_netcdf(nc_path, engine="scipy")
with xr.open_dataset(nc_path, engine="scipy") as back:
    xr.testing.assert_identical(back.load(), ds)
print(f"{nc_path.name}: {nc_path.stat().st_size / 1e3:.0f} kB, identical on reading back")

# %%
# Labelled arrays make the bookkeeping short: the kinetic energy of the beads on each side of
# the interface, over time, from the exported velocities and masses. The incoming pulse's
# energy passes the interface; part of it comes back as the reflected pulse, the rest travels
# on as the transmitted train (the potential energy of the contacts is left out, so the
# curves ripple as each pulse's energy passes between its beads and their contacts).
kinetic = 0.5 * ds["mass"] * ds["velocity"] ** 2
left = kinetic.where(ds["bead"] < scene.interface).sum("bead")
right = kinetic.where(ds["bead"] >= scene.interface).sum("bead")
total = 0.5 * scene.chain.masses[0] * sim.DISSERTATION_SI.striker_velocity**2

fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 6.5), constrained_layout=True)
(ds["velocity"] / sim.DISSERTATION_SI.striker_velocity).assign_coords(time=ds["time"] * 1e3).plot(
    ax=top, x="bead", y="time", cmap="RdBu_r", vmin=-0.6, vmax=0.6,
    cbar_kwargs={"label": "velocity / striker speed"})
top.axvline(scene.interface - 0.5, color="k", ls="--", lw=1)
top.set(ylabel="time (ms)", title="the exported velocities: beads 30 to 149 from 4 ms on")
bottom.plot(ds["time"] * 1e3, left / total, label=f"beads 30 to {scene.interface - 1}")
bottom.plot(ds["time"] * 1e3, right / total, label=f"beads {scene.interface} to 149")
bottom.set(xlabel="time (ms)", ylabel="kinetic energy / striker's",
           title="kinetic energy on either side of the interface")
bottom.legend(frameon=False)
plt.show()

# %%
# The temporary folder and everything in it go.
tmp.cleanup()
