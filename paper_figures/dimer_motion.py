"""Exponent dimers (docs/model.md §7.8): pairs move as one for large |dn|; at intermediate dn
the pulse decays.

A dimer alternates the contact exponents ``n_a, n_b, n_a, ...`` (contact 0 has ``n_a``,
:meth:`sim.Chain.dimer`), struck at bead 0 in the dissertation's SI convention. Overlaps are
about a micrometre there, so the contact with the smaller exponent is by far the stiffer:
for large ``|dn|`` the two beads it joins move as one (their velocities over time are
shown, for both signs of dn); for intermediate dn the leading pulse radiates and its energy
decays exponentially (:func:`studies.dimer.run_dimer`, the measurement of
:mod:`studies.decay` on windowed Blanes-Moan).
"""

from __future__ import annotations

import numpy as np

import sim
from paper_figures.context import subplots
from quasiparticle.plots import velocity_map
from studies.decay import fit_scatter
from studies.dimer import N_BEADS, run_dimer

NAME = "dimer_motion"
CAPTION = ("Exponent dimers (contacts alternate n_a, n_b; SI convention): top, velocities of four "
           "consecutive beads for large |dn| (dn = +0.5 and -1.0); bottom, the leading-pulse energy for "
           "intermediate dn with fits E0 exp(-gamma x), and a space-time diagram.\n"
           "Top: the two beads of a pair (same colour, solid and dashed) joined by the smaller, stiffer "
           "exponent move as one; bottom: straight lines on the log scale are exponential decay.")
#: Large |dn|: (n_a, n_b) of the pair panels, and the first bead of the four shown.
PAIRS = ((2.5, 3.0), (4.0, 3.0))
PAIR_FIRST = 30
PAIR_BEADS = 80
#: Intermediate dn (n_a = 2.5) of the decay panel; the space-time diagram shows the middle one.
DECAY_NA = 2.5
DECAY_DN = (0.05, 0.1, 0.2)
QUICK_BEADS = 120


def pair_mismatch(chain, probe, beads):
    """Largest velocity difference of neighbours over the run, over the larger of their peak
    speeds: median over the pairs joined by the stiffer contact ("within") and over the
    neighbours across the softer one ("across")."""
    within, across = [], []
    for i in beads[:-1]:
        a, b = probe.v[:, probe.column(i)], probe.v[:, probe.column(i + 1)]
        ratio = np.max(np.abs(a - b)) / max(np.max(np.abs(a)), np.max(np.abs(b)))
        stiff = chain.exponents[i] < chain.exponents[i - 1 if i > 0 else i + 1]
        (within if stiff else across).append(ratio)
    return float(np.median(within)), float(np.median(across))


def compute(ctx) -> dict:
    """The pair runs (four beads' velocities and how far neighbours differ) and the decay runs
    (leading-pulse energy, fits, and the space-time diagram of the middle one)."""
    n_beads = QUICK_BEADS if ctx.quick else N_BEADS
    watched = np.arange(PAIR_FIRST - 10, PAIR_FIRST + 30)
    pairs = []
    for n_a, n_b in PAIRS:
        chain, res = run_dimer(n_a, n_b, PAIR_BEADS, reach=PAIR_FIRST + 40, beads=watched,
                               snapshots=40)
        probe = res["probe"]
        # start the four beads at a pair: the contact inside a pair has the smaller exponent
        first = PAIR_FIRST if chain.exponents[PAIR_FIRST] < chain.exponents[PAIR_FIRST + 1] \
            else PAIR_FIRST + 1
        v_first, v_last = (probe.v[:, probe.column(b)] for b in (first, first + 3))
        t_first, t_last = probe.t[np.argmax(v_first)], probe.t[np.argmax(v_last)]
        rise = t_first - probe.t[np.argmax(v_first > 0.02 * v_first.max())]
        span = (probe.t >= t_first - 2 * rise) & (probe.t <= t_last + 2 * rise)
        within, across = pair_mismatch(chain, probe, watched)
        pairs.append({"n_a": n_a, "n_b": n_b, "first": first, "t": probe.t[span],
                      "v": [probe.v[span, probe.column(b)] for b in range(first, first + 4)],
                      "within": within, "across": across})
    decays = []
    space_time = None
    for k, dn in enumerate(DECAY_DN):
        n_b = round(DECAY_NA + dn, 4)
        chain, res = run_dimer(DECAY_NA, n_b, n_beads)
        decays.append({"dn": dn, "x": res["x"], "e": res["e"], "fit": res["fit"],
                       "scatter": fit_scatter(res)})
        if k == len(DECAY_DN) // 2:
            space_time = {"dn": dn, "times": res["times"], "v": res["v"],
                          "axis": sim.time_axis(chain.units, res["times"][-1])}
    return {"n_beads": n_beads, "v0": sim.DISSERTATION_SI.striker_velocity, "pairs": pairs,
            "decays": decays, "space_time": space_time}


def plot(data, axes=None):
    fig, axes = subplots(axes, 2, 2, figsize=(11, 8))
    for ax, pair in zip(axes[0], data["pairs"], strict=True):
        n_a, n_b, first = pair["n_a"], pair["n_b"], pair["first"]
        for k, (bead, color, ls) in enumerate(zip(range(first, first + 4), ("C0", "C0", "C1", "C1"),
                                                  ("-", "--", "-", "--"), strict=True)):
            ax.plot(pair["t"] * 1e3, pair["v"][k], color=color, ls=ls,
                    lw=1.6 if ls == "-" else 1.3, label=f"bead {bead}" + (" (pair)" if k % 2 else ""))
        within, across = pair["within"], pair["across"]
        dn = n_b - n_a
        ax.set(xlabel="time (ms)", ylabel="velocity (m/s)",
               title=f"n_a = {n_a:g}, n_b = {n_b:g} (dn = {dn:+g}): pairs joined by n = {min(n_a, n_b):g}\n"
                     f"max |v_i - v_(i+1)| / peak: {within:.1%} within pairs, {across:.0%} across")
        ax.legend(loc="upper left", fontsize=8)
    dec, st = axes[1]
    for k, d in enumerate(data["decays"]):
        fit, dn = d["fit"], d["dn"]
        dec.semilogy(d["x"], d["e"], ".", ms=3, color=f"C{k}", alpha=0.6)
        xs = np.array([d["x"].min(), d["x"].max()])
        dec.semilogy(xs, fit["E0"] * np.exp(-fit["gamma"] * xs), "-", color=f"C{k}", lw=1.5,
                     label=rf"dn = {dn:+g}: $\gamma$ = ({fit['gamma'] * 1e3:.2f} ± "
                           rf"{fit['gamma_err'] * 1e3:.2f})·10⁻³, rms {d['scatter']:.2f}")
    shown = data["space_time"]
    velocity_map(st, shown["times"], shown["v"], data["v0"], shown["axis"])
    st.set_title(f"space-time, n_a = {DECAY_NA:g}, dn = {shown['dn']:+g} (N = {data['n_beads']})")
    dec.set(xlabel="leading-pulse position x (beads)", ylabel="leading-pulse energy (J)",
            title=rf"intermediate dn (n_a = {DECAY_NA:g}): fits $E_0\,e^{{-\gamma x}}$, $\gamma$ per bead"
                  "\n(rms: scatter of ln E about the fit)")
    dec.legend(fontsize=8, loc="lower left")
    return fig


def key(data) -> str:
    keys = [f"dn = {p['n_b'] - p['n_a']:+g} (n_a = {p['n_a']:g}): velocities differ by "
            f"{p['within']:.1%} within pairs, {p['across']:.1%} across" for p in data["pairs"]]
    gammas = [f"{d['fit']['gamma']:.3g} ± {d['fit']['gamma_err']:.2g} (dn = {d['dn']:+g}, "
              f"rms {d['scatter']:.2f})" for d in data["decays"]]
    return ("; ".join(keys) + f"; gamma per bead (n_a = {DECAY_NA:g}, N = {data['n_beads']}; rms: "
            "scatter of ln E about the fit): " + ", ".join(gammas))
