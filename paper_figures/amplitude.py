"""The amplitude dependence (docs/model.md §6, claim A.1), from the amplitude study: the wave
speed against its peak velocity with the continuum power law, and the reflection at an
interface and an impurity against the striker speed."""

from __future__ import annotations

import numpy as np

from paper_figures.context import subplots
from paper_figures.style import MARKERS, PALETTE, TEXT
from studies import amplitude

NAME = "amplitude"
CAPTION = """Left: solitary-wave speed V against its peak bead velocity, uniform n = 2.5 chain (SI), with the
continuum V ∝ v_max^((n-2)/n) and the fitted exponent; right: reflection against the striker speed v₀."""


def _label(dn: float) -> str:
    """The legend label of one series of :func:`studies.amplitude.series` (``dn`` NaN: the
    interface)."""
    if np.isnan(dn):
        return r"interface $3.0 \to 2.5$: $E_{\mathrm{refl}}/E_{\mathrm{in}}$"
    return rf"impurity $\delta n = {dn:+.2f}$: $|v_{{\mathrm{{out}}}}/v_{{\mathrm{{in}}}}|$"


def compute(ctx) -> dict:
    """The study's successful wave rows, each reflection series, and the fitted speed law."""
    table = ctx.table("amplitude")
    ok = table[table["status"] == "success"].sort_values("v0")
    return {"wave": ok[ok["kind"] == "wave"], "series": amplitude.series(ok),
            "law": amplitude.fit_speed_law(table)}


def plot(data, axes=None):
    """(a) the speed law, (b) the reflections; ``axes``, if given, two of them."""
    fig, (speed, reflection) = subplots(axes, 1, 2, width=TEXT, aspect=0.42)
    wave, law = data["wave"], data["law"]
    speed.plot(wave["v_max"], wave["V_continuum"], color="0.4", ls="--",
               label=rf"continuum, slope $(n-2)/n = {law['expected']:.2f}$")
    measured = (rf"measured, slope ${law['k']:.3f}$ "
                rf"$[{law['low']:.3f}, {law['high']:.3f}]$" if law["ok"] else "measured")
    speed.plot(wave["v_max"], wave["V_peak"], ls="none", marker="o", color=PALETTE[0],
               label=measured)
    if not law["ok"]:
        speed.text(0.05, 0.05, f"partial data: {law['note']}", transform=speed.transAxes)
    speed.set(xscale="log", yscale="log", xlabel=r"peak bead velocity $v_{\max}$ (m/s)",
              ylabel=r"wave speed $V$ (m/s)", title=r"(a) $V \propto v_{\max}^{\,k}$, $n = 2.5$")
    speed.legend(loc="upper left")
    for k, (_, column, rows, dn) in enumerate(data["series"]):
        reflection.plot(rows["v0"], rows[column], ls="none", marker=MARKERS[k % len(MARKERS)],
                        color=PALETTE[(k + 1) % len(PALETTE)], label=_label(dn))
    reflection.set(xscale="log", xlabel=r"striker speed $v_0$ (m/s)", ylabel="reflected share",
                   ylim=(0, None), title="(b) reflection against the striker speed")
    reflection.legend(loc="best")
    return fig


def key(data) -> str:
    law = data["law"]
    parts = [f"V ~ v_max^k: k = {law['k']:.4f} [{law['low']:.4f}, {law['high']:.4f}] against "
             f"the continuum's {law['expected']:.4f}" if law["ok"] else
             f"speed law not fitted ({law['note']})"]
    for kind, column, rows, _ in data["series"]:
        if len(rows):
            values = rows[column].to_numpy(float)
            parts.append(f"{kind} {column} {np.nanmin(values):.3f} to {np.nanmax(values):.3f} "
                         f"over v0 = {rows['v0'].min():g} to {rows['v0'].max():g} m/s")
    return "; ".join(parts)
