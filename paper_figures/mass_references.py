"""Mass-based reference scenes (docs/model.md §7.9): mass interfaces, a granular container, collisions."""

from __future__ import annotations

import numpy as np
import scipy.signal

import sim
from quasiparticle.plots import run_time_axis, space_time
from studies.interface import incoming_and_reflected, snapshot_pulses

NAME = "mass_references"
CAPTION = """Hertz chains (n = 2.5, SI, 0.11 m/s strikers): mass interfaces of ratio 8 and 1/8 (dashed),
light beads inside heavy ones (a granular container), colliding solitary waves; colour = v / striker speed."""
EXPONENT = 2.5
MASS_RATIO = 8.0
#: Snapshots searched for the incoming and the reflected pulse.
SNAPSHOTS = 400
#: Run lengths in units of the time the pulse takes to reach the interface: light -> heavy
#: until the reflected pulse is back near the struck end, heavy -> light until the delayed
#: second train has left the interface.
DURATION = {MASS_RATIO: 2.2, 1.0 / MASS_RATIO: 3.2}


def _reach(chain, state, bead):
    """Time at which the pulse reaches ``bead`` (a run that keeps nothing)."""
    return sim.simulate(chain, state, method="DOP853", rtol=1e-9, keep="none",
                        stop=sim.PulseReaches(bead)).t_end


def _dense(chain, state, t_end):
    """A run to ``t_end`` that keeps its dense output (for the space-time diagram)."""
    return sim.simulate(chain, state, t_end, method="DOP853", rtol=1e-9)


def _reflected_fraction(run, at, t_at):
    """Reflected over incoming pulse energy, picked as :func:`studies.interface.run_point`
    picks them (:func:`studies.interface.incoming_and_reflected`) on the dense run."""
    times = np.linspace(0.0, run.t_end, SNAPSHOTS + 1)[1:]
    u, v = run.displacements(times), run.velocities(times)
    pulses = {t: snapshot_pulses(run.chain, sim.State(u[:, k], v[:, k])) for k, t in enumerate(times)}
    (_, incoming), (_, reflected) = incoming_and_reflected(pulses, at, t_at)
    return 0.0 if reflected is None else reflected["energy"] / incoming["energy"]


def _interface(ratio, at, n_beads):
    conv = sim.DISSERTATION_SI
    chain, state = conv.scene("mass_interface", exponent=EXPONENT, mass_ratio=ratio, at=at,
                              n_beads=n_beads)
    t_at = _reach(chain, state, at)
    run = _dense(chain, state, DURATION[ratio] * t_at)
    return run, _reflected_fraction(run, at, t_at)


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


def draw(ctx) -> str:
    conv = sim.DISSERTATION_SI
    n_beads, at = (100, 30) if ctx.quick else (150, 50)
    fig, axes = ctx.figure(2, 2, figsize=(11, 8.4))
    fractions = {}
    for ax, ratio, label in ((axes[0, 0], MASS_RATIO, "light → heavy"),
                             (axes[0, 1], 1.0 / MASS_RATIO, "heavy → light")):
        run, fractions[label] = _interface(ratio, at, n_beads)
        space_time(run, ax=ax)
        ax.axvline(at + 0.5, color="k", ls="--", lw=1)
        ax.set_title(f"{label}: m2/m1 = {_ratio(ratio)}, reflected energy "
                     f"{fractions[label]:.1%}")
        if ratio < 1:
            t_trains, _ = _trains(run, at + 1)
            delay = t_trains[1] - t_trains[0] if t_trains.size > 1 else np.nan
            if t_trains.size > 1:
                second = run_time_axis(run)(t_trains[1])   # where the map draws it
                ax.annotate("delayed second train", xy=(at + 3, second),
                            xytext=(at + 0.25 * (n_beads - at), second * 1.12),
                            arrowprops={"arrowstyle": "->", "color": "k"}, fontsize=9,
                            bbox={"boxstyle": "round", "fc": "white", "ec": "0.6"})

    # a granular container: light beads between heavy walls of beads
    inside = (at, at + (n_beads - at) // 2)
    chain, state = conv.scene("container", n_beads=n_beads, exponent=EXPONENT, inside=inside,
                              mass_ratio=1.0 / MASS_RATIO)
    run = _dense(chain, state, 3.0 * _reach(chain, state, inside[0]))
    space_time(run, ax=axes[1, 0])
    for edge in inside:
        axes[1, 0].axvline(edge - 0.5, color="k", ls="--", lw=1)
    axes[1, 0].set_title(f"container: beads {inside[0]}-{inside[1] - 1} are "
                         f"{MASS_RATIO:g}x lighter")

    # two solitary waves meet in the middle
    chain = conv.chain("uniform", exponent=EXPONENT, n_beads=n_beads)
    t_half = _reach(chain, conv.striker(chain), n_beads // 2)
    run = _dense(chain, sim.two_strikers(chain, conv.striker_velocity), 1.9 * t_half)
    space_time(run, ax=axes[1, 1])
    axes[1, 1].set_title("colliding solitary waves (strikers at both ends)")
    for ax in axes.flat:
        ax.grid(False)
    ctx.save(fig, NAME)
    return ("reflected energy fraction at a mass interface (ratio 8, n = 2.5): "
            + ", ".join(f"{k} {f:.3f}" for k, f in fractions.items())
            + f"; heavy → light second train {delay * 1e3:.2f} ms after the first")

