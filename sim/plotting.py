"""A run's velocity space-time map (:meth:`sim.Run.plot`), and the one look of every velocity map.

The engine's only drawing: what it draws is the run's own data (velocities on the dense output,
the chain's units), so it needs nothing of the analysis. matplotlib is imported inside the
functions, never at import time: ``import sim`` stays free of it, and runs work without a
display. :mod:`quasiparticle.plots` and the figures draw their maps with the same colours and
the same scale (:data:`VELOCITY_COLOURS`, :func:`velocity_norm`).
"""

from __future__ import annotations

import numpy as np

from sim import _display
from sim.units import time_axis

#: The one colour scale of every velocity map: ``v / unit`` from -1 to 1 (beyond is drawn at
#: the ends), logarithmic in size down to the threshold and linear within it, so that a trail
#: a thousand times weaker than the pulse still shows, in the same colours on every diagram.
VELOCITY_LIMIT = 1.0
VELOCITY_THRESHOLD = 1e-3
VELOCITY_COLOURS = "RdBu_r"   # diverging, and distinct under colour-vision deficiencies


def velocity_norm(unit=1.0):
    """The colour normalisation of every velocity map: symmetric and logarithmic in size,
    linear within ``VELOCITY_THRESHOLD * unit``, at the ends at ``±VELOCITY_LIMIT * unit``.

    Parameters
    ----------
    unit : float
        The velocity drawn at the ends of the colour scale, in the unit of the velocities
        drawn (1.0 for velocities already divided by the striker's speed, as
        :mod:`quasiparticle.plots` draws them; the largest initial speed for
        :meth:`sim.Run.plot`, which draws them in the run's units).

    Returns
    -------
    matplotlib.colors.SymLogNorm
    """
    import matplotlib.colors as mcolors

    return mcolors.SymLogNorm(linthresh=VELOCITY_THRESHOLD * unit, linscale=0.5,
                              vmin=-VELOCITY_LIMIT * unit, vmax=VELOCITY_LIMIT * unit, base=10)


#: Where the colour bar of a velocity map has ticks, in units of its scale: the ends, the
#: decades and zero.
VELOCITY_TICKS = (-1.0, -1e-1, -1e-2, -1e-3, 0.0, 1e-3, 1e-2, 1e-1, 1.0)


def velocity_map(ax, times, v, scale, axis, *, colorbar=True, label=None, tick_labels=None):
    """Bead index against time, coloured by the velocity on the one scale of every velocity map.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Where to draw.
    times : ndarray, shape (K,)
        The times the velocities were sampled at, in the chain's time units.
    v : ndarray, shape (K, N)
        The velocities of the N beads at those times, drawn as they are.
    scale : float
        The velocity at the ends of the colour scale (:func:`velocity_norm`), in the units of
        ``v``.
    axis : sim.TimeAxis
        How times are drawn (:func:`sim.time_axis`).
    colorbar : bool
        Draw the colour bar (:func:`velocity_colorbar`) with ``label`` and ``tick_labels``.

    Returns
    -------
    matplotlib.collections.QuadMesh
        The image.
    """
    v = np.asarray(v)
    image = ax.pcolormesh(np.arange(v.shape[1]), axis(times), v, shading="nearest",
                          cmap=VELOCITY_COLOURS, norm=velocity_norm(scale), rasterized=True)
    ax.set(xlabel="bead index", ylabel=axis.label)
    ax.grid(False)
    if colorbar:
        velocity_colorbar(image, ax, scale, label, tick_labels)
    return image


def velocity_colorbar(image, ax, scale=1.0, label=None, tick_labels=None):
    """The colour bar of a velocity map ``image`` beside ``ax``: ticks at
    :data:`VELOCITY_TICKS` times ``scale``, labelled by ``tick_labels`` (9 strings; default
    the ends, the threshold and zero as numbers), the bar labelled ``label``. Returns it."""
    bar = ax.figure.colorbar(image, ax=ax, pad=0.01, extend="both")
    if label is not None:
        bar.set_label(label)
    ticks = scale * np.array(VELOCITY_TICKS)
    if tick_labels is None:
        tick_labels = [f"{x:.3g}".replace("-", "\N{MINUS SIGN}") if i in (0, 3, 4, 5, 8) else ""
                       for i, x in enumerate(ticks)]
    bar.set_ticks(ticks, labels=tick_labels)
    return bar


def plot_run(run, ax=None, n_times=400):
    """Bead index against time, coloured by the velocity in the run's units, with a colour bar.

    The colours are those of every velocity map of the toolkit (:func:`velocity_norm`) with
    ``v0``, the largest initial speed, at the ends: logarithmic in size down to
    ``1e-3 v0`` and linear within it, so that weak trails and rebounds show beside the pulse.

    Parameters
    ----------
    run : sim.Run
        A run that kept its dense output (``keep="dense"``, the default), fresh or loaded
        (:func:`sim.load_run`).
    ax : matplotlib.axes.Axes, optional
        Where to draw; default the current Axes (``plt.gca()``).
    n_times : int
        Number of times sampled evenly from 0 to ``run.t_end``.

    Returns
    -------
    matplotlib.axes.Axes
        The Axes drawn on: beads 0 … N-1 along x, time along y (in seconds with an SI prefix
        for a chain in SI units, :func:`sim.time_axis`; the chain's own time units otherwise),
        the velocity image (``n_times`` × N samples) and its colour bar beside it.

    Raises
    ------
    ValueError
        For a run without dense output, or ``n_times`` below 2.
    """
    import matplotlib.pyplot as plt

    if isinstance(n_times, bool) or not isinstance(n_times, int | np.integer) or n_times < 2:
        raise ValueError(f"n_times must be an integer >= 2; got {n_times!r}")
    ax = ax if ax is not None else plt.gca()
    t = np.linspace(0.0, run.t_end, n_times)
    v = run.velocities(t).T                     # (n_times, N), the chain's velocity units
    v0 = float(np.max(np.abs(run.initial_state.v))) or float(np.max(np.abs(v))) or 1.0
    unit = _display.si_units(run.chain.units)["velocity"] or f"{run.chain.units} units"
    velocity_map(ax, t, v, v0, time_axis(run.chain.units, run.t_end),
                 label=f"velocity ({unit}); log scale, linear within "
                       f"±{VELOCITY_THRESHOLD * v0:.2g}")
    return ax
