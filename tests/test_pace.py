"""Paced fixed steps: each medium stepped at its own time scale, as accurately as a fixed step.

In the dissertation's SI convention (one Hertz prefactor for every exponent) a chain of
exponent 2.5 is about ten times faster per bead than one of 3.0, and 2.2 a thousand times
faster than 4.0.
"""

import warnings

import numpy as np
import pytest

import sim

CONV = sim.DISSERTATION_SI


def reference(chain, state, t_end):
    probe = sim.Probe(times=[t_end])
    sim.simulate(chain, state, t_end, method="DOP853", rtol=1e-12, keep="none", observers=[probe])
    return probe.snapshots[t_end].v


def final_velocities(chain, state, t_end, **options):
    probe = sim.Probe(times=[t_end])
    run = sim.simulate(chain, state, t_end, method="blanes_moan", keep="none",
                       observers=[probe], **options)
    return run, probe.snapshots[t_end].v


def test_a_uniform_chain_keeps_its_step():
    # every contact has the first collision's period: the paced run is the fixed-step run
    chain, state = CONV.scene("uniform", exponent=2.5, n_beads=60)
    t_end, dt = 8e-4, 1e-6
    fixed_run, fixed = final_velocities(chain, state, t_end, dt=dt)
    paced_run, paced = final_velocities(chain, state, t_end, dt=dt, pace=True)
    np.testing.assert_allclose(paced, fixed, rtol=0, atol=1e-12 * 0.11)
    assert paced_run.stats.n_steps == pytest.approx(fixed_run.stats.n_steps, rel=1e-3)


def test_a_fast_medium_into_a_slow_one_takes_fewer_steps_at_the_same_accuracy():
    # struck in 2.5, the pulse crosses into 3.0, where a contact's period is 5.3 times longer
    chain, state = CONV.scene("interface", n1=2.5, n2=3.0, at=20, n_beads=60)
    t_end, dt = 2.5e-3, 1.75e-5 / 40
    v_ref = reference(chain, state, t_end)
    fixed_run, fixed = final_velocities(chain, state, t_end, dt=dt)
    paced_run, paced = final_velocities(chain, state, t_end, dt=dt, pace=True)
    assert paced_run.stats.n_steps < 0.5 * fixed_run.stats.n_steps
    fixed_error = np.abs(fixed - v_ref).max() / 0.11
    paced_error = np.abs(paced - v_ref).max() / 0.11
    assert fixed_error < 1e-6 and paced_error < 3 * fixed_error
    assert paced_run.energy_error_max < 1e-6


def test_a_stiff_medium_that_closes_again_shrinks_the_step_in_time():
    # 2.2 -> 4.0: the step grows a thousandfold in the soft medium; the struck end's beads
    # that touch again later must not be taken at that step (they carry the stiff contacts)
    chain, state = CONV.scene("interface", n1=2.2, n2=4.0, at=30, n_beads=80)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sim.AccuracyWarning)
        run = sim.simulate(chain, state, 0.5, method="blanes_moan", keep="none", pace=True,
                           dt=sim.guards.contact_periods(chain, state).min() / 20,
                           energy_tol=1e-3)
    # before the fix (the step following the contacts' present stiffness) this blew up
    assert run.status is sim.Status.SUCCESS and run.energy_error_max < 1e-4
    momentum = chain.masses @ run.final_state.v
    assert momentum == pytest.approx(chain.masses[0] * 0.11, rel=1e-9)


@pytest.mark.parametrize("options, match", [
    ({"method": "DOP853", "pace": True}, "fixed-step schemes"),
    ({"method": "auto", "pace": True}, "not dt, contact_substeps or pace"),
    ({"method": "verlet", "dt": 0.01, "pace": "yes"}, "pace must be True or False"),
])
def test_bad_pace_requests_say_what_to_do(options, match):
    chain = sim.Chain.uniform(10, 2.5)
    with pytest.raises(ValueError, match=match):
        sim.simulate(chain, sim.striker(chain, 1.0), 5.0, **options)


def test_pace_needs_exponents_of_two_or_more():
    chain = sim.Chain.uniform(10, 1.5)
    with pytest.raises(ValueError, match="every exponent >= 2"):
        sim.simulate(chain, sim.striker(chain, 1.0), 5.0, method="verlet", dt=0.01, pace=True)
