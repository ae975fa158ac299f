"""Interfaces under exponent noise (docs/model.md §7.5), from the perturbation study."""

from __future__ import annotations

import matplotlib.ticker as mticker
import numpy as np

from paper_figures.context import subplots
from paper_figures.style import TEXT, colour
from quasiparticle.plots import space_time
from studies import perturbation
from studies.interface import NOISE_FLOOR

NAME = "perturbation"
#: The noise's symbol in plain text (the caption, the key).
SIGMA = "\N{GREEK SMALL LETTER SIGMA}"
CAPTION = (f"Interfaces 3.0 → 3.0 ± 0.5 with Gaussian noise of standard deviation {SIGMA} |Δn| on "
           f"every contact exponent: (a) example noisy chains, (b) a noisy Δn < 0 run, (c) the "
           f"reflected energy E_refl/E_in against {SIGMA}/|Δn|, (d) its excess over the noise "
           f"alone.\n(c) small open markers: single seeds; filled: their mean ± standard error "
           f"({SIGMA} = 0: the noise-free interface); (d) the excess in combined standard errors "
           f"z: the reflection stands out while z > 2, up to the dotted threshold (band: its "
           f"bracket).")
#: The example run: the study's set-up in full mode, a shorter chain in quick (same draws).
FULL = {"at": 50, "n_beads": 150}
QUICK = {"at": 25, "n_beads": 60}
SEED = 1
#: The noise in figure text (mathtext).
NOISE = r"$\sigma/|\Delta n|$"
#: The symmetric-log noise axis: linear within this noise (so that σ = 0 shows), and the
#: room left of σ = 0 and beyond the largest σ.
LINEAR_NOISE = 1e-3
LEFT_OF_ZERO = 3e-4
BEYOND_LARGEST = 1.6


def _colour(dn):
    """The colour of an interface: the first of the palette for Δn > 0, the fourth for < 0."""
    return colour(0 if dn > 0 else 3)


def _survival(r, sigma=SIGMA):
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


def _excess_z(rows, backs):
    """Per noisy sigma with a background: the z-score of the interface's excess over the
    noise alone (:func:`studies.perturbation.excess_z`, the study's criterion)."""
    sigmas, z = [], []
    for sigma, own in rows[rows["sigma"] > 0].groupby("sigma"):
        back = backs.loc[backs["sigma"] == sigma, "E_refl_frac"].to_numpy(float)
        if back.size:
            sigmas.append(float(sigma))
            z.append(float(perturbation.excess_z(own["E_refl_frac"].to_numpy(float), back)))
    return np.array(sigmas), np.array(z)


def compute(ctx) -> dict:
    """The study's table (quick or full) read as the figure shows it, the example chains'
    exponents at the largest noise, and the example run of the decreasing interface."""
    table = ctx.table("perturbation")
    ok = table[table["status"] == "success"]
    # the interfaces from n1 = 3.0 (3.5 -> 3.0 shares dn = -0.5 with 3.0 -> 2.5: its rows are
    # the study's claims', not this figure's)
    ok = ok[perturbation.n1_of(ok) == perturbation.N1]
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
        own = backs[backs["dn"].abs() == abs(dn)]
        z_sigmas, z = _excess_z(rows, own)
        reflection.append({"dn": dn, "sigma": rows["sigma"], "E_refl_frac": rows["E_refl_frac"],
                           "mean": mean, "se": se, "z_sigma": z_sigmas, "z": z})
    noise_alone = [(size, own["sigma"], own["E_refl_frac"], *_stats(own))
                   for size, own in backs.groupby(backs["dn"].abs())]
    run = perturbation.noisy_interface_run(dn=dn_ex, sigma=sigma_ex, seed=SEED, **setup)
    return {"at": setup["at"], "sigma_ex": sigma_ex, "dn_ex": dn_ex, "profiles": profiles,
            "run": run, "reflection": reflection, "noise_alone": noise_alone,
            "thresholds": perturbation.thresholds(ok), "sigma_top": float(ok["sigma"].max())}


def _draw_profiles(ax, data):
    """(a) The exponents of the example chains, and those without noise (dashed)."""
    for p in data["profiles"]:
        c = _colour(p["dn"])
        ax.plot(p["contacts"], p["exponents"], color=c, lw=0.7, marker="o", ms=1.8,
                label=rf"$\Delta n = {p['dn']:+.1f}$")
        ax.plot(p["contacts"], p["clean"], color=c, lw=1.2, ls="--", alpha=0.7)
    ax.plot([], [], color="0.4", lw=1.2, ls="--", label="without noise")
    ax.axhline(NOISE_FLOOR, color="0.5", ls=":", lw=1)
    ax.text(0.99, NOISE_FLOOR, f"exponent floor {NOISE_FLOOR:g}", color="0.35", ha="right",
            va="top", transform=ax.get_yaxis_transform())   # below the floor: no data there
    low, high = ax.get_ylim()
    low = min(low, NOISE_FLOOR)
    ax.set(xlabel=r"contact (between beads $i$ and $i + 1$)", ylabel=r"contact exponent $n_i$",
           ylim=(low - 0.12 * (high - low), high + 0.3 * (high - low)),
           title=rf"(a) exponents at $\sigma/|\Delta n| = {data['sigma_ex']:g}$ (seed {SEED})")
    ax.legend(loc="upper left", ncol=3)


def _draw_reflection(ax, data):
    """(c) The reflected energy against the noise: seeds, their means, the noise alone."""
    for r in data["reflection"]:
        c, mean, se = _colour(r["dn"]), r["mean"], r["se"]
        ax.plot(r["sigma"], r["E_refl_frac"], ls="none", marker="o", ms=3, mfc="none", mec=c,
                mew=0.6, alpha=0.8)
        ax.errorbar(mean.index, mean, yerr=se, color=c, ls="none", marker="o", ms=4.5,
                    capsize=2.5, elinewidth=0.9, label=rf"interface $\Delta n = {r['dn']:+.1f}$")
    for size, sigma, values, mean, se in data["noise_alone"]:
        ax.plot(sigma, values, ls="none", marker="s", ms=3, mfc="none", mec="0.45", mew=0.6)
        ax.errorbar(mean.index, mean, yerr=se, color="0.45", ls="none", marker="s", ms=4,
                    capsize=2.5, elinewidth=0.9,
                    label=rf"noise alone ($n = {perturbation.N1:g}$, $|\Delta n| = {size:g}$)")
    ax.plot([], [], ls="none", marker="o", ms=3, mfc="none", mec="0.45", mew=0.6,
            label="single seeds (open markers)")
    ax.set_yscale("log")
    ax.set(ylabel=r"reflected energy $E_{\mathrm{refl}}/E_{\mathrm{in}}$ (log scale)",
           title="(c) reflection against noise")


def _draw_excess(ax, data):
    """(d) The excess over the noise alone in standard errors, with the survival level."""
    for r in data["reflection"]:
        ax.plot(r["z_sigma"], r["z"], ls="none", marker="o", ms=4.5, color=_colour(r["dn"]))
    ax.axhline(perturbation.LEVEL, color="k", ls="--", lw=0.9,
               label=rf"$z = {perturbation.LEVEL:g}$: stands out above")
    ax.axhline(0, color="0.4", lw=0.6)
    ax.set_yscale("symlog", linthresh=1.0, linscale=0.5)
    ax.yaxis.set_major_formatter(mticker.FuncFormatter(
        lambda v, _: f"{v:g}".replace("-", "\N{MINUS SIGN}")))
    ax.set(ylabel=r"excess over noise alone, $z$ (standard errors)",
           title="(d) excess over the noise alone")


def _mark_thresholds(axes, found):
    """The survival thresholds bracketed by the study (dotted, with the bracket as a band);
    a reflection standing out at every noise tested has a lower bound only (legend)."""
    for r in found.itertuples():
        if not np.isfinite(r.sigma_max):
            continue
        if r.sigma_err > 0:
            for ax in axes:
                ax.axvline(r.sigma_max, color=_colour(r.dn), ls=":", lw=1.2)
                ax.axvspan(r.sigma_max - r.sigma_err, r.sigma_max + r.sigma_err,
                           color=_colour(r.dn), alpha=0.1, lw=0)
        axes[1].plot([], [], color=_colour(r.dn), ls=":", lw=1.2,
                     label=rf"$\Delta n = {r.dn:+.1f}$ " + _survival(r, r"$\sigma$"))


def plot(data, axes=None):
    """The figure; ``axes``, if given, is a 2 x 2 array (top: exponents, space-time diagram;
    bottom: reflection, its excess) of a figure with a constrained layout (the legend goes
    below, outside)."""
    fig, axes = subplots(axes, 2, 2, width=TEXT, aspect=0.8)
    (profile_ax, map_ax), (refl_ax, excess_ax) = axes
    _draw_profiles(profile_ax, data)
    space_time(data["run"], ax=map_ax)
    map_ax.axvline(data["at"] - 0.5, color="k", ls="--", lw=0.8)
    map_ax.set_title(rf"(b) $\Delta n = {data['dn_ex']:+.1f}$, "
                     rf"$\sigma/|\Delta n| = {data['sigma_ex']:g}$; dashed: interface")
    _draw_reflection(refl_ax, data)
    _draw_excess(excess_ax, data)
    _mark_thresholds((refl_ax, excess_ax), data["thresholds"])
    for ax in (refl_ax, excess_ax):
        ax.set_xscale("symlog", linthresh=LINEAR_NOISE, linscale=0.5)
        ax.set_xlim(-LEFT_OF_ZERO, BEYOND_LARGEST * data["sigma_top"])
        ax.set_xlabel(f"noise {NOISE}")
    handles, labels = refl_ax.get_legend_handles_labels()
    more, more_labels = excess_ax.get_legend_handles_labels()
    fig.legend(handles + more, labels + more_labels, loc="outside lower center", ncol=2)
    return fig


def key(data) -> str:
    parts = [f"Δn = {r.dn:+.1f} {_survival(r)}" for r in data["thresholds"].itertuples()]
    return "the reflection stands out over noise alone: " + "; ".join(parts)
