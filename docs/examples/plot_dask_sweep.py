"""
A sweep on a Dask cluster
=========================

A study's points are independent, so a sweep can run them anywhere: on a local pool of
processes (the default), in this process, or on a Dask cluster. ``Study.run`` (and
:func:`studies.sweep.run_sweep` beneath it) takes a :class:`distributed.Client` as its
``executor``; a point whose worker dies there is retried by the scheduler and, past its
limit, recorded as ``crashed`` while the sweep goes on. For a cluster on other machines,
``qp study NAME --scheduler tcp://HOST:8786`` does the same from the command line.

Here, a small :class:`distributed.LocalCluster` in this process (``processes=False``: one
worker with two threads) runs four points of the interface study (docs/model.md §7, studies 2
and 3): steel beads in SI units whose contact exponent changes from n1 = 3.0 to n2 at bead
50, and the share of the incoming pulse's energy that is reflected and transmitted. The
cluster is closed at the end.
"""

import tempfile

import matplotlib.pyplot as plt
from distributed import Client, LocalCluster

import studies.interface as interface

grid = [{"n1": 3.0, "n2": n2} for n2 in (2.5, 2.75, 3.25, 3.5)]
cluster = LocalCluster(processes=False, n_workers=1, threads_per_worker=2,
                       dashboard_address=None)
client = Client(cluster)
print(client)

# %%
# The sweep, with a point cache in a temporary folder. Each point is submitted to the
# cluster as a task; rows come back in the grid's order whatever order they finish in.
cache = tempfile.TemporaryDirectory()
table = interface.STUDY.run(grid, executor=client, cache_dir=cache.name)
print(table.attrs["counts"])
columns = ["n1", "n2", "E_refl_frac", "E_trans_frac", "n_trans", "status", "wall_time"]
print(table[columns].to_string(index=False, float_format=lambda x: f"{x:.4f}"))

# %%
# The same sweep again finds every point in the cache and submits nothing. A point measured
# by other code (another revision of the packages, or of NumPy, SciPy or Numba) would be
# measured again.
again = interface.STUDY.run(grid, executor=client, cache_dir=cache.name)
print(again.attrs["counts"])
print("same table:", again[columns].equals(table[columns]))

# %%
# Close the client and the cluster, and remove the cache.
client.close()
cluster.close()
cache.cleanup()

# %%
# What the sweep measured: a decreasing exponent (Δn < 0) reflects a large share of the
# energy, and more the larger the drop; an increasing one lets almost all of it through.
fig, ax = plt.subplots(figsize=(6, 3.8), constrained_layout=True)
dn = table["n2"] - table["n1"]
ax.plot(dn, table["E_refl_frac"], "o-", label="reflected")
ax.plot(dn, table["E_trans_frac"], "s--", label="transmitted")
ax.set(xlabel="Δn = n2 − n1 (n1 = 3.0)", ylabel="share of the incoming energy",
       ylim=(-0.02, 1.02), title="an exponent interface, swept on a Dask cluster")
ax.legend(frameon=False)
plt.show()
