"""Figures of a run. matplotlib is imported lazily, so analysis code runs without a display."""

from __future__ import annotations

import numpy as np

import sim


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


def velocity_map(ax, times, v, unit, time_axis, *, colorbar=True):
    """Bead index against time coloured by ``v / unit`` on a symmetric log scale, from
    velocities sampled at ``times`` (K,, the chain's time unit): ``v`` has shape (K, N), and
    ``time_axis`` (:func:`sim.time_axis`) says how times are drawn.

    The image of :func:`space_time`, for velocities kept without a dense run (snapshots).
    Returns the image.
    """
    import matplotlib.colors as mcolors

    v = np.asarray(v)
    image = ax.pcolormesh(np.arange(v.shape[1]), time_axis(times), v / unit,
                          shading="nearest", cmap="RdBu_r", rasterized=True,
                          norm=mcolors.SymLogNorm(linthresh=1e-2, vmin=-1, vmax=1))
    ax.set(xlabel="bead index", ylabel=time_axis.label)
    ax.grid(False)
    if colorbar:
        ax.figure.colorbar(image, ax=ax, label="velocity / striker speed", pad=0.01)
    return image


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
EVENT_MARKERS = {"gap_open": ("v", "tab:orange"), "gap_close": ("^", "tab:green"),
                 "cluster_birth": ("o", "tab:purple"), "cluster_merge": ("s", "tab:brown"),
                 "cluster_split": ("D", "tab:pink"), "cluster_death": ("x", "tab:purple")}


def plot_timeline(run, timeline, ax=None, kinds=("gap_open", "gap_close", "cluster_birth",
                                                 "cluster_merge", "cluster_split")):
    """Space-time diagram of ``run`` with the events of ``timeline`` overlaid; returns the Axes.

    Gap events sit between their two beads; cluster events at the cluster's first bead.
    """
    import matplotlib.pyplot as plt

    ax = ax or plt.gca()
    space_time(run, ax=ax)
    axis = run_time_axis(run)
    for kind in kinds:
        rows = timeline[timeline["kind"] == kind]
        if rows.empty:
            continue
        marker, colour = EVENT_MARKERS.get(kind, ("o", "k"))
        x = rows["bead"].to_numpy(dtype=float) + (0.5 if kind.startswith("gap") else 0.0)
        ax.scatter(x, axis(rows["t"].to_numpy()), marker=marker, s=14, color=colour,
                   label=kind.replace("_", " "), zorder=3, linewidths=0.8)
    ax.legend(loc="lower right", fontsize=8, frameon=True)
    return ax
