"""Integrator choice as values (sim.Adaptive, sim.FixedStep, sim.Auto): each checks itself, and
the shorthand of a scheme's name with keywords means the same value."""

import numpy as np
import pytest

import sim


@pytest.fixture(scope="module")
def scene():
    chain = sim.Chain.uniform(30, 2.5)
    return chain, sim.striker(chain, 1.0)


@pytest.mark.parametrize("value, shorthand", [
    (sim.FixedStep("blanes_moan", dt=0.02, contact_substeps=4),
     {"method": "blanes_moan", "dt": 0.02, "contact_substeps": 4}),
    (sim.Adaptive("DOP853", rtol=1e-8), {"method": "DOP853", "rtol": 1e-8}),
])
def test_a_value_and_its_shorthand_run_alike(scene, value, shorthand):
    chain, state = scene
    by_value = sim.simulate(chain, state, 20.0, method=value, keep="none")
    by_name = sim.simulate(chain, state, 20.0, keep="none", **shorthand)
    np.testing.assert_allclose(by_value.final_state.v, by_name.final_state.v, rtol=1e-12,
                               atol=1e-14)
    assert (by_value.method, by_value.dt, by_value.rtol) == (by_name.method, by_name.dt,
                                                             by_name.rtol)
    # a head-on collision chain conserves momentum whichever way it is asked for
    assert chain.masses @ by_value.final_state.v == pytest.approx(1.0, rel=1e-10)


def test_auto_as_a_value_meets_its_energy_tolerance(scene):
    chain, state = scene
    run = sim.simulate(chain, state, 20.0, method=sim.Auto(energy_tol=1e-7), keep="none")
    assert abs(run.energy_error_max) <= 1e-7 and "energy_tol 1e-07" in run.stats.picked


@pytest.mark.parametrize("make, message", [
    (lambda: sim.FixedStep("rk4", dt=0.1), "scheme must be one of"),
    (lambda: sim.FixedStep("verlet", dt=-1.0), "dt"),
    (lambda: sim.FixedStep("verlet", dt=0.1, contact_substeps=0), "contact_substeps must be"),
    (lambda: sim.FixedStep("verlet", dt=0.1, window="yes"), "window must be"),
    (lambda: sim.FixedStep("verlet", dt=0.1, pace=1), "pace must be True or False"),
    (lambda: sim.Adaptive("verlet"), "adaptive"),
    (lambda: sim.Adaptive("DOP853", rtol=2.0), "rtol must be < 1"),
    (lambda: sim.Adaptive("DOP853", rtol=1e-9, atol=0.0), "atol"),
    (lambda: sim.Auto(energy_tol=-1.0), "energy_tol"),
])
def test_a_value_refuses_what_it_cannot_run_when_made(make, message):
    with pytest.raises(ValueError, match=message):
        make()


def test_a_method_that_is_neither_a_name_nor_a_value_is_refused(scene):
    chain, state = scene
    with pytest.raises(ValueError, match=r"or a sim\.Adaptive, sim\.FixedStep or sim\.Auto"):
        sim.simulate(chain, state, 1.0, method=42)
