"""Figures of a run. matplotlib is imported lazily, so analysis code runs without a display."""

from __future__ import annotations

import numpy as np

import sim
from sim import plotting as sim_plotting

# the one look of every velocity map, the engine's own (sim.Run.plot draws with it too)
from sim.plotting import VELOCITY_COLOURS as VELOCITY_COLOURS
from sim.plotting import VELOCITY_LIMIT as VELOCITY_LIMIT
from sim.plotting import VELOCITY_THRESHOLD as VELOCITY_THRESHOLD
from sim.plotting import velocity_norm as velocity_norm


def space_time(run, ax=None, n_times=400, velocity_unit=None):
    """Bead index against time, coloured by velocity (a symmetric log scale shows weak pulses).

    Parameters
    ----------
    run : sim.Run
        A run that kept its dense output.
    ax : matplotlib Axes, optional
    n_times : int
        Number of sampled times.
    velocity_unit : float, optional
        Velocities are divided by it (default: the largest initial speed).

    Returns
    -------
    matplotlib Axes
    """
    import matplotlib.pyplot as plt

    ax = ax or plt.gca()
    unit = velocity_unit or float(np.max(np.abs(run.initial_state.v))) or 1.0
    t = np.linspace(0.0, run.t_end, n_times)
    velocity_map(ax, t, run.velocities(t).T, unit, run_time_axis(run))
    return ax


def run_time_axis(run) -> sim.TimeAxis:
    """The time axis of ``run``'s diagrams: its chain's unit system, up to ``t_end``."""
    return sim.time_axis(run.chain.units, run.t_end)


#: The colour bar's label of a map of ``v / v0`` (:data:`sim.plotting.VELOCITY_THRESHOLD`).
VELOCITY_LABEL = r"$v/v_0$ (log scale, linear within $\pm 10^{-3}$)"


#: The tick labels of that colour bar (:data:`sim.plotting.VELOCITY_TICKS`).
VELOCITY_TICK_LABELS = ("$-1$", "", "", r"$-10^{-3}$", "0", r"$10^{-3}$", "", "", "1")


def velocity_map(ax, times, v, unit, time_axis, *, colorbar=True):
    """Bead index against time coloured by ``v / unit`` on the one velocity scale
    (:func:`sim.plotting.velocity_map`), from velocities sampled at ``times``
    (K,, the chain's time unit): ``v`` has shape (K, N), and ``time_axis``
    (:func:`sim.time_axis`) says how times are drawn.

    The image of :func:`space_time`, for velocities kept without a dense run (snapshots).
    Returns the image.
    """
    return sim_plotting.velocity_map(ax, times, np.asarray(v) / unit, 1.0, time_axis,
                                     colorbar=colorbar, label=VELOCITY_LABEL,
                                     tick_labels=VELOCITY_TICK_LABELS)


def velocity_colorbar(image, ax):
    """The colour bar of a velocity map of ``v / v0`` beside ``ax``, its scale stated in its
    label (:func:`sim.plotting.velocity_colorbar`)."""
    return sim_plotting.velocity_colorbar(image, ax, 1.0, VELOCITY_LABEL, VELOCITY_TICK_LABELS)


def plot_demo(run, timeline, at, path):
    """Space-time diagram with events, and velocity snapshots, of an interface run."""
    import matplotlib.pyplot as plt

    fig, (left, right) = plt.subplots(1, 2, figsize=(14, 5.5), constrained_layout=True)
    plot_timeline(run, timeline, ax=left)
    left.axvline(at, color="k", ls="--", lw=1)
    left.set_title(f"velocity and events (interface at bead {at}, dashed)")
    v0 = float(np.max(np.abs(run.initial_state.v)))
    beads = np.arange(run.chain.n_beads)
    axis = run_time_axis(run)
    for frac in (0.25, 0.5, 0.75, 1.0):
        t = frac * run.t_end
        right.plot(beads, run.velocities(t) / v0, lw=1.2,
                   label=f"t = {float(axis(t)):.3f} {axis.unit}".rstrip())
    right.axvline(at, color="k", ls="--", lw=1)
    right.axhline(0, color="0.6", lw=0.8)
    right.set_xlabel("bead index")
    right.set_ylabel("velocity / striker speed")
    right.set_title("snapshots: reflected pulse (left), transmitted train (right)")
    right.legend(frameon=False)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_events(run, timeline, path, title=""):
    """Space-time diagram with the events of ``timeline`` overlaid, written to ``path``."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(9, 6), constrained_layout=True)
    plot_timeline(run, timeline, ax=ax)
    ax.set_title(title)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


#: Marker and colour of each event kind in the plots.
#: (Colours from a set that stays distinct under colour-vision deficiencies, each marker edged
#: in black so that it shows on any colour of the velocity map.)
EVENT_MARKERS = {"gap_open": ("v", "#E69F00"), "gap_close": ("^", "#009E73"),
                 "cluster_birth": ("o", "#CC79A7"), "cluster_merge": ("s", "#56B4E9"),
                 "cluster_split": ("D", "#F0E442"), "cluster_death": ("X", "#000000")}


#: Area (points squared) of an event marker on a space-time diagram: large enough to read
#: over the velocity map at a printed size.
EVENT_MARKER_SIZE = 30


def plot_timeline(run, timeline, ax=None, kinds=("gap_open", "gap_close", "cluster_birth",
                                                 "cluster_merge", "cluster_split"),
                  marker_size=EVENT_MARKER_SIZE):
    """Space-time diagram of ``run`` with the events of ``timeline`` overlaid; returns the Axes.

    Gap events sit between their two beads; cluster events at the cluster's first bead. The
    markers (area ``marker_size``, points squared) are edged in black and drawn above the map.
    """
    import matplotlib.pyplot as plt

    ax = ax or plt.gca()
    space_time(run, ax=ax)
    event_markers(ax, timeline, run_time_axis(run), kinds, marker_size)
    ax.legend(loc="lower right", frameon=True)
    return ax


def plot_event_map(timeline, chain, t_end, ax=None, kinds=("gap_open", "gap_close",
                                                           "cluster_birth", "cluster_merge",
                                                           "cluster_split")):
    """The events of ``timeline`` at their beads against time, without the velocity map
    beneath (:func:`plot_timeline` draws both); returns the Axes.

    Parameters
    ----------
    timeline : pandas.DataFrame
        An event timeline (:attr:`quasiparticle.Analysis.timeline`; ``t`` in the chain's time
        units).
    chain : sim.Chain
        The chain analysed (its length and units).
    t_end : float
        The time the analysis reached (the axis' top; none when 0).
    ax : matplotlib.axes.Axes, optional
        Where to draw; default the current Axes.
    kinds : sequence of str
        The event kinds drawn.
    """
    import matplotlib.pyplot as plt

    ax = ax or plt.gca()
    axis = sim.time_axis(chain.units, t_end)
    if event_markers(ax, timeline, axis, kinds):
        ax.legend(loc="lower right", frameon=True)
    ax.set(xlabel="bead index", ylabel=axis.label, xlim=(-0.5, chain.n_beads - 0.5))
    if t_end > 0:
        ax.set_ylim(0.0, float(axis(t_end)))
    return ax


def event_markers(ax, timeline, time_axis, kinds, marker_size=EVENT_MARKER_SIZE):
    """The events of ``timeline`` of each of ``kinds`` as markers on bead index against time
    (the overlay of :func:`plot_timeline`; ``time_axis`` from :func:`sim.time_axis`).

    Returns the scatter of each kind drawn (kinds without events draw nothing).
    """
    drawn = []
    for kind in kinds:
        rows = timeline[timeline["kind"] == kind]
        if rows.empty:
            continue
        marker, colour = EVENT_MARKERS.get(kind, ("o", "k"))
        x = rows["bead"].to_numpy(dtype=float) + (0.5 if kind.startswith("gap") else 0.0)
        drawn.append(ax.scatter(x, time_axis(rows["t"].to_numpy()), marker=marker, s=marker_size,
                                color=colour, edgecolors="k", label=kind.replace("_", " "),
                                zorder=5, linewidths=0.6))
    return drawn
