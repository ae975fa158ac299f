"""Impurity examples (docs/model.md §7.4): an impurity of each sign of δn, and its beads' motion."""

from __future__ import annotations

import numpy as np

from paper_figures.context import subplots
from quasiparticle.plots import space_time
from quasiparticle.waves import reflection_ratio
from studies.impurity import PROBE_BACK, passage_run

NAME = "impurity_examples"
CAPTION = """One impurity contact (s = 1) in a chain of n = 4.0, for δn = n_imp - n < 0 and > 0: space-time
diagrams (left) and the s + 1 impurity beads' velocities over v_in (the incoming peak at the dotted bead)."""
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


def _example(n_imp, at, n_beads) -> dict:
    """The passage run of one impurity (:func:`studies.impurity.passage_run`), its ratio
    ``|v_out / v_in|`` at the probe bead, and the velocities (over ``v_in``) of the impurity
    beads and their neighbours around the passage (times in ms)."""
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
            "spread": spread, "passage_ms": (t0 * 1e3, t1 * 1e3), "ms": t[window] * 1e3,
            "impurity": imp[:, window],
            "neighbours": {bead: v[bead, window] for bead in (at - 1, at + S + 1)}}


def compute(ctx) -> dict:
    """Per sign of δn: the run, the impurity beads' velocities during the passage, their
    largest spread (over v_in) and the reflection ratio."""
    setup = QUICK if ctx.quick else FULL
    return {"at": setup["at"],
            "examples": [_example(n_imp, **setup) for n_imp in N_IMP]}


def plot(data, axes=None):
    """The figure; ``axes``, if given, is a 2 x 2 array (rows: the examples; columns:
    space-time diagram, impurity beads' velocities) of a figure with a constrained layout
    (the legend goes below, outside)."""
    fig, axes = subplots(axes, 2, 2, figsize=(10, 8), gridspec_kw={"width_ratios": (1.15, 1)})
    at = data["at"]
    beads = np.arange(at, at + S + 1)
    for (map_ax, v_ax), e in zip(axes, data["examples"], strict=True):
        dn = e["dn"]
        space_time(e["run"], ax=map_ax)
        for edge in (at - 0.5, at + S + 0.5):
            map_ax.axvline(edge, color="k", ls="--", lw=0.8)
        map_ax.axvline(at - PROBE_BACK, color="k", ls=":", lw=1)
        contacts = f"contact {at}" if S == 1 else f"contacts {at}..{at + S - 1}"
        map_ax.set_title(f"δn = {dn:+.1f}: n_imp = {e['n_imp']:g} on {contacts} (dashed)")
        ms, imp = e["ms"], e["impurity"]
        for bead, neighbour in ((at - 1, "before"), (at + S + 1, "after")):
            v_ax.plot(ms, e["neighbours"][bead], color="0.6", lw=1,
                      ls="--" if neighbour == "before" else ":", label=f"bead {bead} ({neighbour})")
        v_ax.fill_between(ms, imp.min(axis=0), imp.max(axis=0),
                          color="tab:red", alpha=0.2, lw=0, label="spread of the impurity beads")
        for k, bead in enumerate(beads):   # thick first, thin dashed on top: both stay visible
            v_ax.plot(ms, imp[k], lw=2.6 - 1.4 * k / max(S, 1), ls="-" if k == 0 else "--",
                      label=f"impurity bead {bead}")
        v_ax.axvspan(*e["passage_ms"], color="0.85", alpha=0.4, lw=0, zorder=0,
                     label=f"passage (an impurity bead above {PASSAGE:g} v_in)")
        v_ax.axhline(0, color="0.4", lw=0.7)
        v_ax.set(xlabel="time (ms)", ylabel="velocity / v_in",
                 title=f"impurity beads {at}..{at + S}, δn = {dn:+.1f}")
        v_ax.text(0.97, 0.95, f"largest spread {e['spread']:.2g} v_in\n"
                  f"|v_out / v_in| = {e['ratio']:.3f}",
                  transform=v_ax.transAxes, ha="right", va="top", fontsize=9,
                  bbox={"boxstyle": "round", "fc": "white", "ec": "0.7"})
    handles, labels = axes[0, 1].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=3, frameon=False)
    return fig


def key(data) -> str:
    examples = data["examples"]
    described = [f"{e['spread']:.2g} v_in at δn = {e['dn']:+.1f}"
                 + (f" (the {S + 1} beads move as one)" if e["spread"] < AS_ONE else "")
                 for e in examples]
    ratios = " and ".join(f"{e['ratio']:.3f}" for e in examples)
    return (f"impurity-bead velocity spread during the passage: {' vs '.join(described)}; "
            f"|v_out/v_in| = {ratios} (two-body s/(s+2) = {S / (S + 2):.3f})")
