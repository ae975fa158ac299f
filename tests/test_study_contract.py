"""The study contract: every study of the programme declares one, and the run it supplies
sweeps a grid or searches where a study's answer lies."""

import importlib
import inspect

import numpy as np
from _sweep_points import DIPS, dips

from studies.programme import STUDIES
from studies.search import Extrema, Scan, coarse_points, local_extrema
from studies.study import Study


def test_every_study_of_the_programme_declares_its_contract_and_runs_by_it():
    for name, path in STUDIES.items():
        module = importlib.import_module(path)
        study = module.STUDY
        assert isinstance(study, Study) and study.name == name
        assert study.convention == module.CONVENTION and study.columns == module.COLUMNS
        assert module.run == study.run, f"{path}.run is not its contract's"
        # the row's parameters are the grid's: every point of the quick grid is a call
        signature = inspect.signature(study.run_point)
        for point in study.default_grid(quick=True):
            signature.bind(**point)


def _scans(quick=False):
    return [Scan(fixed={}, axis="x", coarse=np.round(np.arange(0.0, 1.0001, 0.05), 3),
                 goal=Extrema("minimum", 0.002))]


def _coarse(quick=False):
    return coarse_points(_scans(quick))


def _toy(**options):
    """A study of narrow dips (:func:`_sweep_points.dips`), searched for its minima."""
    return Study("dips", dips, ("x", "y", "y_err", "above"), "none", _coarse, str, str,
                 scans=_scans, **options)


def test_the_run_sweeps_a_given_grid_and_otherwise_searches_the_study_scans():
    study = _toy()
    given = study.run([{"x": 0.1}, {"x": 0.7}], workers=1)
    assert list(given["x"]) == [0.1, 0.7] and "stage" not in given
    searched = study.run(workers=1)
    found = local_extrema(searched["x"], searched["y"], searched["y_err"])
    assert len(found) == len(DIPS)   # minima narrower than the coarse grid, all found
    assert len(searched) > len(study.default_grid()) and set(searched["stage"]) == {
        "coarse", "refined"}
    # a quick search stops after its rounds, with fewer points than the full one
    quick = _toy(quick_rounds=1).run(quick=True, workers=1)
    assert len(study.default_grid()) < len(quick) < len(searched)
