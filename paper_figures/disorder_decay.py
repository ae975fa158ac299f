"""Exponent disorder (docs/model.md §7.7): the leading pulse decays exponentially; bead-to-bead transfer.

Each case is the disorder study's measurement (:mod:`studies.disorder`, :mod:`studies.decay`):
a chain ``n_i = n_mean + r_i eps`` behind 20 monodisperse beads, struck at bead 0 in the
dissertation's SI convention, run on the windowed Blanes-Moan scheme at ``PER_BEAD`` steps
per uniform-chain bead transit for ``TRANSITS`` transits over the chain, with the leading
pulse (:func:`quasiparticle.waves.leading_pulse`) found on ``SNAPSHOTS`` snapshots and
``E0 exp(-gamma x)`` fitted over the beads ``[START, N - MARGIN]``
(:func:`quasiparticle.waves.energy_decay`); a case of the study's grid gives the study's
gamma exactly. The same runs give the transfer ``E_i / E_(i-1)`` of the largest kinetic
energies of neighbouring beads against ``n_i - n_(i-1)``, the exponents right and left of
bead ``i`` (docs/model.md §5).
"""

from __future__ import annotations

import numpy as np

import sim
from paper_figures.context import subplots
from quasiparticle.plots import velocity_map
from quasiparticle.waves import energy_transfer
from studies import decay
from studies.decay import MARGIN, START, TRANSITS
from studies.disorder import N_BEADS, PER_BEAD

NAME = "disorder_decay"
CAPTION = ("Exponent disorder n_i = n̄ + r_i ε (SI convention): space-time diagram, leading-pulse energy "
           "against its position with fits E0 exp(-gamma x), and the bead-to-bead transfer E_i/E_(i-1) "
           "against n_i - n_(i-1).\n"
           "Straight lines on the log scale are exponential decay; a large scatter about them means the "
           "trailing radiation competes with the leading pulse; transfer > 1: bead i got more than bead i-1.")
#: (n_mean, eps) of the shown cases; the space-time diagram shows ``SPACE_TIME``. Seed 1 of
#: the study's seeds throughout.
CASES = ((2.5, 0.04), (2.5, 0.16), (3.5, 0.04), (3.5, 0.16))
QUICK_CASES = ((2.5, 0.04), (2.5, 0.16), (3.0, 0.16))
SPACE_TIME = (2.5, 0.16)
SEED = 1
#: Quick mode: the quick grid's 300 beads.
QUICK_BEADS = 300
#: Beads probed at every step for the transfer (from START on; bounds the memory in full mode).
TRANSFER_BEADS = 300
#: The transfer is taken only this many beads behind the furthest leading-pulse position.
REACH_MARGIN = 5


def transfer(chain, probe, first, last):
    """``dn_i = n_i - n_(i-1)`` and ``E_i / E_(i-1)`` (:func:`quasiparticle.waves.energy_transfer`)
    for the beads ``first < i <= last`` (all probed, and all reached by the pulse)."""
    k = np.array([probe.column(b) for b in range(first, last + 1)])
    beads = np.arange(first + 1, last + 1)
    return (chain.exponents[beads] - chain.exponents[beads - 1],
            energy_transfer(probe.v[:, k], chain.masses[first:last + 1]))


def _gamma_label(fit) -> str:
    return rf"$\gamma$ = ({fit['gamma'] * 1e3:.2f} ± {fit['gamma_err'] * 1e3:.2f})·10⁻³"


def compute(ctx) -> dict:
    """Per case: the leading-pulse energy and its fit, the transfer and its linear fit; and the
    space-time diagram of ``SPACE_TIME``."""
    conv = sim.DISSERTATION_SI
    cases = QUICK_CASES if ctx.quick else CASES
    n_beads = QUICK_BEADS if ctx.quick else N_BEADS
    transits = {n: conv.transit(n) for n in sorted({c[0] for c in cases})}
    first, last = START, min(START + TRANSFER_BEADS, n_beads - MARGIN)
    shown, space_time = [], None
    for n_mean, eps in cases:
        chain, state = conv.scene("disordered", n_mean=n_mean, epsilon=eps, seed=SEED,
                                  n_beads=n_beads)
        tau = transits[n_mean]
        res = decay.tracked_decay(chain, state, t_end=TRANSITS * tau * (n_beads - MARGIN),
                                  dt=tau / PER_BEAD, beads=np.arange(first, last + 1))
        reached = min(last, int(res["x"].max()) - REACH_MARGIN)   # beads the pulse passed
        dn, ratio = transfer(chain, res["probe"], first, reached)
        slope, intercept = np.polyfit(dn, ratio, 1)
        shown.append({"n_mean": n_mean, "eps": eps, "x": res["x"], "e": res["e"], "fit": res["fit"],
                      "scatter": decay.fit_scatter(res), "dn": dn, "ratio": ratio,
                      "slope": slope, "intercept": intercept})
        if (n_mean, eps) == SPACE_TIME:
            space_time = {"label": _label(n_mean, eps), "times": res["times"], "v": res["v"],
                          "x": res["x"], "t": res["t"],
                          "axis": sim.time_axis(chain.units, res["times"][-1])}
    return {"n_beads": n_beads, "v0": conv.striker_velocity, "cases": shown,
            "space_time": space_time}


def _label(n_mean, eps) -> str:
    return f"n̄ = {n_mean:g}, ε = {eps:g}"


def plot(data, axes=None):
    fig, (st, dec, tr) = subplots(axes, 1, 3, figsize=(15, 4.6),
                                  gridspec_kw={"width_ratios": [1.15, 1, 1]})
    top = 0.0
    for k, case in enumerate(data["cases"]):
        fit, c = case["fit"], f"C{k}"
        label = _label(case["n_mean"], case["eps"])
        dec.semilogy(case["x"], case["e"], ".", ms=3, color=c, alpha=0.6)
        # the fit runs up to where the trail overtakes the pulse (dotted beyond)
        end = fit["x_overtake"] if np.isfinite(fit["x_overtake"]) else case["x"].max()
        xs = np.array([case["x"].min(), end])
        dec.semilogy(xs, fit["E0"] * np.exp(-fit["gamma"] * xs), "-", color=c, lw=1.5,
                     label=f"{label}: {_gamma_label(fit)}, rms {case['scatter']:.2f}")
        if np.isfinite(fit["x_overtake"]):
            dec.axvline(end, color=c, ls=":", lw=1)
        top = max(top, case["e"].max())
        dn, slope, intercept = case["dn"], case["slope"], case["intercept"]
        tr.plot(dn, case["ratio"], ".", ms=3, alpha=0.4, color=c)
        grid = np.array([dn.min(), dn.max()])
        tr.plot(grid, intercept + slope * grid, "-", color=c, lw=1.5,
                label=f"{label}: {intercept:.2f} {slope:+.1f}·Δn")
    shown = data["space_time"]
    if shown is not None:
        axis = shown["axis"]
        velocity_map(st, shown["times"], shown["v"], data["v0"], axis)
        st.plot(shown["x"], axis(shown["t"]), "k.", ms=2,
                label="leading pulse (fitted part)")
        st.legend(loc="upper left", fontsize=8)
        st.set_title(f"space-time, {shown['label']} (N = {data['n_beads']}, seed {SEED})")
    dec.set(xlabel="leading-pulse position x (beads)", ylabel="leading-pulse energy (J)",
            title="leading-pulse energy, fits $E_0\\,e^{-\\gamma x}$ ($\\gamma$ per bead;\n"
                  "rms: scatter of ln E about the fit)")
    dec.set_ylim(top=top * 4)   # room for the legend above the data
    dec.legend(fontsize=7.5, loc="upper right")
    tr.axhline(1.0, color="0.5", lw=0.8, ls=":")
    tr.set(xlabel="n_i - n_(i-1)  (right minus left exponent of bead i)",
           ylabel="transfer E_i / E_(i-1) (max kinetic energies)",
           title="bead-to-bead transfer, linear fits")
    tr.legend(fontsize=7.5, loc="upper left")
    return fig


def key(data) -> str:
    keys, slopes = [], []
    for case in data["cases"]:
        fit, n_mean, eps = case["fit"], case["n_mean"], case["eps"]
        overtake = (f", trail overtakes at bead {fit['x_overtake']:.0f}"
                    if np.isfinite(fit["x_overtake"]) else "")
        keys.append(f"n̄={n_mean:g} ε={eps:g}: gamma = {fit['gamma']:.3g} ± {fit['gamma_err']:.2g} "
                    f"(rms {case['scatter']:.2f}{overtake})")
        slopes.append(f"{case['slope']:.1f} (ε={eps:g}, n̄={n_mean:g})")
    return (f"{'; '.join(keys)} per bead (N = {data['n_beads']}; rms: scatter of ln E about the fit); "
            f"transfer slope d(E_i/E_(i-1))/dΔn = "
            f"{', '.join(slopes)}")
