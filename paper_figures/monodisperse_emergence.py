"""Formation of the solitary wave in a struck monodisperse chain, and the struck end's rebound."""

from __future__ import annotations

import matplotlib
import numpy as np

import sim
from quasiparticle.plots import space_time
from studies.monodisperse import REBOUND

NAME = "monodisperse_emergence"
CAPTION = """A steel chain (SI convention, 0.11 m/s striker at bead 0), n = 2.5 and 3: velocity snapshots,
the struck end's beads moving back at the end (fragmentation), peak velocity per bead, space-time diagrams."""
EXPONENTS = (2.5, 3.0)
#: Snapshot times as fractions of the time the pulse takes to reach bead ``N - 8``.
FRACTIONS = (0.01, 0.03, 0.08, 0.2, 0.5, 1.0)
#: Beads of the struck end shown in the rebound panel.
END_BEADS = 12


def _run(n, n_beads):
    """The struck chain of exponent ``n``, run until the pulse reaches bead ``n_beads - 8``."""
    chain, state = sim.DISSERTATION_SI.scene("uniform", exponent=n, n_beads=n_beads)
    return sim.simulate(chain, state, method="DOP853", rtol=1e-9,
                        stop=sim.PulseReaches(n_beads - 8))


def draw(ctx) -> str:
    n_beads = 60 if ctx.quick else 120
    v0 = sim.DISSERTATION_SI.striker_velocity
    runs = {n: _run(n, n_beads) for n in EXPONENTS}
    fig, axes = ctx.figure(2, 3, figsize=(14, 7.6), gridspec_kw={"width_ratios": (1.25, 0.85, 1.15)})
    beads = np.arange(n_beads)
    colours = {2.5: "tab:blue", 3.0: "tab:red"}
    ends, peaks = axes[:, 1]
    keys = []
    for row, (n, run) in enumerate(runs.items()):
        snaps, diagram = axes[row, 0], axes[row, 2]
        cmap = matplotlib.colormaps["viridis"]
        for k, frac in enumerate(FRACTIONS):
            t = frac * run.t_end
            snaps.plot(beads, run.velocities(t) / v0, lw=1.2, marker=".", ms=3,
                       color=cmap(k / (len(FRACTIONS) - 1) * 0.9), label=f"t = {t * 1e3:.3g} ms")
        snaps.axhline(0, color="0.5", lw=0.8)
        snaps.set(xlabel="bead index", ylabel="velocity v / v0",
                  title=f"n = {n:g}: velocity snapshots")
        snaps.legend(ncol=2, loc="upper right", frameon=False)
        snaps.set_ylim(-0.15, 1.05)

        space_time(run, ax=diagram, n_times=500)
        diagram.grid(False)
        diagram.set_title(f"n = {n:g}: space-time diagram")

        # fragmentation: beads of the struck end moving backwards once the wave has left
        v_end = run.final_state.v / v0
        back = v_end[:END_BEADS] < 0
        ends.semilogy(np.arange(END_BEADS)[back], -v_end[:END_BEADS][back], "o-",
                      color=colours[n], label=f"n = {n:g}")
        rebounding = int(np.sum(v_end[:n_beads // 2] < -REBOUND))

        # emergence: each bead's peak velocity settles to the solitary wave's
        t = np.linspace(0.0, run.t_end, 4000)
        v_peak = run.velocities(t).max(axis=1) / v0
        peaks.plot(beads[:-8], v_peak[:-8], ".-", color=colours[n], label=f"n = {n:g}")
        formed = float(np.median(v_peak[n_beads // 2:n_beads - 8]))
        peaks.axhline(formed, color=colours[n], ls=":", lw=1)
        keys.append(f"n = {n:g}: {rebounding} beads rebound (v < -{REBOUND:g} v0), "
                    f"formed peak v/v0 = {formed:.3f}")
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
    ctx.save(fig, NAME)
    return "; ".join(keys)

