"""Impurity examples (docs/model.md §7.4): an impurity of each sign of δn, and its beads' motion."""

from __future__ import annotations

import numpy as np
from matplotlib.lines import Line2D

from paper_figures.context import subplots
from paper_figures.style import TEXT, colour
from quasiparticle.plots import run_time_axis, velocity_map
from quasiparticle.waves import reflection_ratio
from studies.impurity import PROBE_BACK, passage_run

NAME = "impurity_examples"
CAPTION = ("One impurity contact (s = 1, exponent n_imp) in a chain of n = 4.0, for δn = n_imp - n "
           "< 0 (top) and > 0 (bottom): space-time diagrams (left; dashed: the impurity beads, "
           "dotted: the probe bead) and the s + 1 impurity beads' velocities (right).\n"
           "Velocities on the right are over v_in, the incoming peak at the probe bead; the two "
           "impurity beads' curves coincide where they move as one body (δn < 0).")
N = 4.0
N_IMP = (2.5, 5.0)
S = 1
#: First impurity bead and chain length: the study's set-up in full mode, a short chain in quick.
FULL = {"at": 60, "n_beads": 120}
QUICK = {"at": 20, "n_beads": 60}
#: The passage: while the fastest impurity bead moves faster than this fraction of v_in.
PASSAGE = 0.1
#: Impurity beads whose velocities stay within this fraction of v_in move as one body.
AS_ONE = 0.01
#: Room above the velocity curves for the numbers of their panel (a share of their range).
HEADROOM = 0.35
#: Times sampled for the space-time diagrams.
MAP_TIMES = 400
V_IN = r"$v_{\mathrm{in}}$"
EN_DASH = "\N{EN DASH}"


def _example(n_imp, at, n_beads) -> dict:
    """The passage run of one impurity (:func:`studies.impurity.passage_run`), its ratio
    ``|v_out / v_in|`` at the probe bead, and the velocities (over ``v_in``) of the impurity
    beads and their neighbours around the passage (times in s)."""
    run = passage_run(n=N, n_imp=n_imp, s=S, at=at, n_beads=n_beads)
    r = reflection_ratio(run, at - PROBE_BACK)
    beads = np.arange(at, at + S + 1)
    t = np.linspace(0.0, run.t_end, 3000)
    v = run.velocities(t) / r["v_in"]
    imp = v[beads]
    on = np.nonzero(np.abs(imp).max(axis=0) > PASSAGE)[0]
    spread = float(np.max(imp[:, on].max(axis=0) - imp[:, on].min(axis=0)))
    t0, t1 = t[on[0]], t[on[-1]]
    pad = 0.25 * (t1 - t0)
    window = (t >= t0 - pad) & (t <= t1 + pad)
    return {"dn": n_imp - N, "n_imp": n_imp, "run": run, "ratio": abs(r["ratio"]),
            "spread": spread, "passage": (t0, t1), "times": t[window],
            "impurity": imp[:, window],
            "neighbours": {bead: v[bead, window] for bead in (at - 1, at + S + 1)}}


def compute(ctx) -> dict:
    """Per sign of δn: the run, the impurity beads' velocities during the passage, their
    largest spread (over v_in) and the reflection ratio."""
    setup = QUICK if ctx.quick else FULL
    return {"at": setup["at"],
            "examples": [_example(n_imp, **setup) for n_imp in N_IMP]}


def _draw_map(ax, e, at):
    """The space-time diagram of one example (with its colour bar), with the impurity beads
    and the probe bead."""
    run = e["run"]
    t = np.linspace(0.0, run.t_end, MAP_TIMES)
    v0 = float(np.max(np.abs(run.initial_state.v)))
    velocity_map(ax, t, run.velocities(t).T, v0, run_time_axis(run))
    for edge in (at - 0.5, at + S + 0.5):
        ax.axvline(edge, color="k", ls="--", lw=0.8)
    ax.axvline(at - PROBE_BACK, color="k", ls=":", lw=1.0)
    contacts = f"contact {at}" if S == 1 else f"contacts {at}{EN_DASH}{at + S - 1}"
    ax.set_title(rf"$\delta n = {e['dn']:+.1f}$ ($n_{{\mathrm{{imp}}}} = {e['n_imp']:g}$) "
                 f"on {contacts}")


def _draw_velocities(ax, e, at):
    """The impurity beads' velocities (over v_in) and their neighbours' during the passage."""
    axis = run_time_axis(e["run"])
    times, imp = axis(e["times"]), e["impurity"]
    for bead, side, ls in ((at - 1, "before", "--"), (at + S + 1, "after", ":")):
        ax.plot(times, e["neighbours"][bead], color="0.55", lw=0.9, ls=ls,
                label=f"bead {bead} ({side} the impurity)")
    ax.fill_between(times, imp.min(axis=0), imp.max(axis=0), color=colour(3), alpha=0.2, lw=0,
                    label="spread of the impurity beads")
    for k, bead in enumerate(range(at, at + S + 1)):   # thick first, thin dashed on top
        ax.plot(times, imp[k], color=colour(k), lw=2.2 - 1.2 * k / max(S, 1),
                ls="-" if k == 0 else "--", label=f"impurity bead {bead}")
    ax.axvspan(*axis(np.asarray(e["passage"])), color="0.85", alpha=0.4, lw=0, zorder=0,
               label=f"passage (an impurity bead above {PASSAGE:g} {V_IN})")
    ax.axhline(0, color="0.4", lw=0.6)
    ax.set(xlabel=axis.label, ylabel=f"velocity / {V_IN}",
           title=rf"impurity beads {at}{EN_DASH}{at + S}, $\delta n = {e['dn']:+.1f}$")
    low, high = ax.get_ylim()   # headroom for the numbers, above the curves
    ax.set_ylim(low, high + HEADROOM * (high - low))
    ax.text(0.97, 0.96, f"largest spread {e['spread']:.2g} {V_IN}\n"
            rf"$|v_{{\mathrm{{out}}}}/v_{{\mathrm{{in}}}}|$ = {e['ratio']:.3f}",
            transform=ax.transAxes, ha="right", va="top",
            bbox={"boxstyle": "round", "fc": "white", "ec": "0.7"})


def plot(data, axes=None):
    """The figure; ``axes``, if given, is a 2 x 2 array (rows: the examples; columns:
    space-time diagram, impurity beads' velocities) of a figure with a constrained layout
    (the legend goes below, outside)."""
    fig, axes = subplots(axes, 2, 2, width=TEXT, aspect=0.8,
                         gridspec_kw={"width_ratios": (1.15, 1)})
    at = data["at"]
    for (map_ax, v_ax), e in zip(axes, data["examples"], strict=True):
        _draw_map(map_ax, e, at)
        _draw_velocities(v_ax, e, at)
    handles, labels = axes[0, 1].get_legend_handles_labels()
    handles += [Line2D([], [], color="k", ls="--", lw=0.8), Line2D([], [], color="k", ls=":")]
    labels += ["impurity beads' edges (left)", f"probe bead {at - PROBE_BACK} (left)"]
    fig.legend(handles, labels, loc="outside lower center", ncol=3)
    return fig


def key(data) -> str:
    examples = data["examples"]
    described = [f"{e['spread']:.2g} v_in at δn = {e['dn']:+.1f}"
                 + (f" (the {S + 1} beads move as one)" if e["spread"] < AS_ONE else "")
                 for e in examples]
    ratios = " and ".join(f"{e['ratio']:.3f}" for e in examples)
    return (f"impurity-bead velocity spread during the passage: {' vs '.join(described)}; "
            f"|v_out/v_in| = {ratios} (two-body s/(s+2) = {S / (S + 2):.3f})")
