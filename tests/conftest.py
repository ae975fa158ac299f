"""Shared fixtures and physical oracles for the test suite."""

import contextlib
import os
import signal

import hypothesis
import numpy as np
import pytest
from scipy.special import gamma

import sim

# Property-based tests: the same examples on every run (a CI failure can be replayed), no
# example database written, no per-example deadline (a time budget per case instead).
hypothesis.settings.register_profile("project", derandomize=True, database=None, deadline=None,
                                     print_blob=True)
# HYPOTHESIS_PROFILE=find: report the first failures found, without shrinking them
hypothesis.settings.register_profile("find", parent=hypothesis.settings.get_profile("project"),
                                     phases=[hypothesis.Phase.explicit, hypothesis.Phase.generate])
# HYPOTHESIS_PROFILE=explore: a fresh random search each time, failures unshrunk
hypothesis.settings.register_profile("explore", parent=hypothesis.settings.get_profile("find"),
                                     derandomize=False)
hypothesis.settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "project"))


class OverBudget(Exception):
    """A call ran past its time budget (:func:`time_budget`)."""


@contextlib.contextmanager
def time_budget(seconds):
    """Raise :class:`OverBudget` in the block once ``seconds`` of wall time have passed.

    A hang fails the test instead of stalling the suite. The alarm interrupts Python code;
    the compiled step loops return to Python every few thousand steps, so they are reached.
    """
    def expire(signum, frame):
        raise OverBudget(f"over the time budget of {seconds} s")

    previous = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def contact_time(m1, m2, v, n, a):
    """Analytic duration of a two-body collision, V = a delta**n (docs/model.md §5).

    tau = (2 delta_max / v) sqrt(pi) Gamma(1 + 1/n) / Gamma(1/2 + 1/n),
    delta_max = (mu v**2 / (2 a))**(1/n), mu the reduced mass (m2 = inf: a wall).
    """
    mu = m1 if np.isinf(m2) else m1 * m2 / (m1 + m2)
    delta_max = (mu * v**2 / (2 * a)) ** (1 / n)
    return 2 * delta_max / v * np.sqrt(np.pi) * gamma(1 + 1 / n) / gamma(0.5 + 1 / n)


def two_body_velocities(m1, m2, v):
    """Outgoing velocities of an elastic collision of m1 at v with m2 at rest."""
    return (m1 - m2) / (m1 + m2) * v, 2 * m1 / (m1 + m2) * v


@pytest.fixture
def hertz20():
    """A 20-bead monodisperse Hertz chain (m = a = 1) and a unit striker."""
    chain = sim.Chain.uniform(20, 2.5)
    return chain, sim.striker(chain, 1.0)


@pytest.fixture
def steel_interface():
    """A 30-bead steel chain in the dissertation's convention, interface 3.0 -> 2.5 at 10."""
    return sim.DISSERTATION_SI.scene("interface", n1=3.0, n2=2.5, at=10, n_beads=30)
