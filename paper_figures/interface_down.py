"""The decreasing exponent interface 3.0 -> 2.5 (docs/model.md §7.3): a collective cluster, then
a multipulse."""

from __future__ import annotations

import matplotlib.patches as mpatches
import matplotlib.pyplot as plt
import numpy as np

import quasiparticle as qp
import sim
from paper_figures.context import STYLE
from quasiparticle.waves import reflection_ratio

NAME = "interface_down"
CAPTION = """Exponent interface 3.0 -> 2.5 at bead 50 (SI): beads behind the interface move together (the
cluster detected, purple); this heavy quasi-particle reflects the wave, the rest splits into a multipulse."""
#: Solver tolerance in both modes (the run costs ~5 s).
RTOL = 1e-10
#: Beads right of the interface whose velocities are drawn over time.
WATCHED = 8
#: Snapshots after the cluster's life (the multipulse forming).
LATER = 5


def draw(ctx) -> str:
    scene = sim.scene("interface-down")
    chain, at = scene.chain, scene.interface
    m = float(chain.masses[at])
    detector = qp.CollectiveClusters()
    run = sim.simulate(chain, scene.state, rtol=RTOL, stop=scene.stop,
                       observers=[detector])
    clusters = detector.clusters
    if clusters.empty:
        raise RuntimeError("no collectively moving cluster was detected at the 3.0 -> 2.5 interface")
    big = clusters.sort_values(["max_mass", "t_birth"], ascending=[False, True]).iloc[0]
    t_birth = float(big["t_birth"])
    t_death = float(big["t_death"]) if np.isfinite(big["t_death"]) else run.t_end
    first, last = int(big["first"]), int(big["last"])
    ms, purple = 1e3, "tab:purple"

    with plt.rc_context(STYLE):
        fig = plt.figure(figsize=(11, 8.4))
        grid = fig.add_gridspec(2, 2, height_ratios=(1, 1.15))
        spacetime, motion, sequence = (fig.add_subplot(grid[0, 0]), fig.add_subplot(grid[0, 1]),
                                       fig.add_subplot(grid[1, :]))

    # (a) space-time around the interface with the cluster's life as a box
    axis = qp.plots.run_time_axis(run)
    qp.plot_timeline(run, detector.events, ax=spacetime,
                     kinds=("cluster_birth", "cluster_merge", "cluster_split", "cluster_death"))
    for row in clusters.itertuples():
        end = row.t_death if np.isfinite(row.t_death) else run.t_end
        spacetime.add_patch(mpatches.Rectangle((row.first - 0.5, axis(row.t_birth)),
                                               row.last - row.first + 1, axis(end - row.t_birth),
                                               fill=False, ec=purple, lw=1.5, zorder=4))
    spacetime.annotate(f"collective cluster\nbeads {first}-{last}", (last + 0.5, axis(t_death)),
                       xytext=(last + 12, 0.93 * axis(t_birth)), fontsize=8, color=purple,
                       arrowprops={"arrowstyle": "->", "color": purple})
    spacetime.axvline(at - 0.5, color="k", ls="--", lw=0.8)
    spacetime.set(xlim=(at - 15, chain.n_beads - 1), ylim=(0.85 * axis(t_birth), axis(run.t_end)),
                  title="space-time: reflection left, multipulse right")

    # (b) the beads behind the interface over time: they move as one while the cluster lives
    t = np.linspace(t_birth - 0.6 * (t_death - t_birth), t_death + 3 * (t_death - t_birth), 600)
    t = t[(t >= 0) & (t <= run.t_end)]
    v = run.velocities(t)
    motion.axvspan(t_birth * ms, t_death * ms, color=purple, alpha=0.12,
                   label=f"cluster life, beads {first}-{last}")
    motion.plot(t * ms, v[at - 1] * ms, color="k", lw=1.4, label=f"bead {at - 1} (last of n = 3.0)")
    shades = plt.get_cmap("viridis")(np.linspace(0.0, 0.9, WATCHED))
    for k, bead in enumerate(range(at, at + WATCHED)):
        inside = first <= bead <= last
        motion.plot(t * ms, v[bead] * ms, color=purple if inside else shades[k],
                    lw=1.6 if inside else 0.9, label=f"bead {bead}" if k in (0, WATCHED - 1) or
                    bead == last else None)
    motion.axhline(0, color="0.5", lw=0.6)
    motion.set(xlabel="time (ms)", ylabel="velocity (mm/s)",
               title=f"bead {at - 1} rebounds off the beads from {at} on")
    motion.legend(loc="upper right", fontsize=7.5)

    # (c) the snapshot sequence from the near-rectangular pulse to the multipulse
    life = t_death - t_birth
    times = np.r_[t_birth + life * np.array([0.0, 0.5, 1.0]),
                  np.linspace(t_death, run.t_end, LATER + 1)[1:]]
    beads = np.arange(at, chain.n_beads)
    profiles = run.velocities(times)[beads]
    offset = 1.15 * float(np.abs(profiles).max())
    for k, (tk, profile) in enumerate(zip(times, profiles.T, strict=True)):
        base = -k * offset
        alive = t_birth <= tk <= t_death
        sequence.plot(beads, (base + profile) * ms, color="0.25", lw=1.0)
        sequence.axhline(base * ms, color="0.85", lw=0.6, zorder=0)
        sequence.text(beads[-1] + 1, base * ms, f"{tk * ms:.3f} ms", va="bottom", fontsize=8)
        if alive:
            held = slice(first - beads[0], last - beads[0] + 1)
            sequence.plot(beads[held], (base + profile[held]) * ms, "o", color=purple, ms=5,
                          label="collective cluster" if k == 0 else None)
    bar = 10 ** np.floor(np.log10(0.5 * offset * ms))   # a scale bar of a round velocity
    bottom = 0.15 * offset * ms   # on the top snapshot's quiet right-hand side
    sequence.plot([beads[-1] - 4] * 2, [bottom, bottom + bar], color="k", lw=2)
    sequence.text(beads[-1] - 5, bottom + 0.5 * bar, f"{bar:g} mm/s", ha="right", va="center",
                  fontsize=8)
    sequence.axvline(at - 0.5, color="k", ls="--", lw=0.8)
    sequence.set(xlabel="bead index", ylabel=f"velocity (mm/s), each snapshot {offset * ms:.0f} lower",
                 xlim=(beads[0] - 1, beads[-1] + 12), yticks=[],
                 title="snapshots: near-rectangular pulse behind the interface, then the multipulse")
    sequence.legend(loc="lower left")
    ctx.save(fig, NAME)

    reflection = reflection_ratio(run, at - 5)
    m_eff = qp.effective_mass(m, reflection["ratio"])
    contact_times = life / detector.time_scale(first, last, float(big["mean_speed"]))
    return (f"largest collective cluster: beads {first}-{last} ({int(big['n_beads'])} beads, up to "
            f"{int(big['max_beads'])}), lifetime {life * ms:.3f} ms = {contact_times:.1f} contact times; "
            f"the reflection at bead {at - 5} implies M_eff = {m_eff / m:.1f} m")

