"""The decreasing exponent interface 3.0 -> 2.5 (docs/model.md §7.3): a collective cluster, then
a multipulse."""

from __future__ import annotations

import matplotlib.patches as mpatches
import matplotlib.pyplot as plt
import numpy as np

import quasiparticle as qp
from paper_figures.style import PALETTE, TEXT, figure_size
from quasiparticle.plots import run_time_axis
from studies.interface import scene_run_with_events

NAME = "interface_down"
CAPTION = """Interface 3.0 → 2.5 (bead 50, dotted; SI): (a) space-time, (b) velocities, (c) profiles
in time. The beads behind it move as one (box, thick lines, dots), reflect; then a multipulse."""
#: Beads right of the interface whose velocities are drawn over time.
WATCHED = 8
#: Snapshots after the cluster's life (the multipulse forming).
LATER = 5
#: The cluster events drawn, and the colour of the collective cluster.
CLUSTER_KINDS = ("cluster_birth", "cluster_merge", "cluster_split", "cluster_death")
CLUSTER_COLOUR = PALETTE[4]


def compute(ctx) -> dict:
    """The run of the scene "interface-down", its collective clusters, the velocities of the
    beads behind the interface over the largest one's life and the snapshot sequence (SI)."""
    found = scene_run_with_events("interface-down")
    scene, run, timeline = found["scene"], found["run"], found["timeline"]
    chain, at = scene.chain, scene.interface
    clusters = found["clusters"]
    clusters = clusters[clusters["kind"] == "collective"]
    if clusters.empty:
        raise RuntimeError("no collectively moving cluster was detected at the 3.0 -> 2.5 "
                           "interface")
    big = clusters.sort_values(["max_mass", "t_birth"], ascending=[False, True]).iloc[0]
    t_birth = float(big["t_birth"])
    t_death = float(big["t_death"]) if np.isfinite(big["t_death"]) else run.t_end
    life = t_death - t_birth

    # (b) the beads behind the interface over time: they move as one while the cluster lives
    t = np.linspace(t_birth - 0.6 * life, t_death + 3 * life, 600)
    t = t[(t >= 0) & (t <= run.t_end)]
    # (c) the snapshot sequence from the near-rectangular pulse to the multipulse
    times = np.r_[t_birth + life * np.array([0.0, 0.5, 1.0]),
                  np.linspace(t_death, run.t_end, LATER + 1)[1:]]
    beads = np.arange(at, chain.n_beads)

    reflection = qp.reflection_mass(run, at - 5).iloc[0]
    return {"run": run, "at": at, "n_beads": chain.n_beads, "clusters": clusters,
            "events": timeline[timeline["source"] == "collective_clusters"].reset_index(drop=True),
            "t_birth": t_birth, "t_death": t_death, "first": int(big["first"]),
            "last": int(big["last"]), "n_cluster_beads": int(big["n_beads"]),
            "max_beads": int(big["max_beads"]), "contact_times": life / float(big["contact_time"]),
            "t": t, "v": run.velocities(t), "times": times, "beads": beads,
            "profiles": run.velocities(times)[beads],
            "m_eff": float(reflection["effective_mass"] / chain.masses[at - 5])}


def plot(data, axes=None):
    """The space-time diagram, the beads' motion and the snapshot sequence; ``axes``, if
    given, those three axes (the figure is the first one's)."""
    run, at, clusters = data["run"], data["at"], data["clusters"]
    t_birth, t_death, first, last = data["t_birth"], data["t_death"], data["first"], data["last"]
    ms, life = 1e3, data["t_death"] - data["t_birth"]
    if axes is None:
        fig = plt.figure(figsize=figure_size(TEXT, 0.92))
        grid = fig.add_gridspec(2, 2, height_ratios=(1, 1.1), width_ratios=(1, 1.1))
        axes = (fig.add_subplot(grid[0, 0]), fig.add_subplot(grid[0, 1]),
                fig.add_subplot(grid[1, :]))
    else:
        fig = axes[0].figure
    spacetime, motion, sequence = axes

    # (a) space-time near the interface, zoomed on the cluster, its life as a box
    axis = run_time_axis(run)
    qp.plot_timeline(run, data["events"], ax=spacetime, kinds=CLUSTER_KINDS, marker_size=36)
    for row in clusters.itertuples():
        end = row.t_death if np.isfinite(row.t_death) else run.t_end
        spacetime.add_patch(mpatches.Rectangle((row.first - 0.5, axis(row.t_birth)),
                                               row.last - row.first + 1, axis(end - row.t_birth),
                                               fill=False, ec="k", lw=1.0, zorder=4))
    spacetime.axvline(at - 0.5, color="k", ls=":", lw=0.8)
    spacetime.set(xlim=(at - 12.5, at + 27.5),
                  ylim=(axis(t_birth - 4 * life), axis(t_death + 5 * life)),
                  title="(a) space-time near the interface")
    box = mpatches.Patch(fill=False, ec="k", lw=1.0, label="collective\ncluster life")
    spacetime.legend(handles=[*spacetime.collections[1:], box],
                     loc="lower right").set_in_layout(False)

    # (b) the beads behind the interface over time: they move as one while the cluster lives
    t, v = data["t"], data["v"]
    motion.axvspan(t_birth * ms, t_death * ms, color=CLUSTER_COLOUR, alpha=0.2, lw=0,
                   label="cluster life")
    motion.plot(t * ms, v[at - 1] * ms, color="k", lw=1.4, label=f"bead {at - 1} ($n = 3$)")
    shades = plt.get_cmap("viridis")(np.linspace(0.0, 0.9, WATCHED))
    for bead, shade in zip(range(at, at + WATCHED), shades, strict=True):
        inside = first <= bead <= last
        motion.plot(t * ms, v[bead] * ms, color=shade, lw=1.8 if inside else 0.9,
                    label=f"bead {bead}" + (" (cluster)" if inside else ""))
    motion.axhline(0, color="0.5", lw=0.6)
    motion.set(xlabel="time (ms)", ylabel="velocity (mm/s)",
               title=f"(b) bead {at - 1} rebounds off the cluster")
    motion.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0))

    # (c) the snapshot sequence from the near-rectangular pulse to the multipulse
    times, beads, profiles = data["times"], data["beads"], data["profiles"]
    offset = 1.15 * float(np.abs(profiles).max())
    for k, (tk, profile) in enumerate(zip(times, profiles.T, strict=True)):
        base = -k * offset
        sequence.plot(beads, (base + profile) * ms, color="0.25", lw=1.0)
        sequence.axhline(base * ms, color="0.85", lw=0.6, zorder=0)
        sequence.text(beads[-1] + 1, base * ms, f"{tk * ms:.3f} ms", va="bottom")
        if t_birth <= tk <= t_death:
            held = slice(first - beads[0], last - beads[0] + 1)
            sequence.plot(beads[held], (base + profile[held]) * ms, "o", color=CLUSTER_COLOUR,
                          mec="k", mew=0.6, ms=5, label="collective cluster" if k == 0 else None)
    bar = 10 ** np.floor(np.log10(0.5 * offset * ms))   # a scale bar of a round velocity
    bottom = 0.15 * offset * ms   # on the top snapshot's quiet right-hand side
    sequence.plot([beads[-1] - 4] * 2, [bottom, bottom + bar], color="k", lw=2)
    sequence.text(beads[-1] - 5, bottom + 0.5 * bar, f"{bar:g} mm/s", ha="right", va="center")
    sequence.axvline(at - 0.5, color="k", ls=":", lw=0.8)
    sequence.set(xlabel="bead index",
                 ylabel=f"velocity, each snapshot {offset * ms:.0f} mm/s lower",
                 xlim=(beads[0] - 1, beads[-1] + 12), yticks=[],
                 title="(c) snapshots: a near-rectangular pulse, then the multipulse")
    sequence.legend(loc="upper center")
    return fig


def key(data) -> str:
    life, at = data["t_death"] - data["t_birth"], data["at"]
    return (f"largest collective cluster: beads {data['first']}-{data['last']} "
            f"({data['n_cluster_beads']} beads, up to {data['max_beads']}), lifetime "
            f"{life * 1e3:.3f} ms = {data['contact_times']:.1f} contact times; "
            f"the reflection at bead {at - 5} implies M_eff = {data['m_eff']:.1f} m")
