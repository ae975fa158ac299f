"""Exponent disorder (docs/model.md §7.7): the leading pulse decays exponentially; bead-to-bead
transfer.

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

import matplotlib.patheffects
import numpy as np
from matplotlib.layout_engine import ConstrainedLayoutEngine
from matplotlib.lines import Line2D

import sim
from paper_figures.context import subplots
from paper_figures.style import MARKERS, SYMBOLS, TEXT, colour
from quasiparticle.plots import velocity_map
from quasiparticle.waves import energy_transfer
from studies import decay
from studies.decay import MARGIN, START, TRANSITS
from studies.disorder import N_BEADS, PER_BEAD

NAME = "disorder_decay"
CAPTION = ("Exponent disorder n_i = n̄ + r_i ε (SI convention): (a) space-time diagram, (b) "
           "leading-pulse energy against its position with fits E0 exp(−γ x), (c) the bead-to-bead "
           "transfer E_i/E_(i−1) against the exponent step n_i − n_(i−1), with linear fits.\n"
           "Straight lines on the log scale are exponential decay; a large scatter about them "
           "means the trailing radiation competes with the leading pulse; transfer > 1: bead i got "
           "more than bead i−1.")
GAMMA, EPS, NBAR = SYMBOLS["decay_rate"], SYMBOLS["disorder"], SYMBOLS["mean_exponent"]
#: The exponent step at bead i, right minus left (the transfer's variable).
STEP = r"$n_i - n_{i-1}$"
#: A white edge under the fitted lines, so that they show over the scattered points.
HALO = [matplotlib.patheffects.Stroke(linewidth=2.4, foreground="white"),
        matplotlib.patheffects.Normal()]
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
    return f"{NBAR} = {n_mean:g}, {EPS} = {eps:g}"


def _scaled(value, error) -> str:
    """``(value ± error)·10⁻³`` with three digits."""
    return f"({value * 1e3:.2f} ± {error * 1e3:.2f})" + r"$\cdot 10^{-3}$"


def _case_label(case) -> str:
    """A case's legend entry: its parameters, its fitted gamma and its transfer slope."""
    fit, slope = case["fit"], case["slope"]
    return (f"{_label(case['n_mean'], case['eps'])}\n"
            f"{GAMMA} = {_scaled(fit['gamma'], fit['gamma_err'])} per bead, "
            f"rms {case['scatter']:.2f}\n"
            f"transfer = {case['intercept']:.2f} {'+' if slope >= 0 else '−'} {abs(slope):.1f} "
            f"({STEP})")


def plot(data, axes=None):
    fig, axes = subplots(axes, 2, 2, width=TEXT, aspect=0.8)
    (st, dec), (tr, info) = axes
    if isinstance(fig.get_layout_engine(), ConstrainedLayoutEngine):   # given axes may have none
        fig.get_layout_engine().set(wspace=0.08)
    top, handles = 0.0, []
    for k, case in enumerate(data["cases"]):
        fit, c, marker = case["fit"], colour(k), MARKERS[k % len(MARKERS)]
        x, e = case["x"], case["e"]
        # the fit runs up to where the trail overtakes the pulse; the points beyond are open
        overtaken = np.isfinite(fit["x_overtake"])
        end = fit["x_overtake"] if overtaken else x.max()
        fitted = x <= end
        dec.semilogy(x[fitted], e[fitted], marker, ms=1.8, color=c, alpha=0.6, ls="none",
                     mew=0)
        dec.semilogy(x[~fitted], e[~fitted], marker, ms=2.2, mfc="none", mec=c, mew=0.5,
                     alpha=0.6, ls="none")
        xs = np.array([x.min(), end])
        dec.semilogy(xs, fit["E0"] * np.exp(-fit["gamma"] * xs), "-", color=c, lw=1.2,
                     path_effects=HALO)
        handles.append(Line2D([], [], color=c, lw=1.2, marker=marker, ms=4,
                              label=_case_label(case)))
        if overtaken:
            dec.axvline(end, color=c, ls=":", lw=1)
        top = max(top, e.max())
        dn, slope, intercept = case["dn"], case["slope"], case["intercept"]
        tr.plot(dn, case["ratio"], marker, ms=1.8, alpha=0.45, color=c, ls="none", mew=0)
        grid = np.array([dn.min(), dn.max()])
        tr.plot(grid, intercept + slope * grid, "-", color=c, lw=1.2, path_effects=HALO)
    shown = data["space_time"]
    if shown is not None:
        axis = shown["axis"]
        velocity_map(st, shown["times"], shown["v"], data["v0"], axis)
        st.plot(shown["x"], axis(shown["t"]), "k.", ms=1.5, label="leading pulse (tracked)")
        st.set_title(f"(a) {shown['label']}, $N$ = {data['n_beads']}, seed {SEED}")
    dec.set_ylim(top=top * 1.5)
    dec.set(xlabel="leading-pulse position $x$ (beads)", ylabel="leading-pulse energy $E$ (J)",
            title=r"(b) leading-pulse energy, fits $E_0\,e^{-\gamma x}$")
    tr.axhline(1.0, color="0.5", lw=0.8, ls=":")
    tr.set(xlabel=f"{STEP} (exponent step at bead $i$)",
           ylabel=r"$E_i/E_{i-1}$ (peak kinetic energies)",
           title="(c) bead-to-bead transfer, linear fits")
    # one legend for the three panels: the cases with their numbers, and the marks
    handles += [Line2D([], [], color="k", ls=":", lw=1,
                       label="trail overtakes the pulse: fit ends"),
                Line2D([], [], marker="o", ms=3, mfc="none", mec="0.3", ls="none",
                       label="energy after the overtake (not fitted)")]
    if shown is not None:
        handles.append(Line2D([], [], marker=".", ms=4, color="k", ls="none",
                              label="(a) leading pulse, tracked"))
    info.legend(handles=handles, loc="center", labelspacing=0.9, handlelength=2.5)
    info.set_axis_off()
    return fig


def key(data) -> str:
    keys, slopes = [], []
    for case in data["cases"]:
        fit, n_mean, eps = case["fit"], case["n_mean"], case["eps"]
        overtake = (f", trail overtakes at bead {fit['x_overtake']:.0f}"
                    if np.isfinite(fit["x_overtake"]) else "")
        keys.append(f"n̄={n_mean:g} ε={eps:g}: γ = {fit['gamma']:.3g} ± {fit['gamma_err']:.2g} "
                    f"(rms {case['scatter']:.2f}{overtake})")
        slopes.append(f"{case['slope']:.1f} (ε={eps:g}, n̄={n_mean:g})")
    return (f"{'; '.join(keys)} per bead (N = {data['n_beads']}; rms: scatter of ln E about the "
            f"fit); transfer slope d(E_i/E_(i-1))/dΔn = {', '.join(slopes)}")
