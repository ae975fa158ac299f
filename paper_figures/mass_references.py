"""Mass-based reference scenes (docs/model.md §7.9): mass interfaces, a granular container and
colliding solitary waves."""

from __future__ import annotations

import numpy as np
import scipy.signal

import sim
from paper_figures.context import subplots
from quasiparticle.plots import run_time_axis, velocity_map
from studies.interface import incoming_and_reflected, snapshot_pulses
from studies.mass import colliding_run, container_run, mass_interface_run

NAME = "mass_references"
CAPTION = ("Hertz chains (n = 2.5, SI, 0.11 m/s strikers): mass interfaces m₂/m₁ = 8 and 1/8, "
           "light beads inside heavy ones (a granular container), colliding solitary waves.\n"
           "Dashed: mass interfaces; titles: the reflected share of the pulse energy; colour: "
           "v/v₀ (v₀ the striker speed) on the common velocity scale.")
MASS_RATIO = 8.0
#: Snapshots searched for the incoming and the reflected pulse.
SNAPSHOTS = 400
#: Sampled times of each space-time diagram.
DIAGRAM_TIMES = 400


def _reflected_fraction(run, at, t_at):
    """Reflected over incoming pulse energy, picked as :func:`studies.interface.run_point`
    picks them (:func:`studies.interface.incoming_and_reflected`) on the dense run."""
    times = np.linspace(0.0, run.t_end, SNAPSHOTS + 1)[1:]
    u, v = run.displacements(times), run.velocities(times)
    pulses = {t: snapshot_pulses(run.chain, sim.State(u[:, k], v[:, k]))
              for k, t in enumerate(times)}
    (_, incoming), (_, reflected) = incoming_and_reflected(pulses, at, t_at)
    return 0.0 if reflected is None else reflected["energy"] / incoming["energy"]


def _trains(run, bead):
    """Times (s) and velocities of the pulse trains passing ``bead``: the maxima of its
    velocity that stand out by 1% of the striker speed."""
    t = np.linspace(0.0, run.t_end, 4000)
    v = run.velocities(t)[bead]
    k, _ = scipy.signal.find_peaks(v, prominence=0.01 * sim.DISSERTATION_SI.striker_velocity)
    return t[k], v[k]


def _ratio(ratio):
    """A mass ratio as text: 8 or 1/8."""
    return f"{ratio:g}" if ratio >= 1 else f"1/{1 / ratio:g}"


def compute(ctx) -> dict:
    """The four dense runs (n = 2.5, SI; shorter chains when quick), the reflected energy
    fractions of the two mass interfaces and the pulse trains heavy -> light transmits."""
    n_beads, at = (100, 30) if ctx.quick else (150, 50)
    interfaces = []
    for ratio, label in ((MASS_RATIO, "light → heavy"), (1.0 / MASS_RATIO, "heavy → light")):
        run, t_at = mass_interface_run(ratio, at=at, n_beads=n_beads)
        interfaces.append({"label": label, "ratio": ratio, "run": run,
                           "fraction": _reflected_fraction(run, at, t_at),
                           "trains": _trains(run, at + 1)[0] if ratio < 1 else None})
    t_trains = interfaces[1]["trains"]
    # a granular container: light beads between heavy walls of beads
    inside = (at, at + (n_beads - at) // 2)
    return {"n_beads": n_beads, "at": at, "interfaces": interfaces, "inside": inside,
            "delay": t_trains[1] - t_trains[0] if t_trains.size > 1 else np.nan,
            "container": container_run(inside=inside, mass_ratio=1.0 / MASS_RATIO,
                                       n_beads=n_beads),
            "colliding": colliding_run(n_beads=n_beads)}


def _velocity_diagram(run, ax, colorbar):
    """The space-time diagram of ``run`` on ``ax`` on the one velocity scale, in units of the
    striker speed, with its colour bar beside ``ax`` if ``colorbar``."""
    times = np.linspace(0.0, run.t_end, DIAGRAM_TIMES)
    velocity_map(ax, times, run.velocities(times).T, sim.DISSERTATION_SI.striker_velocity,
                 run_time_axis(run), colorbar=colorbar)


def plot(data, axes=None):
    """The four space-time maps; ``axes``, if given, a 2 x 2 array of them (one colour bar per
    row, beside the right-hand map)."""
    n_beads, at, inside = data["n_beads"], data["at"], data["inside"]
    # the right-hand maps carry the colour bars: wider, so that all four maps are as wide
    fig, axes = subplots(axes, 2, 2, aspect=0.85, gridspec_kw={"width_ratios": (1, 1.14)})
    for ax, found in zip(axes[0], data["interfaces"], strict=True):
        run, ratio = found["run"], found["ratio"]
        _velocity_diagram(run, ax, colorbar=ax is axes[0, 1])
        ax.axvline(at + 0.5, color="k", ls="--", lw=0.8)
        ax.set_title(f"{found['label']}, $m_2/m_1 = {_ratio(ratio)}$: "
                     f"{found['fraction']:.1%} reflected")
        if ratio < 1 and found["trains"].size > 1:
            second = run_time_axis(run)(found["trains"][1])   # where the map draws it
            ax.annotate("delayed second train", xy=(at + 3, second),
                        xytext=(at + 0.2 * (n_beads - at), second * 1.15),
                        arrowprops={"arrowstyle": "->", "color": "k", "lw": 0.8},
                        bbox={"boxstyle": "round", "fc": "white", "ec": "0.6", "lw": 0.6})

    # a granular container: light beads between heavy walls of beads
    container = axes[1, 0]
    _velocity_diagram(data["container"], container, colorbar=False)
    for edge in inside:
        container.axvline(edge - 0.5, color="k", ls="--", lw=0.8)
    container.set_title(f"container: beads {inside[0]}-{inside[1] - 1} are "
                        f"{MASS_RATIO:g} times lighter")

    # two solitary waves meet in the middle
    _velocity_diagram(data["colliding"], axes[1, 1], colorbar=True)
    axes[1, 1].set_title("colliding solitary waves")
    return fig


def key(data) -> str:
    return ("reflected energy fraction at a mass interface (ratio 8, n = 2.5): "
            + ", ".join(f"{f['label']} {f['fraction']:.3f}" for f in data["interfaces"])
            + f"; heavy → light second train {data['delay'] * 1e3:.2f} ms after the first")
