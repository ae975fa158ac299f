"""
The effective mass of a reflection, against the two-body formula
================================================================

A bead of mass ``m`` at speed ``v`` that hits a free mass ``M`` at rest comes back at
``r v`` with ``r = (m − M)/(m + M)`` (docs/model.md §5). Read the other way, a measured
ratio ``r = v_out/v_in`` says which mass the bead hit: ``M = m (1 − r)/(1 + r)``, the
effective mass. :func:`quasiparticle.reflection_mass` measures it at one bead of a run, from
the incoming and the reflected peak velocities there
(:func:`quasiparticle.reflection_ratio`), and, given a cluster's mass, compares the two: the
ratio of the masses, and the ratio ``two_body_ratio`` that a free body of the cluster's mass
would give.

At an exponent interface 3.0 → 2.5 (docs/model.md §7, study 3) the transmitted energy first
moves as a block of beads, the collectively moving cluster. Is the reflected pulse what a
bead would see if it hit that block as one body?
"""

import matplotlib.pyplot as plt
import numpy as np

import quasiparticle as qp
import sim

# %%
# Two beads: the formula read back
# --------------------------------
# A bead of unit mass striking a free bead of mass ``M`` (units: m = a = v = 1): the effective
# mass read from its rebound is ``M``, and the measured ratio is the two-body one.
for heavy in (1.5, 3.0, 8.0):
    pair = sim.Chain(masses=[1.0, heavy], exponents=2.5, prefactors=1.0)
    run = sim.simulate(pair, sim.striker(pair, 1.0), rtol=1e-10, stop=sim.SteadyState())
    row = qp.reflection_mass(run, 0, cluster_mass=heavy).iloc[0]
    print(f"M = {heavy}: ratio {row['ratio']:+.6f} (two-body {row['two_body_ratio']:+.6f}), "
          f"effective mass {row['effective_mass']:.6f}")

# %%
# At the interface
# ----------------
# The dissertation's steel beads in SI units, 150 of them, the interface at bead 50. The run
# lasts 70 bead transits of the first medium (:meth:`sim.Convention.transit`), long enough for
# the reflected pulse to pass bead 45 on its way back. The collective-cluster detector runs
# live; the cluster of interest is the heaviest one born at the interface. Five interfaces
# are run, 3.0 → 2.3 to 3.0 → 2.7; first 3.0 → 2.5.
convention = sim.DISSERTATION_SI
t_end = 70 * convention.transit(3.0)
at, probe = 50, 45


def interface_run(n2):
    """The run of the interface 3.0 -> n2 and its heaviest collective cluster at bead ``at``."""
    chain, state = convention.scene("interface", n1=3.0, n2=n2, at=at, n_beads=150)
    detector = qp.CollectiveClusters()
    run = sim.simulate(chain, state, t_end, rtol=1e-8, observers=[detector])
    clusters = detector.clusters
    born_here = clusters[clusters["birth_first"].between(at - 1, at + 2)]
    block = born_here.loc[born_here["max_mass"].idxmax()] if len(born_here) else None
    return run, block


runs = {n2: interface_run(n2) for n2 in (2.3, 2.4, 2.5, 2.6, 2.7)}
run, block = runs[2.5]
m = convention.mass
print(f"the block: beads {block['first']}..{block['last']} held longest, up to "
      f"{block['max_beads']} beads ({block['max_mass'] / m:.0f} bead masses), born at "
      f"{block['t_birth'] * 1e3:.3f} ms")
table = qp.reflection_mass(run, probe, cluster_mass=block["max_mass"])
shown = table.assign(effective_mass=table["effective_mass"] / m,
                     cluster_mass=table["cluster_mass"] / m)
print(shown.to_string(index=False, float_format=lambda x: f"{x:.4f}"))
print("(velocities in m/s; masses in bead masses)")

# %%
# The reflection is a little stronger than a free block would give (``two_body_ratio``): the
# mass read back is some 25% above the block's. The formula treats the incoming pulse as one
# bead and the block as a free body, and neither quite is one. The measurement itself, on
# bead 45: its incoming and reflected peak velocities.
measured = qp.reflection_ratio(run, probe)
t = np.linspace(0.8 * measured["t_in"], min(1.2 * measured["t_out"], run.t_end), 800)
v0 = convention.striker_velocity
fig, ax = plt.subplots(figsize=(7, 3.5), constrained_layout=True)
ax.plot(t * 1e3, run.velocities(t)[probe] / v0, color="k", lw=1)
for key, label in (("in", "v_in"), ("out", "v_out")):
    ax.plot(measured[f"t_{key}"] * 1e3, measured[f"v_{key}"] / v0, "o", ms=8,
            label=f"{label} = {measured[f'v_{key}'] / v0:+.3f} v0")
ax.axhline(0.0, color="0.7", lw=0.8)
ax.set(xlabel="time (ms)", ylabel=f"velocity of bead {probe} / v0",
       title=f"bead {probe}: the incoming pulse, and the reflected one")
ax.legend(frameon=False)
plt.show()

# %%
# Over the step down
# ------------------
# The same measurement for interfaces 3.0 → n2: the larger the drop, the heavier the block
# and the heavier the mass the reflection reads back. Where the block is found, the two
# masses follow each other within some 35%; at 3.0 → 2.7 the detector finds no block at the
# interface (the beads there do not move as one for a contact time), and the reflection is
# weak.
rows = []
for n2, (run, block) in runs.items():
    row = qp.reflection_mass(run, probe).iloc[0]
    block_mass = np.nan if block is None else block["max_mass"] / m
    rows.append((n2, row["ratio"], row["effective_mass"] / m, block_mass))
    print(f"3.0 -> {n2}: ratio {row['ratio']:+.3f}, effective mass {row['effective_mass'] / m:5.2f}, "
          f"block {block_mass:4.0f} bead masses")
n2s, ratios, effective, blocks = np.array(rows).T

fig, ax = plt.subplots(figsize=(6, 3.8), constrained_layout=True)
ax.plot(n2s - 3.0, effective, "o-", label="effective mass, from the reflection at bead 45")
ax.plot(n2s - 3.0, blocks, "s--", label="heaviest collective cluster at the interface")
ax.set(xlabel="Δn = n2 − n1", ylabel="mass / bead mass", ylim=(0, None),
       title="the reflection against the quasi-particle, 3.0 → n2")
ax.legend(frameon=False)
plt.show()
