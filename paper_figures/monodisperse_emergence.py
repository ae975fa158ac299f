"""Formation of the solitary wave in a struck monodisperse chain, and the struck end's rebound."""

from __future__ import annotations

import matplotlib
import numpy as np

import sim
from paper_figures.context import subplots
from quasiparticle.plots import space_time
from studies.monodisperse import FORMATION_MARGIN, REBOUND, formation_run, rebounding_beads

NAME = "monodisperse_emergence"
CAPTION = """A steel chain (SI convention, 0.11 m/s striker at bead 0), n = 2.5 and 3: velocity snapshots,
the struck end's beads moving back at the end (fragmentation), peak velocity per bead, space-time diagrams."""
EXPONENTS = (2.5, 3.0)
#: Snapshot times as fractions of the time the pulse takes to reach bead ``N - 8``.
FRACTIONS = (0.01, 0.03, 0.08, 0.2, 0.5, 1.0)
#: Beads of the struck end shown in the rebound panel.
END_BEADS = 12
COLOURS = {2.5: "tab:blue", 3.0: "tab:red"}


def compute(ctx) -> dict:
    """Per exponent: the formation run (:func:`studies.monodisperse.formation_run`), its
    velocity snapshots, the struck end's final velocities, each bead's peak velocity, the
    formed peak and the rebounding beads (velocities over the striker's v0)."""
    n_beads = 60 if ctx.quick else 120
    v0 = sim.DISSERTATION_SI.striker_velocity
    runs = {}
    for n in EXPONENTS:
        run = formation_run(n, n_beads)
        times = [frac * run.t_end for frac in FRACTIONS]
        # emergence: each bead's peak velocity settles to the solitary wave's
        t = np.linspace(0.0, run.t_end, 4000)
        v_peak = run.velocities(t).max(axis=1) / v0
        runs[n] = {"run": run, "times": times,
                   "snapshots": [run.velocities(t) / v0 for t in times],
                   "v_end": run.final_state.v / v0, "v_peak": v_peak,
                   "formed": float(np.median(v_peak[n_beads // 2:n_beads - FORMATION_MARGIN])),
                   "rebounding": rebounding_beads(run.final_state.v, v0)}
    return {"n_beads": n_beads, "runs": runs}


def plot(data, axes=None):
    """The figure; ``axes``, if given, is a 2 x 3 array (rows: the exponents; columns:
    snapshots, the struck end and peak velocities (top and bottom), space-time diagram)."""
    fig, axes = subplots(axes, 2, 3, figsize=(14, 7.6),
                         gridspec_kw={"width_ratios": (1.25, 0.85, 1.15)})
    beads = np.arange(data["n_beads"])
    ends, peaks = axes[:, 1]
    cmap = matplotlib.colormaps["viridis"]
    for row, (n, r) in enumerate(data["runs"].items()):
        snaps, diagram = axes[row, 0], axes[row, 2]
        for k, (t, v) in enumerate(zip(r["times"], r["snapshots"], strict=True)):
            snaps.plot(beads, v, lw=1.2, marker=".", ms=3,
                       color=cmap(k / (len(FRACTIONS) - 1) * 0.9), label=f"t = {t * 1e3:.3g} ms")
        snaps.axhline(0, color="0.5", lw=0.8)
        snaps.set(xlabel="bead index", ylabel="velocity v / v0",
                  title=f"n = {n:g}: velocity snapshots")
        snaps.legend(ncol=2, loc="upper right", frameon=False)
        snaps.set_ylim(-0.15, 1.05)

        space_time(r["run"], ax=diagram, n_times=500)
        diagram.grid(False)
        diagram.set_title(f"n = {n:g}: space-time diagram")

        # fragmentation: beads of the struck end moving backwards once the wave has left
        v_end = r["v_end"][:END_BEADS]
        back = v_end < 0
        ends.semilogy(np.arange(END_BEADS)[back], -v_end[back], "o-", color=COLOURS[n],
                      label=f"n = {n:g}")
        peaks.plot(beads[:-FORMATION_MARGIN], r["v_peak"][:-FORMATION_MARGIN], ".-",
                   color=COLOURS[n], label=f"n = {n:g}")
        peaks.axhline(r["formed"], color=COLOURS[n], ls=":", lw=1)
    ends.axhline(REBOUND, color="0.4", ls="--", lw=0.8)
    ends.text(END_BEADS - 1, REBOUND * 1.3, f"{REBOUND:g} v0", ha="right",
              fontsize=8, color="0.3")
    ends.set(xlabel="bead index", ylabel="backward speed -v / v0",
             title="struck end at the last time: rebound")
    ends.xaxis.get_major_locator().set_params(integer=True)
    ends.legend(frameon=False)
    peaks.set(xlabel="bead index", ylabel="peak velocity max_t v_i / v0",
              title="peak velocity per bead (dotted: formed)", ylim=(0.6, 1.02))
    peaks.legend(frameon=False)
    return fig


def key(data) -> str:
    return "; ".join(f"n = {n:g}: {r['rebounding']} beads rebound (v < -{REBOUND:g} v0), "
                     f"formed peak v/v0 = {r['formed']:.3f}" for n, r in data["runs"].items())
