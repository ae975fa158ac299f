"""The contact law F(δ) = n a δ^(n-1) (a in N/m^(n-1)) for several exponents, dimensionless and in SI."""

from __future__ import annotations

import numpy as np

import sim
from paper_figures.context import subplots

NAME = "force_law"
CAPTION = """Contact force F = n a δ^(n-1) for n = 2 ... 5: left with a = 1 and δ in units of one length
(n < 3 is stiff at first contact); right the SI convention (steel, R = 4 mm, one a on every contact)."""
EXPONENTS = (2.0, 2.5, 3.0, 3.5, 4.0, 5.0)


def compute(ctx) -> dict:
    """The law on a dimensionless range and around the SI striker's natural overlap."""
    conv = sim.DISSERTATION_SI
    a = conv.prefactor
    natural = (conv.mass / 2 * conv.striker_velocity**2 / (2 * a)) ** (1 / 2.5)   # Hertz, m
    delta = np.linspace(0.0, 1.5, 400)
    overlap = np.geomspace(1e-2, 10.0, 400) * natural
    return {"a": a, "natural": natural, "delta": delta, "overlap": overlap,
            "unit": {n: n * delta ** (n - 1) for n in EXPONENTS},
            "si": {n: n * a * overlap ** (n - 1) for n in EXPONENTS}}


def plot(data, axes=None):
    fig, (unit, si) = subplots(axes, 1, 2, aspect=0.42)
    for n in EXPONENTS:
        unit.plot(data["delta"], data["unit"][n], label=f"$n = {n:g}$")
        si.loglog(data["overlap"] * 1e6, data["si"][n], label=f"$n = {n:g}$")
    unit.set(xlabel=r"overlap $\delta$ (dimensionless)", ylabel=r"force $F/a$", ylim=(0, 8),
             title=r"$a = 1$: the exponent shapes the law")
    natural = data["natural"] * 1e6
    si.axvline(natural, color="0.5", ls=":", lw=1)
    si.text(natural * 0.85, 1e-18, "Hertz striker\noverlap at\n0.11 m/s", color="0.3", ha="right")
    mantissa, exponent = f"{data['a']:.2e}".split("e")
    si.set(xlabel=r"overlap $\delta$ (µm)", ylabel=r"contact force $F$ (N)",
           title=rf"SI: $a = {mantissa}\times10^{{{int(exponent)}}}$ N m$^{{1-n}}$ on every contact")
    unit.legend()
    return fig


def key(data) -> str:
    a, natural = data["a"], data["natural"]
    f25, f3 = 2.5 * a * natural**1.5, 3 * a * natural**2
    return (f"at the striker overlap {natural * 1e6:.2f} µm: F = {f25:.1f} N for n = 2.5, "
            f"{f3:.2e} N for n = 3 (the SI convention is part of the physics)")
