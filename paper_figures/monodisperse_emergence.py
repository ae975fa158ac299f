"""Formation of the solitary wave in a struck monodisperse chain, and the struck end's rebound."""

from __future__ import annotations

import matplotlib
import numpy as np

import sim
from paper_figures.context import subplots
from paper_figures.style import MARKERS, colour
from quasiparticle.plots import run_time_axis, space_time
from studies.monodisperse import FORMATION_MARGIN, REBOUND, formation_run, rebounding_beads

NAME = "monodisperse_emergence"
CAPTION = ("A steel chain struck at bead 0 (SI convention, v₀ = 0.11 m/s), n = 2.5 and 3: velocity "
           "snapshots, the struck end's backward speeds at the last time T, the peak velocity of "
           "each bead and the space-time diagrams.\n"
           "Snapshots at fractions of T (the pulse reaching bead N-8); beads above the dashed 10⁻³ "
           "rebound (the struck end fragments); dotted: the formed wave's peak; velocities over "
           "v₀.")
EXPONENTS = (2.5, 3.0)
#: Snapshot times as fractions of the time the pulse takes to reach bead ``N - 8``.
FRACTIONS = (0.01, 0.03, 0.08, 0.2, 0.5, 1.0)
#: Beads of the struck end shown in the rebound panel.
END_BEADS = 12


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
    fig, axes = subplots(axes, 2, 3, aspect=0.8,
                         gridspec_kw={"width_ratios": (1.15, 0.95, 1.2)})
    beads = np.arange(data["n_beads"])
    ends, peaks = axes[:, 1]
    cmap = matplotlib.colormaps["viridis"]
    for row, (n, r) in enumerate(data["runs"].items()):
        snaps, diagram = axes[row, 0], axes[row, 2]
        axis = run_time_axis(r["run"])
        for k, (fraction, v) in enumerate(zip(FRACTIONS, r["snapshots"], strict=True)):
            snaps.plot(beads, v, lw=0.7, marker="o", ms=1.8,
                       color=cmap(k / (len(FRACTIONS) - 1) * 0.9), label=f"{fraction:g} $T$")
        snaps.axhline(0, color="0.5", lw=0.6)
        snaps.set(xlabel="bead index", ylabel=r"velocity $v/v_0$", ylim=(-0.15, 1.3),
                  title=f"$n = {n:g}$: velocity snapshots")
        snaps.legend(ncol=2, loc="upper right", columnspacing=0.8, handlelength=1.2,
                     title=f"time $t$ ($T$ = {float(axis(r['run'].t_end)):.3g} {axis.unit})")

        space_time(r["run"], ax=diagram, n_times=500)
        diagram.set_title(f"$n = {n:g}$: space-time diagram")

        # fragmentation: beads of the struck end moving backwards once the wave has left
        style = {"color": colour(3 * row), "marker": MARKERS[row], "lw": 0.8}
        v_end = r["v_end"][:END_BEADS]
        backward = np.where(v_end < 0, -v_end, np.nan)    # a bead moving forward breaks the line
        ends.semilogy(np.arange(END_BEADS), backward, label=f"$n = {n:g}$", **style)
        peaks.plot(beads[:-FORMATION_MARGIN], r["v_peak"][:-FORMATION_MARGIN], ms=2,
                   label=f"$n = {n:g}$", **style)
        peaks.axhline(r["formed"], color=style["color"], ls=":", lw=1)
    ends.axhline(REBOUND, color="0.4", ls="--", lw=0.8)
    exponent = int(np.round(np.log10(REBOUND)))
    ends.text(END_BEADS - 1, REBOUND * 1.4, f"$10^{{{exponent}}}$", ha="right", color="0.3")
    ends.set(xlabel="bead index", ylabel=r"backward speed $-v/v_0$",
             title="struck end at $t = T$")
    ends.xaxis.get_major_locator().set_params(integer=True)
    ends.legend(loc="lower left")
    peaks.plot([], [], color="0.4", ls=":", lw=1, label="formed wave")
    peaks.set(xlabel="bead index", ylabel=r"peak velocity $\mathrm{max}_t\, v_i/v_0$",
              title="peak velocity per bead", ylim=(0.6, 1.02))
    peaks.legend(loc="upper right")
    return fig


def key(data) -> str:
    return "; ".join(f"n = {n:g}: {r['rebounding']} beads rebound (v < -{REBOUND:g} v₀), "
                     f"formed peak v/v₀ = {r['formed']:.3f}" for n, r in data["runs"].items())
