"""The contact law F(δ) = n a δ^(n-1) for several exponents, dimensionless and in SI."""

from __future__ import annotations

import numpy as np

import sim

NAME = "force_law"
CAPTION = """Contact force F = n a δ^(n-1) for n = 2 ... 5: left with a = 1 and δ in units of one length
(n < 3 is stiff at first contact); right the SI convention (steel, R = 4 mm, one a on every contact)."""
EXPONENTS = (2.0, 2.5, 3.0, 3.5, 4.0, 5.0)


def draw(ctx) -> str:
    conv = sim.DISSERTATION_SI
    a = conv.prefactor
    mu = conv.mass / 2
    natural = (mu * conv.striker_velocity**2 / (2 * a)) ** (1 / 2.5)   # Hertz striker overlap
    fig, (unit, si) = ctx.figure(1, 2, figsize=(10, 4))
    delta = np.linspace(0.0, 1.5, 400)
    overlap = np.geomspace(1e-2, 10.0, 400) * natural
    for n in EXPONENTS:
        unit.plot(delta, n * delta ** (n - 1), label=f"n = {n:g}")
        si.loglog(overlap * 1e6, n * a * overlap ** (n - 1), label=f"n = {n:g}")
    unit.set(xlabel="overlap δ (dimensionless)", ylabel="force F / a", ylim=(0, 8),
             title="a = 1: the exponent shapes the law")
    si.axvline(natural * 1e6, color="0.5", ls=":", lw=1)
    si.text(natural * 1e6 * 1.1, 1e-18, "Hertz striker overlap\nat 0.11 m/s", fontsize=8,
            color="0.3")
    si.set(xlabel="overlap δ (µm)", ylabel="contact force F (N)",
           title=f"SI: a = {a:.3g} N/m^n on every contact")
    unit.legend()
    ctx.save(fig, NAME)
    f25, f3 = 2.5 * a * natural**1.5, 3 * a * natural**2
    return (f"at the striker overlap {natural * 1e6:.2f} µm: F = {f25:.1f} N for n = 2.5, "
            f"{f3:.2e} N for n = 3 (the SI convention is part of the physics)")

