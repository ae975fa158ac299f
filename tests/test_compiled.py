"""The compiled kernels, the contact law's one implementation, against a NumPy oracle."""

import numpy as np
import pytest
from _oracle import accelerations, jerks

import sim
from sim.compiled import GENERIC, HALF_INTEGER, HERTZ, Kernel, drift_first
from sim.integrators import StepStatus
from sim.model import ChainODE

#: Exponents in common use: Hertz (5/2) has a loop of its own, the others the generic power.
EXPONENTS = (2.0, 2.5, 3.0, 4.0, 5.0)


def mixed_chain(n_beads=12, seed=0):
    rng = np.random.default_rng(seed)
    exponents = rng.choice([1.5, 3.7, *EXPONENTS], n_beads - 1)
    return sim.Chain(masses=rng.uniform(0.5, 2, n_beads), exponents=exponents,
                     prefactors=rng.uniform(0.5, 2, n_beads - 1),
                     precompression=rng.uniform(-0.1, 0.3, n_beads - 1),
                     external_force=rng.normal(size=n_beads),
                     left_wall=sim.Wall(2.5, 1.3, 0.1), right_wall=sim.Wall(3.0, 0.7, 0.05))


@pytest.mark.parametrize("seed", range(5))
def test_compiled_accelerations_match_numpy(seed):
    """Every fast-path exponent, a generic one, walls, gaps and external forces."""
    chain = mixed_chain(seed=seed)
    system = ChainODE(chain)
    z = np.random.default_rng(seed + 10).normal(scale=0.2, size=system.size)
    expected = accelerations(system, z)
    np.testing.assert_allclose(Kernel(chain).accelerations(z), expected, rtol=1e-13,
                               atol=1e-15 * np.abs(expected).max())


@pytest.mark.parametrize("seed", range(3))
def test_every_path_to_the_forces_gives_the_law(seed):
    """The adaptive solvers' right-hand side, the step-end record (accelerations, jerk,
    energy) and a probe's few beads all come from the compiled law; each against the oracle."""
    chain = mixed_chain(seed=seed)
    system = ChainODE(chain)
    z = np.random.default_rng(seed + 20).normal(scale=0.2, size=system.size)
    expected, expected_jerk = accelerations(system, z), jerks(system, z)
    scale, jerk_scale = np.abs(expected).max(), np.abs(expected_jerk).max()
    np.testing.assert_allclose(system.rhs(0.0, z)[1:2 * chain.n_beads:2], expected, rtol=1e-12,
                               atol=1e-14 * scale)
    acc, jerk, _ = system.step_end(z)
    np.testing.assert_allclose(acc, expected, rtol=1e-12, atol=1e-14 * scale)
    np.testing.assert_allclose(jerk, expected_jerk, rtol=1e-11, atol=1e-13 * jerk_scale)
    beads = np.array([0, 4, chain.n_beads - 1])
    a_b, jerk_b = system.bead_motion(z, beads)
    np.testing.assert_allclose(a_b, expected[beads], rtol=1e-12, atol=1e-14 * scale)
    np.testing.assert_allclose(jerk_b, expected_jerk[beads], rtol=1e-11,
                               atol=1e-13 * jerk_scale)


def uniform_chain(exponent, n_beads=12, seed=0):
    """One exponent on every contact: the kernels' specialised loop for it, with walls."""
    mixed = mixed_chain(n_beads, seed)
    return sim.Chain(masses=mixed.masses, exponents=np.full(n_beads - 1, exponent),
                     prefactors=mixed.prefactors, precompression=mixed.precompression,
                     external_force=mixed.external_force, left_wall=mixed.left_wall,
                     right_wall=mixed.right_wall)


@pytest.mark.parametrize("method", sorted(sim.FIXED_STEP_METHODS))
@pytest.mark.parametrize("exponent", [None, 3.7, *EXPONENTS])
def test_compiled_and_numpy_steps_agree(method, exponent):
    _assert_steps_agree(method, exponent, contact_substeps=1)


@pytest.mark.parametrize("method", sorted(sim.FIXED_STEP_METHODS))
def test_compiled_and_numpy_refine_the_same_steps(method):
    # both paths take the parts to retake from sim.compiled.crossing_segments; the compiled
    # loop retakes each part alone, the NumPy path the whole chain, keeping the parts: they
    # must agree (on this chain every bead feels an external force, so a part is the chain)
    _assert_steps_agree(method, None, contact_substeps=4)


def granular_gas(n_beads=40, seed=0):
    """Beads in and out of contact at random speeds: many crossings, many free beads."""
    rng = np.random.default_rng(seed)
    chain = sim.Chain(masses=rng.uniform(0.5, 2, n_beads), exponents=rng.choice(EXPONENTS, n_beads - 1),
                      prefactors=rng.uniform(0.5, 2, n_beads - 1))
    gaps = rng.uniform(-0.05, 0.15, n_beads - 1)   # a quarter of the contacts closed
    u = np.concatenate(([0.0], np.cumsum(gaps)))   # overlap u_i - u_(i+1) = -gap
    return chain, ChainODE(chain).pack(u, rng.normal(scale=0.5, size=n_beads))


@pytest.mark.parametrize("method", sorted(sim.FIXED_STEP_METHODS))
def test_a_part_retaken_alone_moves_as_in_the_whole_chain_retaken(method):
    """A part reaches out to beads that felt no force in the step (constant velocities), so
    its sub-steps alone (compiled loop) give what sub-stepping the whole chain gives inside
    it (NumPy path), and the rest keeps its plain step."""
    chain, z0 = granular_gas()
    scheme = sim.FIXED_STEP_METHODS[method]
    fast, slow = (scheme(ChainODE(chain), 0.0, z0, 0.5, dt=0.01, compiled=compiled,
                         contact_substeps=4) for compiled in (True, False))
    while fast.status is StepStatus.RUNNING:
        fast.step()
        slow.step()
    np.testing.assert_allclose(fast.z, slow.z, rtol=1e-11, atol=1e-13)
    assert fast.system.n_fev == slow.system.n_fev
    assert fast.n_refined == slow.n_refined > 0
    # parts, not the whole chain: fewer bead-steps retaken than whole-chain retakes would take
    whole = fast.n_refined * 4 * chain.n_beads
    assert 0 < fast.stepper.refined_bead_steps < whole / 3


def _assert_steps_agree(method, exponent, contact_substeps):
    chain = mixed_chain(seed=3) if exponent is None else uniform_chain(exponent, seed=3)
    system = ChainODE(chain)
    z0 = np.random.default_rng(4).normal(scale=0.05, size=system.size)
    scheme = sim.FIXED_STEP_METHODS[method]
    fast = scheme(ChainODE(chain), 0.0, z0, 1.0, dt=0.01, compiled=True,
                  contact_substeps=contact_substeps)
    slow = scheme(ChainODE(chain), 0.0, z0, 1.0, dt=0.01, compiled=False,
                  contact_substeps=contact_substeps)
    while fast.status is StepStatus.RUNNING:
        fast.step()
        slow.step()
        assert fast.t == slow.t
    np.testing.assert_allclose(fast.z, slow.z, rtol=1e-11, atol=1e-13)
    assert fast.system.n_fev == slow.system.n_fev
    assert fast.n_refined == slow.n_refined
    if contact_substeps > 1:
        assert fast.n_refined > 0


@pytest.mark.parametrize("exponents, law", [
    ((2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 5.5), HALF_INTEGER), ((3.0, 2.5), HALF_INTEGER),
    ((2.5,), HERTZ), ((2.5, 2.6), GENERIC), ((1.5, 3.0), GENERIC)])
def test_each_force_law_gives_numpys_forces(exponents, law):
    rng = np.random.default_rng(7)
    chain = sim.Chain(masses=rng.uniform(0.5, 2, 30), exponents=rng.choice(exponents, 29),
                      prefactors=rng.uniform(0.5, 2, 29))
    system = ChainODE(chain)
    kernel = Kernel(chain)
    assert kernel.law == law
    # overlaps from 1e-6 to 3, and open contacts
    z = system.pack(-np.cumsum(rng.uniform(-0.3, 1.7, 30)), rng.normal(size=30))
    expected = accelerations(system, z)
    np.testing.assert_allclose(kernel.accelerations(z), expected, rtol=1e-13,
                               atol=1e-15 * np.abs(expected).max())


@pytest.mark.parametrize("kinds", [[0, 0, 1], [1, 0], [0, 1], []])
def test_a_composition_that_does_not_alternate_or_end_as_it_starts_is_refused(kinds):
    with pytest.raises(ValueError, match="kinds must alternate"):
        drift_first(kinds)


def test_drift_first_tells_the_two_kinds_of_composition_apart():
    assert drift_first([0, 1, 0]) is None and drift_first([1, 0, 1]) is True
