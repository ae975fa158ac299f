"""The formed solitary wave in its co-moving frame against the continuum (Nesterenko) shape."""

from __future__ import annotations

import numpy as np

import sim
from quasiparticle.theory import nesterenko_speed, nesterenko_wavelength
from quasiparticle.waves import continuum_shape, sampled_peaks, shape_collapse
from studies.monodisperse import PER_BEAD, default_beads

NAME = "monodisperse_shape"
CAPTION = """The formed wave's velocity samples (beads N/2 .. N-20) in the co-moving frame τ = x - V t at the
fitted speed, n = 2.1 and 5.0 (SI), against the continuum shape: top linear, bottom log scale."""
EXPONENTS = (2.1, 5.0)
#: Quick chains: long enough for the wave to form and be sampled over tens of beads.
QUICK_BEADS = {2.1: 150, 5.0: 60}
#: Most samples drawn per panel (every k-th step is drawn; the collapse itself uses all).
MAX_DRAWN = 40_000
#: Samples below this fraction of the peak are not drawn (nor shown on the log scale).
FLOOR = 1e-6


def _samples(n, n_beads):
    """Velocities of beads ``[N/2, N - 20)`` at every step of the study's sampled run.

    The same run as :func:`studies.monodisperse.run_point` (a DOP853 run finds when the pulse
    reaches bead ``N - 20``; a Blanes-Moan run with ``PER_BEAD`` steps per bead transit
    samples the beads). Returns ``(t, v, x, chain)``.
    """
    conv = sim.DISSERTATION_SI
    chain, state = conv.scene("uniform", exponent=float(n), n_beads=n_beads)
    last = n_beads - 20
    arrival = sim.simulate(chain, state, method="DOP853", rtol=1e-9, keep="none",
                           stop=sim.PulseReaches(last))
    beads = np.arange(n_beads // 2, last)
    probe = sim.Probe(beads=beads)
    sim.simulate(chain, state, arrival.t_end, method="blanes_moan",
                 dt=arrival.t_end / last / PER_BEAD, keep="none", observers=[probe],
                 energy_tol=1e-4)
    return probe.t, probe.v, beads.astype(float), chain


def draw(ctx) -> str:
    fig, axes = ctx.figure(2, len(EXPONENTS), figsize=(10, 7.2), sharex="col")
    keys = []
    for col, n in enumerate(EXPONENTS):
        n_beads = QUICK_BEADS[n] if ctx.quick else default_beads(n)
        t, v, x, chain = _samples(n, n_beads)
        peak_t, peak_v = sampled_peaks(t, v)
        ok = np.isfinite(peak_t)
        guess = np.polyfit(peak_t[ok], x[ok], 1)[0]          # beads per second
        v_max = float(np.median(peak_v[ok]))
        collapse = shape_collapse(t, v, x, n, guess)
        speed = collapse["speed"]
        amplitude, b = collapse["amplitude"], collapse["b"]
        tau = x[None, :] - speed * t[:, None] - collapse["center"]   # the fitted peak at τ = 0
        d, m, a = float(chain.diameters[0]), float(chain.masses[0]), float(chain.prefactors[0])
        v_cont = nesterenko_speed(n, a, m, d, v_max)
        rel = speed * d / v_cont - 1.0
        b_cont = np.pi / nesterenko_wavelength(n)
        visible = v > FLOOR * v_max
        half = 1.15 * max(np.abs(tau[visible]).max(), 0.5 * np.pi / b_cont)
        step = max(1, int(np.ceil(visible.sum() / MAX_DRAWN)))
        show = visible & (np.arange(t.size) % step == 0)[:, None]
        grid = np.linspace(-half, half, 1500)
        for row, ax in enumerate(axes[:, col]):
            drawn = f"simulation: {x.size} beads" + (f", 1 step in {step}" if step > 1 else "")
            ax.plot(tau[show], v[show] / v_max, ".", ms=1.5, color="0.35", alpha=0.5,
                    rasterized=True, label=drawn)
            ax.plot(grid, continuum_shape(grid, amplitude, abs(b), 0.0, n) / v_max, "-",
                    color="tab:blue", lw=1.5,
                    label=f"continuum shape fitted above half max, λ = {np.pi / abs(b):.2f} beads")
            ax.plot(grid, continuum_shape(grid, 1.0, b_cont, 0.0, n), "--", color="tab:red",
                    lw=1.5, label=f"Nesterenko shape, λ = {np.pi / b_cont:.2f} beads")
            if row == 1:
                ax.set_yscale("log")
                ax.set_ylim(FLOOR, 3.0)
                ax.set_xlabel("co-moving position τ = x - V t (beads)")
            else:
                ax.set_ylim(-0.03, 1.42)
                ax.set_title(f"n = {n:g}: V = {speed * d:.4g} m/s, {abs(rel):.2%} "
                             f"{'below' if rel < 0 else 'above'} continuum")
                ax.legend(loc="upper left", frameon=False, fontsize=7.5)
            ax.set_ylabel("velocity / peak velocity")
            ax.set_xlim(-half, half)
        keys.append(f"n = {n:g}: V_fit = {speed * d:.4g} m/s vs continuum {v_cont:.4g} m/s "
                    f"({rel:+.2%})")
    ctx.save(fig, NAME)
    return "; ".join(keys)

