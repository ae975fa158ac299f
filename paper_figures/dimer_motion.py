"""Exponent dimers (docs/model.md §7.8): pairs move as one for large ``|dn|``; at intermediate dn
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

import matplotlib.patheffects
import numpy as np

import sim
from paper_figures.context import subplots
from paper_figures.style import MARKERS, SYMBOLS, TEXT, colour
from quasiparticle.plots import velocity_map
from studies.decay import fit_scatter
from studies.dimer import N_BEADS, run_dimer

NAME = "dimer_motion"
CAPTION = ("Exponent dimers (contacts alternate n_a, n_b; SI convention): (a, b) velocities of "
           "four consecutive beads for large |dn| (dn = +0.5 and −1.0); (c) the leading-pulse "
           "energy for intermediate dn with fits E0 exp(−γ x); (d) the space-time diagram of the "
           "middle one.\n"
           "(a, b): the two beads of a pair (same colour, broad line and dashed) joined by the "
           "smaller, stiffer exponent move as one; (c): straight lines on the log scale are "
           "exponential decay.")
GAMMA, DN = SYMBOLS["decay_rate"], SYMBOLS["dimer_step"]
#: A white edge under the fitted lines, so that they show over the points.
HALO = [matplotlib.patheffects.Stroke(linewidth=2.4, foreground="white"),
        matplotlib.patheffects.Normal()]
#: Large ``|dn|``: (n_a, n_b) of the pair panels, and the first bead of the four shown.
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


def _draw_pair(ax, pair, letter):
    """The velocities of four consecutive beads of a large-|dn| dimer: two pairs (panel
    ``letter``)."""
    n_a, n_b, first = pair["n_a"], pair["n_b"], pair["first"]
    for k, bead in enumerate(range(first, first + 4)):
        # the partner dashed over its bead's broad, lighter line: both show where they agree
        partner = k % 2 == 1
        ax.plot(pair["t"] * 1e3, pair["v"][k], color=colour(k // 2), ls="--" if partner else "-",
                lw=1.1 if partner else 2.6, alpha=1.0 if partner else 0.45,
                label=f"bead {bead}" + (" (pair)" if partner else ""))
    ax.set(xlabel="time (ms)", ylabel="velocity (m/s)",
           title=f"({letter}) $n_a$ = {n_a:g}, $n_b$ = {n_b:g} ({DN} = {n_b - n_a:+g})\n"
                 f"pairs joined by $n$ = {min(n_a, n_b):g}".replace("-", "−"))
    ax.set_ylim(top=1.75 * max(np.max(v) for v in pair["v"]))   # room for the legend
    ax.legend(loc="upper left", ncol=2, title=_mismatch(pair), handlelength=1.6,
              columnspacing=1.0)


def _mismatch(pair) -> str:
    """How far neighbours' velocities differ, within and across pairs (the legend's title)."""
    return (r"max $|v_i - v_{i+1}|$ / peak:" f"\n{pair['within']:.1%} within pairs, "
            f"{pair['across']:.0%} across")


def plot(data, axes=None):
    fig, axes = subplots(axes, 2, 2, width=TEXT, aspect=0.8)
    for ax, pair, letter in zip(axes[0], data["pairs"], "ab", strict=True):
        _draw_pair(ax, pair, letter)
    dec, st = axes[1]
    for k, d in enumerate(data["decays"]):
        fit, dn, c, marker = d["fit"], d["dn"], colour(k), MARKERS[k % len(MARKERS)]
        dec.semilogy(d["x"], d["e"], marker, ms=1.8, color=c, alpha=0.6, ls="none", mew=0)
        xs = np.array([d["x"].min(), d["x"].max()])
        dec.semilogy(xs, fit["E0"] * np.exp(-fit["gamma"] * xs), "-", color=c, lw=1.2,
                     path_effects=HALO)
        dec.plot([], [], color=c, lw=1.2, marker=marker, ms=4,
                 label=f"{DN} = {dn:+g}: {GAMMA} = ({fit['gamma'] * 1e3:.2f} ± "
                       f"{fit['gamma_err'] * 1e3:.2f})" r"$\cdot 10^{-3}$"
                       f", rms {d['scatter']:.2f}")
    shown = data["space_time"]
    velocity_map(st, shown["times"], shown["v"], data["v0"], shown["axis"])
    st.set_title(f"(d) $n_a$ = {DECAY_NA:g}, {DN} = {shown['dn']:+g}, $N$ = {data['n_beads']}")
    dec.set(xlabel="leading-pulse position $x$ (beads)", ylabel="leading-pulse energy $E$ (J)",
            title=rf"(c) $n_a$ = {DECAY_NA:g}: fits $E_0\,e^{{-\gamma x}}$ ($\gamma$ per bead)")
    dec.legend(loc="upper center", bbox_to_anchor=(0.5, -0.22))
    return fig


def key(data) -> str:
    keys = [f"dn = {p['n_b'] - p['n_a']:+g} (n_a = {p['n_a']:g}): velocities differ by "
            f"{p['within']:.1%} within pairs, {p['across']:.1%} across" for p in data["pairs"]]
    gammas = [f"{d['fit']['gamma']:.3g} ± {d['fit']['gamma_err']:.2g} (dn = {d['dn']:+g}, "
              f"rms {d['scatter']:.2f})" for d in data["decays"]]
    return ("; ".join(keys) + f"; γ per bead (n_a = {DECAY_NA:g}, N = {data['n_beads']}; rms: "
            "scatter of ln E about the fit): " + ", ".join(gammas))
