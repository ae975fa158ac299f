"""Wavelength and speed of the formed solitary wave against n, and the continuum model's error."""

from __future__ import annotations

import numpy as np
from matplotlib.ticker import FixedLocator, FormatStrFormatter, NullFormatter

from paper_figures.context import subplots
from quasiparticle.theory import nesterenko_wavelength

NAME = "monodisperse_scaling"
CAPTION = """Monodisperse study (SI, 0.11 m/s striker): wavelength (shape fit, excited beads) and wave speed
against n with the continuum (Nesterenko) predictions; right, the speed's relative error (grows with n)."""


def compute(ctx) -> dict:
    """The study's successful runs by n, the continuum wavelength and the speed error (%)."""
    table = ctx.table("monodisperse")
    ok = table[table["status"] == "success"].sort_values("n")
    n = ok["n"].to_numpy(float)
    smooth = np.linspace(n.min(), n.max(), 200)
    return {"rows": ok, "n": n, "smooth": smooth,
            "L_continuum": nesterenko_wavelength(smooth),
            "L_continuum_first": nesterenko_wavelength(n.min()),
            "rel": 100 * ok["V_rel_error"].to_numpy(float)}


def plot(data, axes=None):
    ok, n, rel = data["rows"], data["n"], data["rel"]
    fig, (length, speed, error) = subplots(axes, 1, 3, figsize=(13, 4.2))

    length.semilogy(data["smooth"], data["L_continuum"], "-", color="tab:red",
                    label="continuum  L = π/(n-2) √(n(n-1)/6)")
    length.semilogy(n, ok["L_fit"], "o", ms=4, color="tab:blue", label="shape fit π / B")
    length.semilogy(n, ok["L_excited"], "s", ms=4, mfc="none", color="0.3",
                    label="excited beads (overlap > 0.1% of max)")
    length.set(xlabel="contact exponent n", ylabel="wavelength (beads)",
               title="wavelength against n")
    length.yaxis.set_major_locator(FixedLocator([1, 1.5, 2, 3, 4, 6, 10, 15, 20, 30]))
    length.yaxis.set_major_formatter(FormatStrFormatter("%g"))
    length.yaxis.set_minor_formatter(NullFormatter())
    top = max(ok["L_excited"].max(), ok["L_fit"].max(), data["L_continuum_first"])
    length.set_ylim(top=2.2 * top)   # room for the legend above the points
    length.legend(frameon=False, loc="upper right")

    speed.semilogy(n, ok["V_continuum"], "-", color="tab:red",
                   label="continuum (2c²/n)^(1/n) v_max^((n-2)/n)")
    speed.semilogy(n, ok["V_fit"], "o", ms=4, color="tab:blue", label="shape-collapse fit")
    speed.set(xlabel="contact exponent n", ylabel="wave speed (m/s)",
              title="wave speed (at the measured peak velocity)")
    speed.legend(frameon=False, loc="upper right")

    error.plot(n, rel, "o-", ms=4, color="tab:blue")
    error.axhline(0, color="0.5", lw=0.8)
    error.set(xlabel="contact exponent n", ylabel="V_fit / V_continuum - 1 (%)",
              title="continuum speed error grows with n")
    return fig


def key(data) -> str:
    n, rel = data["n"], data["rel"]
    worst = int(np.argmax(np.abs(rel)))
    best = int(np.argmin(np.abs(rel)))
    return (f"max |speed error| vs continuum {abs(rel[worst]):.2f}% at n = {n[worst]:g} "
            f"(least {abs(rel[best]):.2f}% at n = {n[best]:g}; {len(n)} exponents)")
