"""quasiparticle.reflection_mass against the two-body formula: the mass a rebound reads back."""

import pytest

import quasiparticle as qp
import sim

N = 2.5   # Hertz contacts


def rebound(masses, v0=0.7, **stop):
    """The run of bead 0 striking the others at ``v0`` (rtol 1e-10)."""
    chain = sim.Chain(masses=masses, exponents=N, prefactors=1.0)
    return sim.simulate(chain, sim.striker(chain, v0), rtol=1e-10, **stop)


@pytest.mark.parametrize(("m", "heavy"), [(1.0, 2.0), (2.0, 16.0), (1.0, 100.0)])
def test_a_bead_striking_a_free_heavier_bead_reads_back_its_mass(m, heavy):
    """Two beads alone: the collision is exactly a two-body one (there is no third bead for a
    pulse to spread into), so the striker comes back at (m - M) / (m + M) of its speed and the
    mass read is M, up to the integration's error (rtol 1e-10; the mass's sensitivity to the
    ratio, 2 / (1 - r^2), is below 300 here): 1e-6 relative."""
    run = rebound([m, heavy], stop=sim.SteadyState())
    row = qp.reflection_mass(run, 0, cluster_mass=heavy).iloc[0]
    expected_ratio = (m - heavy) / (m + heavy)
    assert row["bead"] == 0
    assert row["v_in"] == pytest.approx(0.7, rel=1e-12)     # the striker's own speed
    assert row["ratio"] == pytest.approx(expected_ratio, rel=1e-8)
    assert row["v_out"] == pytest.approx(0.7 * expected_ratio, rel=1e-8)
    assert row["effective_mass"] == pytest.approx(heavy, rel=1e-6)
    assert row["effective_over_cluster"] == pytest.approx(1.0, rel=1e-6)
    assert row["two_body_ratio"] == pytest.approx(expected_ratio, rel=1e-12)
    assert row["cluster_mass"] == heavy


@pytest.mark.parametrize("heavy", [8.0, 27.0])
def test_a_heavy_bead_backed_by_a_chain_reads_back_a_little_more_than_its_mass(heavy):
    """The heavy bead M rests against a chain of unit beads. While the striker (m = 1) presses
    it, M moves by about m/M of the striker's travel, so the chain behind pushes back with
    about (m/M)^(n-1) of the striker's force: the pulse that spreads into the chain adds that
    fraction at most to the mass read, and never takes from it (it only adds inertia)."""
    run = rebound([1.0, heavy] + [1.0] * 20, t_end=50.0)
    table = qp.reflection_mass(run, 0)
    assert list(table.columns) == ["bead", "v_in", "v_out", "ratio", "effective_mass"]
    excess = table["effective_mass"].iloc[0] / heavy - 1.0
    assert 0.0 < excess < (1.0 / heavy) ** (N - 1.0)


@pytest.mark.parametrize("bead", [-1, 3, 1.0, True])
def test_a_bead_outside_the_chain_is_refused(bead):
    run = rebound([1.0, 2.0, 1.0], t_end=10.0)
    with pytest.raises(ValueError, match=r"bead must be an integer bead index in 0\.\.2"):
        qp.reflection_mass(run, bead)


def test_no_reflected_pulse_is_refused():
    """A striker heavier than the bead it hits goes on forwards: nothing comes back."""
    run = rebound([2.0, 1.0], stop=sim.SteadyState())
    with pytest.raises(ValueError, match="no reflected pulse"):
        qp.reflection_mass(run, 0)
