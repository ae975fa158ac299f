"""
Clusters and their genealogy
============================

Where the contact exponent drops from 3.0 to 2.5 (docs/model.md §7, study 3), the energy
that crosses the interface first moves as a nearly rectangular block of beads, a
quasi-particle heavier than one bead, and then breaks up into a train of pulses. The
collective-cluster detector (:class:`quasiparticle.CollectiveClusters`) finds such blocks:
consecutive beads in contact whose velocities agree within a tolerance of their mean, for at
least about one two-body contact time (docs/model.md §5). It follows each cluster by the
beads it overlaps from step to step, so a cluster's life can end in a merge into another or
spawn fragments by a split; these lives and their links form a genealogy, a
:class:`networkx.DiGraph`. Times are in seconds (SI units), printed in milliseconds.
"""

import matplotlib.pyplot as plt
import networkx as nx
import numpy as np

import quasiparticle as qp
import sim

chain, state = sim.DISSERTATION_SI.scene("interface", n1=3.0, n2=2.5, at=50, n_beads=150)
bead_mass = chain.masses[0]
analysis = qp.Analysis()
run = sim.simulate(chain, state, rtol=1e-10, stop=sim.PulseReaches(135), observers=[analysis])
clusters = analysis.clusters
print(f"{run.message} at t = {run.t_end * 1e3:.3f} ms")
print(clusters["kind"].value_counts().to_string())

# %%
# The quasi-particle
# ------------------
# One row per cluster life. With the default criterion (velocities within 10% of their mean)
# the collective-cluster detector finds one life, at the interface: the block, up to five
# beads (``max_beads``, ``max_mass``) moving as one. ``first``..``last`` is the range it held
# longest, ``mean_speed`` its speed averaged over its life (m/s).
collective = clusters[clusters["kind"] == "collective"]
columns = ["cluster", "first", "last", "max_beads", "t_birth", "t_death", "mean_speed"]
print(collective.assign(t_birth=collective["t_birth"] * 1e3, t_death=collective["t_death"] * 1e3,
                        max_mass=collective["max_mass"] / bead_mass)[[*columns, "max_mass"]]
      .to_string(index=False, float_format=lambda x: f"{x:.4g}"))
print("max_mass in bead masses; times in ms")

# %%
# A looser criterion, offline
# ---------------------------
# The run kept its dense output, so the same steps can be analysed again with other
# detectors (:func:`quasiparticle.analyze`); the tables are the ones a live run with those
# detectors would give. With velocities allowed to differ by 30% of their mean, the detector
# also follows the block's pieces as it breaks up beyond the interface: groups of two or
# three beads that split off, and merge when one catches up with another.
loose = qp.analyze(run, [qp.CollectiveClusters(velocity_tolerance=0.3)])
family = qp.select(loose.timeline, kind=["cluster_birth", "cluster_split", "cluster_merge"])
print(family.assign(t_ms=family["t"] * 1e3, beads=family["mass"] / bead_mass)
      [["t_ms", "kind", "cluster", "other", "first", "last", "beads"]]
      .to_string(index=False, float_format=lambda x: f"{x:.4g}"))

# %%
# The genealogy
# -------------
# One node per cluster life, with the columns of the clusters table as attributes, and one
# edge per link: a merge points from the cluster absorbed to the one that goes on, a split
# from the parent to the fragment; each edge has its ``kind`` and time ``t``.
genealogy = loose.genealogy
print(f"{genealogy.number_of_nodes()} lives, {genealogy.number_of_edges()} links; "
      f"{nx.number_weakly_connected_components(genealogy)} families")
for parent, child, link in sorted(genealogy.edges(data=True), key=lambda e: e[2]["t"]):
    print(f"  t = {link['t'] * 1e3:.3f} ms: {link['kind']:<5} {parent} -> {child}")
split_off = {child for _, child, kind in genealogy.edges(data="kind") if kind == "split"}
print("lives born, not split off:", sorted(set(genealogy) - split_off))

# %%
# The graph drawn as a family tree: the lives in the order of their birth from left to right,
# each at the height of the first bead it held longest, labelled with those beads and its
# birth time and sized by the most beads it held; the arrows are the links, coloured by kind.
# A life with no link stands alone, as the block at the interface does: its pieces are born
# only after it has ended.
born = sorted(genealogy, key=lambda n: genealogy.nodes[n]["t_birth"])
position = {n: (k, genealogy.nodes[n]["first"]) for k, n in enumerate(born)}
labels = {n: f"{d['first']}–{d['last']}\n{d['t_birth'] * 1e3:.2f} ms"
          for n, d in genealogy.nodes(data=True)}
link_colour = {"split": "#E69F00", "merge": "#009E73"}
fig, ax = plt.subplots(figsize=(7, 4), constrained_layout=True)
nx.draw_networkx_nodes(genealogy, position, ax=ax, node_color="#CC79A7", edgecolors="k",
                       node_size=[60 * d["max_beads"] for _, d in genealogy.nodes(data=True)])
nx.draw_networkx_labels(genealogy, {n: (x, y - 2.2) for n, (x, y) in position.items()}, labels,
                        ax=ax, font_size=7, verticalalignment="top")
for kind, colour in link_colour.items():
    edges = [(u, v) for u, v, k in genealogy.edges(data="kind") if k == kind]
    nx.draw_networkx_edges(genealogy, position, edgelist=edges, ax=ax, edge_color=colour,
                           width=1.5, arrowsize=14, node_size=300, connectionstyle="arc3,rad=0.25")
    ax.plot([], [], color=colour, lw=2, label=kind)
ax.set(xlim=(-0.7, len(born) - 0.3), ylim=(44, 84), xticks=[], ylabel="first bead",
       xlabel="the lives, in the order of their birth",
       title="genealogy of the collective clusters (velocities within 30%)")
ax.tick_params(left=True, labelleft=True)
ax.legend(frameon=False, loc="upper left")
plt.show()

# %%
# The same lives in space and time, over the beads' velocities (linear, over the striker's
# speed): each life is a box over the beads it held longest, from its birth to its end; the
# dashed line is the interface. The block stands just right of the interface; its pieces
# follow the transmitted wave.
times = np.linspace(7.9e-3, 8.7e-3, 160)
v0 = sim.DISSERTATION_SI.striker_velocity
fig, ax = plt.subplots(figsize=(7, 4.5), constrained_layout=True)
image = ax.pcolormesh(np.arange(chain.n_beads), times * 1e3, run.velocities(times).T / v0,
                      cmap="Greys", vmin=0, vmax=0.3, shading="nearest", rasterized=True)
fig.colorbar(image, ax=ax, label="velocity / striker speed")
for tables, colour, name in ((collective, "#CC79A7", "10% (default)"),
                             (loose.clusters, "#0072B2", "30%")):
    for k, life in enumerate(tables.itertuples()):
        end = run.t_end if np.isnan(life.t_death) else life.t_death
        ax.add_patch(plt.Rectangle((life.first - 0.5, life.t_birth * 1e3), life.last - life.first + 1,
                                   (end - life.t_birth) * 1e3, fill=False, lw=1.5, ec=colour,
                                   label=f"within {name}" if k == 0 else None))
ax.axvline(49.5, color="k", ls="--", lw=1)
ax.set(xlim=(44.5, 75.5), ylim=(times[0] * 1e3, times[-1] * 1e3), xlabel="bead index",
       ylabel="time (ms)", title="collective cluster lives at the interface")
ax.legend(loc="upper left", frameon=True)
plt.show()
