"""
Gap events at an exponent interface (3.0 → 2.5)
===============================================

Steel beads whose contact exponent drops from 3.0 to 2.5 at bead 50 (docs/model.md §7,
study 3). A striker's wave reaches the interface, a strong pulse is reflected, and the
transmitted energy first moves as a block of beads. The default detectors run live, as an
observer of the run; their events form one time-ordered table, the timeline.
"""

import matplotlib.pyplot as plt
import pandas as pd

import quasiparticle as qp
import sim

chain, state = sim.DISSERTATION_SI.scene("interface", n1=3.0, n2=2.5, at=50, n_beads=150)
analysis = qp.Analysis()
run = sim.simulate(chain, state, rtol=1e-10, stop=sim.PulseReaches(135), observers=[analysis])
timeline = analysis.timeline
print(f"{run.status.value}: {run.message} at t = {run.t_end * 1e3:.3f} ms; "
      f"{len(timeline)} events")
print(timeline["kind"].astype(str).value_counts().to_string())

# %%
# The head of the timeline: gaps opening and closing at the contacts around the interface
# (beads 48 to 51), times in milliseconds. A gap is a zero of the contact's compression,
# located on the dense output between step ends (docs/model.md §5).
gaps = qp.select(timeline, kind=["gap_open", "gap_close"], beads=(48, 51))
pd.set_option("display.width", 120)
print(gaps.assign(t_ms=gaps["t"] * 1e3)[["t_ms", "kind", "contact", "first", "last"]]
      .head(12).to_string(index=False, float_format=lambda x: f"{x:.4f}"))

# %%
# The collectively moving clusters that form at the interface: consecutive beads in
# contact moving as one, with their mass in bead masses.
clusters = qp.select(timeline, kind="cluster_birth", beads=(48, 53))
clusters = clusters[clusters["source"] == "collective_clusters"]
print(clusters.assign(t_ms=clusters["t"] * 1e3, beads=clusters["mass"] / chain.masses[0])
      [["t_ms", "cluster", "first", "last", "beads"]].head(8)
      .to_string(index=False, float_format=lambda x: f"{x:.4f}"))

# %%
# The space-time diagram with the events overlaid; the interface is dashed.
fig, ax = plt.subplots(figsize=(7, 5), constrained_layout=True)
qp.plot_timeline(run, timeline, ax=ax)
ax.axvline(50, color="k", ls="--", lw=1)
ax.set_title("exponent interface 3.0 → 2.5 at bead 50")
plt.show()
