"""Studies: set-ups that run the engine many times and report tidy tables and figures.

- :mod:`studies.work_precision`: speed against accuracy of every integrator on three standard
  scenes (``python -m studies.work_precision``).
"""
