"""The dissertation's solver, reproduced as the speed baseline: physics it must get right."""

import numpy as np
import pytest

import sim
from studies import dissertation_solver


def test_two_equal_beads_exchange_their_velocities():
    # an elastic head-on collision of equal masses: the striker stops, the other moves on
    chain = sim.Chain.uniform(2, 2.5)
    run = dissertation_solver.solve(chain, sim.striker(chain, 1.0), np.linspace(0.0, 20.0, 201))
    assert run.success
    np.testing.assert_allclose(run.v[-1], [0.0, 1.0], atol=1e-8)
    assert run.energy_error < 1e-8
    # momentum is conserved at every sample
    np.testing.assert_allclose(run.v.sum(axis=1), 1.0, atol=1e-9)


def test_it_agrees_with_the_engine_in_si_units():
    chain, state = sim.DISSERTATION_SI.scene("uniform", exponent=2.5, n_beads=30)
    times = np.linspace(0.0, 2e-4, 41)
    run = dissertation_solver.solve(chain, state, times)
    probe = sim.Probe(times=times[1:])
    sim.simulate(chain, state, times[-1], method="DOP853", rtol=1e-12, observers=[probe],
                 keep="none")
    for k, t in enumerate(times[1:], start=1):
        np.testing.assert_allclose(run.v[k], probe.snapshots[t].v, atol=1e-7 * 0.11)
        np.testing.assert_allclose(run.u[k], probe.snapshots[t].u, atol=1e-7 * 1e-5)
    # the accelerations it reports are those of its own positions
    system = sim.model.ChainODE(chain)
    expected = system.accelerations(system.pack(run.u[-1], run.v[-1]))
    np.testing.assert_allclose(run.a[-1], expected, rtol=1e-10, atol=1e-12 * np.abs(expected).max())


def test_a_walled_chain_or_a_bad_grid_is_refused():
    chain = sim.Chain.uniform(5, 2.5)
    walled = chain.with_walls(left=sim.Wall(2.5, 1.0))
    with pytest.raises(ValueError, match="free ends"):
        dissertation_solver.solve(walled, sim.striker(walled, 1.0), [0.0, 1.0])
    with pytest.raises(ValueError, match="increasing 1-D grid starting at 0"):
        dissertation_solver.solve(chain, sim.striker(chain, 1.0), [0.5, 1.0])
