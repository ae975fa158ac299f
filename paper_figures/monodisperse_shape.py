"""The formed solitary wave in its co-moving frame against the continuum (Nesterenko) shape."""

from __future__ import annotations

import numpy as np

from paper_figures.context import subplots
from paper_figures.style import colour
from quasiparticle.theory import nesterenko_speed, nesterenko_wavelength
from quasiparticle.waves import continuum_shape, sampled_peaks, shape_collapse
from studies.monodisperse import default_beads, formed_wave_samples

NAME = "monodisperse_shape"
CAPTION = ("The formed wave's velocity samples (beads N/2 .. N-20), n = 2.1 and 5 (SI), in the "
           "co-moving frame τ = x - Vt at the fitted speed V, against the continuum shape.\n"
           "Top linear, bottom log scale; solid: the continuum shape fitted above half maximum "
           "(wavelength λ); dashed: Nesterenko's shape; titles: V against the continuum speed.")
EXPONENTS = (2.1, 5.0)
#: Quick chains: long enough for the wave to form and be sampled over tens of beads.
QUICK_BEADS = {2.1: 150, 5.0: 60}
#: Most samples drawn per panel (every k-th step is drawn; the collapse itself uses all).
MAX_DRAWN = 40_000
#: Samples below this fraction of the peak are not drawn (nor shown on the log scale).
FLOOR = 1e-6


def _collapsed(n, n_beads) -> dict:
    """The samples of :func:`studies.monodisperse.formed_wave_samples` collapsed onto the
    co-moving frame, the fitted and the continuum shapes, and what of them is drawn."""
    samples = formed_wave_samples(n, n_beads)
    t, v, x, chain = samples["t"], samples["v"], samples["x"], samples["chain"]
    peak_t, peak_v = sampled_peaks(t, v)
    ok = np.isfinite(peak_t)
    guess = np.polyfit(peak_t[ok], x[ok], 1)[0]          # beads per second
    v_max = float(np.median(peak_v[ok]))
    collapse = shape_collapse(t, v, x, n, guess)
    speed = collapse["speed"]
    tau = x[None, :] - speed * t[:, None] - collapse["center"]   # the fitted peak at τ = 0
    d, m, a = float(chain.diameters[0]), float(chain.masses[0]), float(chain.prefactors[0])
    v_cont = nesterenko_speed(n, a, m, d, v_max)
    b_cont = np.pi / nesterenko_wavelength(n)
    visible = v > FLOOR * v_max
    half = 1.15 * max(np.abs(tau[visible]).max(), 0.5 * np.pi / b_cont)
    step = max(1, int(np.ceil(visible.sum() / MAX_DRAWN)))
    show = visible & (np.arange(t.size) % step == 0)[:, None]
    grid = np.linspace(-half, half, 1500)
    b = abs(collapse["b"])
    return {"n": n, "beads": x.size, "step": step, "tau": tau[show], "v": v[show] / v_max,
            "grid": grid, "half": half,
            "fitted": continuum_shape(grid, collapse["amplitude"], b, 0.0, n) / v_max,
            "fitted_wavelength": np.pi / b,
            "continuum": continuum_shape(grid, 1.0, b_cont, 0.0, n),
            "continuum_wavelength": np.pi / b_cont,
            "V_fit": speed * d, "V_continuum": v_cont, "rel": speed * d / v_cont - 1.0}


def compute(ctx) -> dict:
    """Per exponent: the collapsed samples (velocities over the peak velocity, τ in beads),
    both shapes on a grid of τ, and the fitted and continuum speeds (m/s)."""
    return {"shapes": [_collapsed(n, QUICK_BEADS[n] if ctx.quick else default_beads(n))
                       for n in EXPONENTS]}


def plot(data, axes=None):
    """The figure; ``axes``, if given, is a 2 x (exponents) array (columns: the exponents;
    top linear, bottom log scale; each column sharing its x axis)."""
    shapes = data["shapes"]
    fig, axes = subplots(axes, 2, len(shapes), aspect=0.78, sharex="col")
    for col, c in enumerate(shapes):
        n, half, rel = c["n"], c["half"], c["rel"]
        drawn = f"simulation, {c['beads']} beads" + (f" (1 step in {c['step']})"
                                                    if c["step"] > 1 else "")
        for row, ax in enumerate(axes[:, col]):
            ax.plot(c["tau"], c["v"], ".", ms=1.5, color="0.35", alpha=0.5,
                    rasterized=True, label=drawn)
            ax.plot(c["grid"], c["fitted"], "-", color=colour(0), lw=1.3,
                    label=rf"fit, $\lambda$ = {c['fitted_wavelength']:.2f} beads")
            ax.plot(c["grid"], c["continuum"], "--", color=colour(3), lw=1.3,
                    label=rf"Nesterenko, $\lambda$ = {c['continuum_wavelength']:.2f} beads")
            ax.set(ylabel=r"velocity $v/v_\mathrm{max}$", xlim=(-half, half))
            if row == 1:
                ax.set(yscale="log", ylim=(FLOOR, 3.0),
                       xlabel=r"co-moving position $\tau = x - Vt$ (beads)")
            else:
                ax.set_ylim(-0.03, 1.45)
                ax.set_title(f"$n = {n:g}$: $V$ = {c['V_fit']:.4g} m/s, {abs(rel):.2%} "
                             f"{'below' if rel < 0 else 'above'} continuum")
                ax.legend(loc="upper left", markerscale=4)
    return fig


def key(data) -> str:
    return "; ".join(f"n = {c['n']:g}: fitted V = {c['V_fit']:.4g} m/s vs continuum "
                     f"{c['V_continuum']:.4g} m/s ({c['rel']:+.2%})" for c in data["shapes"])
