"""The house style of every figure: page widths, fonts, one notation, colour-blind-safe colours.

Every figure is one column (:data:`COLUMN`, 3.4 in) or the full text width (:data:`TEXT`,
6.5 in) wide, so that it is printed at its own size and its fonts stay at least
:data:`MIN_FONT` points. Importing this module sets matplotlib's parameters (:data:`RC`) for
the session: the figures of :mod:`paper_figures` are drawn in it, whoever calls them.

Symbols are written in mathtext, from one table (:data:`SYMBOLS`), so that a quantity has the
same name on every figure; the velocity map of the space-time diagrams is
:func:`quasiparticle.plots.velocity_map`, one colour scale for all of them.
"""

from __future__ import annotations

import math

import matplotlib

#: Figure widths (inches): one column of a two-column page, and the full text width.
COLUMN = 3.4
TEXT = 6.5
WIDTHS = (COLUMN, TEXT)
#: The smallest font (points) of any text on a figure, at its printed size.
MIN_FONT = 7.0
#: Resolution of the PNGs (dots per inch); the PDFs are vector graphics.
DPI = 300

#: Categorical colours that stay distinct under the common colour-vision deficiencies (the
#: Okabe-Ito set: blue, orange, bluish green, vermilion, reddish purple, sky blue, yellow, black).
PALETTE = ("#0072B2", "#E69F00", "#009E73", "#D55E00", "#CC79A7", "#56B4E9", "#F0E442",
           "#000000")
#: Markers to pair with :data:`PALETTE` where a second cue is needed.
MARKERS = ("o", "s", "^", "D", "v", "P", "X", "*")

#: The notation of every figure (mathtext): the step of the exponent at an interface, at an
#: impurity and between the two species of a dimer; the decay rate of a disordered chain, its
#: spread, its mean exponent; and the quantities drawn most often.
SYMBOLS = {
    "interface_step": r"$\Delta n$",
    "impurity_step": r"$\delta n$",
    "dimer_step": r"$dn$",
    "decay_rate": r"$\gamma$",
    "disorder": r"$\varepsilon$",
    "mean_exponent": r"$\bar{n}$",
    "exponent": r"$n$",
    "time": r"$t$",
    "bead": r"bead $i$",
    "velocity": r"$v/v_0$",
    "overlap": r"$\delta$",
    "prefactor": r"$a$",
    "mass": r"$m$",
}

#: The integration methods as people write them (the engine's names are code names).
METHOD_NAMES = {"RK45": "RK45", "DOP853": "DOP853", "LSODA": "LSODA", "Radau": "Radau",
                "BDF": "BDF", "VODE": "VODE (BDF)", "verlet": "velocity Verlet",
                "pefrl": "PEFRL", "blanes_moan": "Blanes–Moan"}

#: matplotlib's parameters for the figures (set on import).
RC = {
    "font.size": 8.0,
    "axes.titlesize": 8.0,
    "axes.labelsize": 8.0,
    "xtick.labelsize": MIN_FONT,
    "ytick.labelsize": MIN_FONT,
    "legend.fontsize": MIN_FONT,
    "legend.title_fontsize": MIN_FONT,
    "figure.titlesize": 9.0,
    "mathtext.fontset": "dejavusans",
    "lines.linewidth": 1.1,
    "lines.markersize": 4.0,
    "axes.linewidth": 0.6,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "grid.linewidth": 0.5,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "axes.prop_cycle": matplotlib.cycler(color=PALETTE),
    "xtick.major.width": 0.6,
    "ytick.major.width": 0.6,
    "legend.frameon": False,
    "figure.constrained_layout.use": True,
    "figure.dpi": 100,
    "savefig.dpi": DPI,
    "pdf.fonttype": 42,   # TrueType in the PDFs, so that their text stays text
}

matplotlib.rcParams.update(RC)


def figure_size(width: float = TEXT, aspect: float = 0.62) -> tuple[float, float]:
    """``(width, height)`` in inches for a figure ``width`` wide (:data:`COLUMN` or
    :data:`TEXT`) whose height is ``aspect`` times its width."""
    if width not in WIDTHS:
        raise ValueError(f"width must be COLUMN ({COLUMN} in) or TEXT ({TEXT} in); got {width!r}")
    if not 0.1 <= aspect <= 1.4:
        raise ValueError(f"aspect must be a height/width ratio in [0.1, 1.4]; got {aspect!r}")
    return width, width * aspect


def power_of_ten(value: float) -> str:
    """``value`` (a power of ten, such as a tolerance) in mathtext: ``$10^{-10}$``."""
    return rf"$10^{{{math.log10(value):.0f}}}$"


def colour(k: int) -> str:
    """The ``k``-th categorical colour of :data:`PALETTE` (cycling)."""
    return PALETTE[k % len(PALETTE)]
