"""Studies: set-ups that run the engine many times and report tidy tables (drawn by
:mod:`paper_figures`).

- :mod:`studies.sweep`: sweeps of a study's points through any executor (a process pool, or a
  Dask cluster), cached point by point and resumable;
- :mod:`studies.search`: a 1-D question (a minimum, a maximum, a threshold) scanned
  coarsely and refined where its answer lies, every point a row of the sweep;
- :mod:`studies.claims`: the dissertation's claims, and the table in which each study
  answers its own (``qp claims`` gathers them);
- :mod:`studies.work_precision`: speed against accuracy of every integrator on three standard
  scenes (``qp bench``);
- :mod:`studies.stability`: where every method fails, as a map;
- :mod:`studies.convergence`: the observed orders of the fixed-step schemes;
- :mod:`studies.kernel_floor`: the compiled step against its floor.
"""
