"""Interfaces under exponent noise (docs/model.md §7.5), from the perturbation study."""

from __future__ import annotations

import numpy as np

from paper_figures.context import subplots
from quasiparticle.plots import space_time
from studies import perturbation
from studies.interface import NOISE_FLOOR

NAME = "perturbation"
CAPTION = """Interfaces 3.0 -> 3.0 ± 0.5 with noise sigma |Δn| on every exponent: top an example noisy chain;
bottom E_refl/E_in against sigma/|Δn| (grey: noise alone), its excess, and the study's survival thresholds."""
COLOURS = {0.5: "tab:blue", -0.5: "tab:red"}
#: The example run: the study's set-up in full mode, a shorter chain in quick (same draws).
FULL = {"at": 50, "n_beads": 150}
QUICK = {"at": 25, "n_beads": 60}
SEED = 1
#: The noise symbol in figure text (mathtext).
SIGMA = r"$\sigma$"


def _colour(dn):
    return COLOURS.get(round(float(dn), 3), "tab:green" if dn > 0 else "tab:purple")


def _survival(r, sigma="sigma"):
    """The threshold row ``r`` of :func:`studies.perturbation.thresholds` in words."""
    if not np.isfinite(r.sigma_max):
        return "never stands out"
    if r.sigma_err == 0:   # it survived at the grid's largest sigma: only a lower bound
        return f"survives at every {sigma}/|Δn| tested (≥ {r.sigma_max:.3g})"
    return f"survives to {sigma}/|Δn| = {r.sigma_max:.3g} ± {r.sigma_err:.2g}"


def _stats(rows):
    """Mean and standard error of ``E_refl_frac`` per sigma (0 error for a single seed)."""
    g = rows.groupby("sigma")["E_refl_frac"]
    se = (g.std(ddof=1) / np.sqrt(g.count())).fillna(0.0)
    return g.mean(), se


def compute(ctx) -> dict:
    """The study's table (quick or full) read as the figure shows it, the example chains'
    exponents at the largest noise, and the example run of the decreasing interface."""
    table = ctx.table("perturbation")
    ok = table[table["status"] == "success"]
    background = ok["background"].astype(bool)
    signals, backs = ok[~background], ok[background]
    setup = QUICK if ctx.quick else FULL
    sigma_ex = float(signals["sigma"].max())
    dn_ex = float(min(signals["dn"]))   # the decreasing interface reflects most
    profiles = []
    for dn in sorted(signals["dn"].unique(), reverse=True):
        chain, _ = perturbation.noisy_interface_chain(dn=dn, sigma=sigma_ex, seed=SEED, **setup)
        contacts = np.arange(chain.n_contacts) + 0.5
        profiles.append({"dn": dn, "contacts": contacts, "exponents": chain.exponents,
                         "clean": np.where(contacts < setup["at"], perturbation.N1,
                                           perturbation.N1 + dn)})
    reflection = []
    for dn, rows in signals.groupby("dn"):
        mean, se = _stats(rows)
        b_mean, b_se = _stats(backs[backs["dn"].abs() == abs(dn)])
        reflection.append({"dn": dn, "sigma": rows["sigma"], "E_refl_frac": rows["E_refl_frac"],
                           "mean": mean, "se": se, "b_mean": b_mean.reindex(mean.index).fillna(0.0),
                           "b_se": b_se.reindex(mean.index).fillna(0.0)})
    noise_alone = [(size, *_stats(own)) for size, own in backs.groupby(backs["dn"].abs())]
    run = perturbation.noisy_interface_run(dn=dn_ex, sigma=sigma_ex, seed=SEED, **setup)
    return {"at": setup["at"], "sigma_ex": sigma_ex, "dn_ex": dn_ex, "profiles": profiles,
            "run": run, "reflection": reflection, "noise_alone": noise_alone,
            "thresholds": perturbation.thresholds(table), "sigma_top": float(ok["sigma"].max())}


def plot(data, axes=None):
    """The figure; ``axes``, if given, is a 2 x 2 array (top: exponents, space-time diagram;
    bottom: reflection, its excess) of a figure with a constrained layout (the legend goes
    below, outside)."""
    fig, axes = subplots(axes, 2, 2, figsize=(10, 8))
    (profile_ax, map_ax), (refl_ax, excess_ax) = axes
    at, sigma_ex, dn_ex, found = data["at"], data["sigma_ex"], data["dn_ex"], data["thresholds"]
    # --- top left: the exponents of the example chains
    for p in data["profiles"]:
        dn = p["dn"]
        profile_ax.plot(p["contacts"], p["exponents"], color=_colour(dn), lw=0.9, marker=".",
                        ms=3, label=f"Δn = {dn:+.1f}")
        profile_ax.plot(p["contacts"], p["clean"], color=_colour(dn), lw=1.5, ls="--", alpha=0.7)
    profile_ax.axhline(NOISE_FLOOR, color="0.5", ls=":", lw=1)
    profile_ax.text(0.99, NOISE_FLOOR, f"floor {NOISE_FLOOR:g}", transform=profile_ax.get_yaxis_transform(),
                    ha="right", va="bottom", fontsize=8, color="0.4")
    low, high = profile_ax.get_ylim()
    profile_ax.set(xlabel="contact (between beads i and i + 1)", ylabel="contact exponent n_i",
                   title=f"exponents at {SIGMA}/|Δn| = {sigma_ex:g} (seed {SEED}); dashed: none",
                   ylim=(min(low, NOISE_FLOOR - 0.05), high + 0.25 * (high - low)))
    profile_ax.legend(loc="upper right", ncol=2)
    # --- top right: the noisy decreasing interface, run
    space_time(data["run"], ax=map_ax)
    map_ax.axvline(at - 0.5, color="k", ls="--", lw=0.8)
    map_ax.set_title(f"Δn = {dn_ex:+.1f}, {SIGMA}/|Δn| = {sigma_ex:g}: noise scatters everywhere")
    # --- bottom: reflection against noise, and its excess over noise alone
    for r in data["reflection"]:
        colour, mean, se = _colour(r["dn"]), r["mean"], r["se"]
        refl_ax.scatter(r["sigma"], r["E_refl_frac"], color=colour, s=10, alpha=0.4, lw=0)
        refl_ax.errorbar(mean.index, mean, yerr=se, color=colour, marker="o", ms=5, capsize=3,
                         label=f"interface Δn = {r['dn']:+.1f}")
        excess_ax.errorbar(mean.index, mean - r["b_mean"], yerr=2 * (se + r["b_se"]), color=colour,
                           marker="o", ms=5, capsize=3)
    for size, b_mean, b_se in data["noise_alone"]:
        refl_ax.errorbar(b_mean.index, b_mean, yerr=b_se, color="0.45", ls="--", marker="s", ms=4,
                         capsize=3, label=f"noise alone (n = {perturbation.N1:g}), |Δn| = {size:g}")
    for r in found.itertuples():
        if not np.isfinite(r.sigma_max):
            continue
        for ax in (refl_ax, excess_ax):
            ax.axvline(r.sigma_max, color=_colour(r.dn), ls=":", lw=1.2)
            if r.sigma_err > 0:
                ax.axvspan(r.sigma_max - r.sigma_err, r.sigma_max + r.sigma_err,
                           color=_colour(r.dn), alpha=0.08, lw=0)
        refl_ax.plot([], [], color=_colour(r.dn), ls=":", label=f"Δn = {r.dn:+.1f} {_survival(r, SIGMA)}")
    excess_ax.axhline(0, color="0.4", lw=0.8)
    refl_ax.set(xlabel=f"noise {SIGMA} / |Δn|", ylabel="reflected energy E_refl / E_in", ylim=(0, None),
                title="reflection (dots: seeds, bars: standard error)")
    excess_ax.set(xlabel=f"noise {SIGMA} / |Δn|", ylabel="excess E_refl / E_in over noise alone",
                  title="excess ± 2 standard errors; dotted: threshold")
    handles, labels = refl_ax.get_legend_handles_labels()
    order = sorted(range(len(labels)), key=lambda k: "survives" in labels[k])   # data first
    handles, labels = [handles[k] for k in order], [labels[k] for k in order]
    fig.legend(handles, labels, loc="outside lower center", ncol=2, frameon=False)
    for ax in (refl_ax, excess_ax):
        # the study's sigmas are log-spaced from 0.0025; linear below 1e-3 keeps sigma = 0
        ax.set_xscale("symlog", linthresh=1e-3, linscale=0.5)
        ax.set_xlim(0.0, max(0.1, data["sigma_top"]) * 1.3)
    return fig


def key(data) -> str:
    parts = [f"Δn = {r.dn:+.1f} {_survival(r)}" for r in data["thresholds"].itertuples()]
    return "the reflection stands out over noise alone: " + "; ".join(parts)
