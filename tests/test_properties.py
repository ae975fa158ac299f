"""Property-based tests of the public constructors and of simulate (hypothesis).

Every generated input ends in one of three ways: a clear error that names the argument, a
failed run that says so (its status, message and partial run), or a run whose answer holds
up against the conservation laws. A silent wrong answer, a hang (each case has a time
budget) or a crash fails the test.
"""

import warnings

import numpy as np
import pytest
from conftest import time_budget
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import sim

BUDGET = 10.0   # seconds per generated case
#: Names a clear error mentions (the arguments and parts of the public constructors).
NAMES = ("masses", "exponents", "prefactors", "precompression", "external_force", "wall",
         "diameters", "units", "n_beads", "velocity", "bead", "u ", "v ", "state", "chain",
         "t_end", "rtol", "atol", "dt", "method", "max_steps", "keep", "energy_tol", "stop",
         "memory_limit", "first_step", "max_step", "contact_substeps", "window", "scale",
         "observers", "at ", "mass", "exponent", "prefactor", "n1", "n2", "n_imp", "n_a", "n_b",
         "n ")

#: Numbers a careless or adversarial caller passes: edge floats, huge and tiny magnitudes.
edge = st.sampled_from([0.0, -0.0, -1.0, 1.0, 5e-324, 1e-300, 1e-12, 1e12, 1e300, 1.7e308,
                        float("nan"), float("inf"), -float("inf")])
any_number = st.one_of(edge, st.floats(allow_nan=True, allow_infinity=True),
                       st.integers(-10**6, 10**6))
some_objects = st.sampled_from([None, "1.0", True, [1.0, [2.0]], object(), 1j, b"x", 10**400])
anything = st.one_of(any_number, some_objects)


def sensible(low, high):
    return st.floats(low, high, allow_nan=False, allow_infinity=False)


def assert_clear(err):
    """A clear error: an expected type, one short message that names what to change."""
    message = str(err)
    assert isinstance(err, (ValueError, TypeError, MemoryError, sim.SimulationError)), repr(err)
    assert 0 < len(message) < 700 and "\n" not in message, message
    assert any(name in message for name in NAMES), message


def cases(n_beads):
    return st.lists(any_number, min_size=n_beads, max_size=n_beads)


@settings(max_examples=400, suppress_health_check=[HealthCheck.too_slow])
@given(n_beads=st.integers(2, 6), data=st.data())
def test_chain_accepts_only_valid_chains_and_names_what_is_wrong(n_beads, data):
    def field(size, valid):
        return data.draw(st.one_of(valid, anything, cases(size), cases(size + 1)))

    masses = field(n_beads, st.lists(sensible(0.1, 10), min_size=n_beads, max_size=n_beads))
    exponents = field(n_beads - 1, sensible(1.01, 6))
    prefactors = field(n_beads - 1, sensible(0.1, 10))
    precompression = field(n_beads - 1, sensible(-1, 1))
    with time_budget(BUDGET):
        try:
            chain = sim.Chain(masses, exponents, prefactors, precompression)
        except Exception as err:
            assert_clear(err)
            return
    assert chain.n_beads == np.size(masses)
    assert np.all(np.isfinite(chain.masses)) and np.all(chain.masses > 0)
    assert np.all(np.isfinite(chain.exponents)) and np.all(chain.exponents > 1)
    assert np.all(np.isfinite(chain.prefactors)) and np.all(chain.prefactors > 0)
    assert np.all(np.isfinite(chain.precompression))


@settings(max_examples=300)
@given(builder=st.sampled_from(["uniform", "interface", "impurity", "dimer", "striker"]),
       first=anything, second=anything, third=st.one_of(st.integers(-3, 12), anything))
def test_builders_and_states_accept_only_what_they_can_build(builder, first, second, third):
    build = {
        "uniform": lambda: sim.Chain.uniform(third, first, mass=second),
        "interface": lambda: sim.Chain.interface(first, second, at=third, n_beads=10),
        "impurity": lambda: sim.Chain.impurity(first, second, at=third, n_beads=10),
        "dimer": lambda: sim.Chain.dimer(first, second, third),
        "striker": lambda: sim.striker(sim.Chain.uniform(5, 2.5), first, bead=third),
    }[builder]
    with time_budget(BUDGET):
        try:
            made = build()
        except Exception as err:
            assert_clear(err)
            return
    if isinstance(made, sim.State):
        assert np.all(np.isfinite(made.v)) and np.count_nonzero(made.v) <= 1
    else:
        assert np.all(made.exponents > 1) and np.all(made.masses > 0)


scene_chain = st.builds(
    lambda n, masses, exponent, prefactor: sim.Chain(masses[:n], exponent, prefactor),
    st.integers(2, 6), st.lists(sensible(0.2, 5), min_size=6, max_size=6), sensible(1.5, 5),
    sensible(0.2, 5))
methods = st.sampled_from(sorted(sim.METHODS))
options = st.fixed_dictionaries({}, optional={
    "rtol": st.one_of(sensible(1e-12, 1e-3), anything),
    "atol": st.one_of(sensible(1e-15, 1e-6), anything),
    "dt": st.one_of(sensible(1e-3, 0.5), anything),
    "max_steps": st.one_of(st.integers(1, 10**5), anything),
    "energy_tol": st.one_of(sensible(1e-8, 1e-1), anything),
    "keep": st.sampled_from(["dense", "none", "all", None]),
    "memory_limit": st.one_of(sensible(1e3, 1e9), anything),
    "contact_substeps": st.one_of(st.integers(1, 4), anything),
})


@settings(max_examples=400, suppress_health_check=[HealthCheck.too_slow])
@given(chain=scene_chain, v0=st.one_of(sensible(0.01, 100), any_number), t_end=st.one_of(
    sensible(0.1, 40), anything), method=methods, extra=options)
def test_simulate_fails_clearly_or_conserves_what_physics_conserves(chain, v0, t_end, method,
                                                                    extra):
    # a step budget that any run meets within the time budget: a long legitimate run is not
    # a hang, and the budget's own guards are exercised
    extra.setdefault("max_steps", 20_000)
    fixed = method in sim.FIXED_STEP_METHODS
    if fixed:
        extra.pop("rtol", None), extra.pop("atol", None)
        extra.setdefault("dt", 0.05)
    elif "dt" in extra or "contact_substeps" in extra:
        extra.pop("dt", None), extra.pop("contact_substeps", None)
    with time_budget(BUDGET), warnings.catch_warnings():
        warnings.simplefilter("ignore")   # warnings are for people; the verdict is the status
        try:
            state = sim.striker(chain, v0)
            run = sim.simulate(chain, state, t_end, method=method, raise_on_failure=False,
                               **extra)
        except Exception as err:
            assert_clear(err)
            return
    assert isinstance(run.status, sim.Status) and run.message
    if run.status.failed:
        assert run.status.remedy in run.message
        return
    final = run.final_state
    assert np.all(np.isfinite(final.v)) and np.all(np.isfinite(final.u))
    if run.status is sim.Status.INACCURATE:
        return   # it says so (and warned)
    energy_tol = extra.get("energy_tol")
    bound = energy_tol if isinstance(energy_tol, float) and energy_tol > 0 else 1e-2
    assert abs(run.energy_error_max) <= bound
    # momentum is conserved by every scheme (internal forces only), to rounding
    momentum = chain.masses @ state.v
    assert chain.masses @ final.v == pytest.approx(momentum, rel=1e-8, abs=1e-12 * abs(v0))
    # the energy error the run reports is the one it made
    with np.errstate(over="ignore"):
        e0 = 0.5 * chain.masses @ state.v**2
        e1 = run.energy(run.t_end) if run.dense else np.nan
    if np.isfinite(e0) and np.isfinite(e1) and e0 > 0:   # 1e308 m/s: no energy in a float
        assert (e1 - e0) / e0 == pytest.approx(run.energy_error, rel=1e-3, abs=1e-9)


@settings(max_examples=60)
@given(stop=st.sampled_from([float("nan"), 0, 1, None, "yes", np.array([True]),
                             np.array([True, False]), np.float64(1.0)]))
def test_a_stop_rule_that_does_not_answer_a_bool_is_an_error(stop):
    chain = sim.Chain.uniform(6, 2.5)
    with time_budget(BUDGET), pytest.raises(TypeError) as err:
        sim.simulate(chain, sim.striker(chain, 1.0), 20.0, stop=lambda step: stop)
    assert_clear(err.value)
