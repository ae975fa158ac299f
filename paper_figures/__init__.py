"""Every figure of the study programme and the comparison charts, one small module each.

A figure module has ``NAME`` (the PNG's stem), ``CAPTION`` (two lines: what it shows, and how
to read it) and three functions, so that what is measured and what is drawn stay apart:

- ``compute(ctx) -> data``: everything the figure shows, read from the study tables of
  :class:`paper_figures.context.FigureContext` or from the studies' functions (a figure never
  runs a simulation itself);
- ``plot(data, axes=None) -> Figure``: the drawing, on new axes or on the ``axes`` given;
- ``key(data) -> str``: the key number it yields (one short line for the index).

A figure may add ``animate(data, path)``, an animation beside its PNG. ``qp figures``
(:mod:`paper_figures.build`) runs them all and writes ``index.html`` beside the PNGs; ``qp
figures --only NAME`` runs one. The charts of ``qp bench`` and ``qp stability`` are drawn here
too (:func:`paper_figures.work_precision.plot_scene`, :func:`paper_figures.stability_map.plot_map`):
the studies compute, these modules draw.
"""

#: The figure modules in the order of the index (docs/model.md §7 order, then the comparisons).
FIGURES = (
    "force_law",
    "monodisperse_emergence",
    "monodisperse_shape",
    "monodisperse_scaling",
    "mass_references",
    "interface_up",
    "interface_down",
    "interface_map",
    "impurity_examples",
    "impurity_ratio",
    "perturbation",
    "combined_map",
    "disorder_decay",
    "disorder_law",
    "dimer_motion",
    "dimer_gamma",
    "work_precision",
    "stability_map",
    "genealogy",
    "interface_animation",
)
