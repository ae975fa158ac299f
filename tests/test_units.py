"""Tests of materials (Hertz law, sphere masses), the dissertation's SI convention and units.

Expectations are the formulas of docs/model.md §2 written out here, and the physical fact that a
change of units cannot change the motion.
"""

import math

import numpy as np
import pytest

import sim
from sim import Chain

R, Y, SIGMA, RHO = 4e-3, 2.26e11, 0.3, 7650.0


def hertz(r1, y1, s1, r2, y2, s2):
    """docs/model.md §2: a = 2/(5D) sqrt(R1 R2/(R1+R2)), D = 3/4 [(1-s1^2)/Y1 + (1-s2^2)/Y2]."""
    d = 0.75 * ((1 - s1**2) / y1 + (1 - s2**2) / y2)
    return 2.0 / (5.0 * d) * math.sqrt(r1 * r2 / (r1 + r2))


#: steel Hertz prefactor, N/m^2.5, and steel bead mass, kg, computed here
A_STEEL = hertz(R, Y, SIGMA, R, Y, SIGMA)
M_STEEL = RHO * 4.0 / 3.0 * math.pi * R**3


# ------------------------------------------------------------------------- materials
def test_hertz_prefactor_steel():
    """The steel Hertz prefactor matches the §2 formula (about 2.96e9 N/m^2.5)."""
    a = sim.hertz_prefactor(4e-3, 2.26e11, 0.3)
    # equal spheres: sqrt(R/2) and D = (3/2)(1 - sigma^2)/Y
    by_hand = 2.0 / (5.0 * 1.5 * (1 - 0.09) / 2.26e11) * math.sqrt(2e-3)
    assert a == pytest.approx(by_hand, rel=1e-14)
    assert a == pytest.approx(A_STEEL, rel=1e-14)
    assert 2.9e9 < a < 3.0e9


def test_hertz_prefactor_mixed_pair_symmetric():
    """A mixed pair follows the §2 formula and does not depend on which sphere is first."""
    one = (4e-3, 2.26e11, 0.3)
    two = (1.5e-3, 7.0e10, 0.33)
    a12 = sim.hertz_prefactor(*one, *two)
    a21 = sim.hertz_prefactor(*two, *one)
    assert a12 == pytest.approx(hertz(*one, *two), rel=1e-14)
    assert a12 == pytest.approx(a21, rel=1e-14)
    # it differs from both like pairs: the second sphere is not ignored
    assert a12 != pytest.approx(sim.hertz_prefactor(*one), rel=1e-3)
    assert a12 != pytest.approx(sim.hertz_prefactor(*two), rel=1e-3)


def test_hertz_prefactor_partial_second_sphere():
    """Each of radius2, young2, poisson2 defaults to the first sphere's value on its own."""
    assert sim.hertz_prefactor(R, Y, SIGMA, radius2=2e-3) == pytest.approx(
        hertz(R, Y, SIGMA, 2e-3, Y, SIGMA), rel=1e-14)
    assert sim.hertz_prefactor(R, Y, SIGMA, young2=1e11) == pytest.approx(
        hertz(R, Y, SIGMA, R, 1e11, SIGMA), rel=1e-14)
    assert sim.hertz_prefactor(R, Y, SIGMA, poisson2=0.2) == pytest.approx(
        hertz(R, Y, SIGMA, R, Y, 0.2), rel=1e-14)


def test_hertz_prefactor_equal_spheres_is_mixed_formula():
    """Leaving out the second sphere equals passing an identical second sphere."""
    for r, y, s in [(R, Y, SIGMA), (1e-2, 7e10, 0.33), (2e-3, 4e11, -0.2)]:
        assert sim.hertz_prefactor(r, y, s) == pytest.approx(sim.hertz_prefactor(r, y, s, r, y, s),
                                                             rel=1e-15)
        assert sim.hertz_prefactor(r, y, s) == pytest.approx(hertz(r, y, s, r, y, s), rel=1e-14)


def test_hertz_prefactor_vectorised():
    """Arrays of spheres give one prefactor per pair."""
    radii = np.array([4e-3, 3e-3, 2e-3])
    a = sim.hertz_prefactor(radii[:-1], Y, SIGMA, radii[1:], Y, SIGMA)
    np.testing.assert_allclose(a, [hertz(4e-3, Y, SIGMA, 3e-3, Y, SIGMA),
                                   hertz(3e-3, Y, SIGMA, 2e-3, Y, SIGMA)], rtol=1e-14)


def test_hertz_prefactor_bad_input():
    """Non-physical radii, moduli and Poisson ratios are rejected, naming the argument."""
    with pytest.raises(ValueError, match=r"^radius must be finite and > 0"):
        sim.hertz_prefactor(0.0, Y, SIGMA)
    with pytest.raises(ValueError, match=r"^young2 must be finite and > 0"):
        sim.hertz_prefactor(R, Y, SIGMA, young2=np.nan)
    with pytest.raises(ValueError, match=r"^poisson must lie in"):
        sim.hertz_prefactor(R, Y, 0.5)
    with pytest.raises(ValueError, match=r"^poisson2 must lie in"):
        sim.hertz_prefactor(R, Y, SIGMA, poisson2=-1.0)


def test_steel_bead_mass():
    """A 4 mm steel bead weighs 2.05 g (Coste, Falcon & Fauve 1997)."""
    m = sim.sphere_mass(4e-3, 7650)
    assert m == pytest.approx(2.05e-3, rel=1e-3)
    assert m == pytest.approx(M_STEEL, rel=1e-14)
    assert sim.STEEL.young == Y and sim.STEEL.poisson == SIGMA and sim.STEEL.density == RHO


# ------------------------------------------------------------ dissertation convention
@pytest.mark.parametrize(("builder", "params"), [
    ("uniform", dict(n_beads=12, exponent=2.5)),
    ("interface", dict(n1=3.0, n2=2.5, at=5, n_beads=12)),
    ("dimer", dict(n_a=2.5, n_b=4.0, n_beads=12)),
    ("impurity", dict(n=3.0, n_imp=2.2, at=4, n_beads=12, s=2)),
    ("disordered", dict(n_mean=3.0, epsilon=0.5, seed=2, n_beads=12, start=3)),
    ("periodic", dict(n_beads=12, exponents=(2.5, 3.0, 4.5))),
])
def test_dissertation_si_same_prefactor_on_every_contact(builder, params):
    """DISSERTATION_SI: the steel Hertz a on every contact whatever n; steel mass; 8 mm beads."""
    conv = sim.DISSERTATION_SI
    c = conv.chain(builder, **params)
    assert c.n_beads == 12
    np.testing.assert_allclose(c.prefactors, A_STEEL, rtol=1e-14)
    np.testing.assert_allclose(c.masses, M_STEEL, rtol=1e-14)
    np.testing.assert_allclose(c.diameters, 8e-3, rtol=1e-15)
    assert c.units == conv.name == "SI (dissertation convention)"
    assert conv.prefactor == pytest.approx(A_STEEL, rel=1e-14)
    assert conv.mass == pytest.approx(M_STEEL, rel=1e-14)


def test_dissertation_si_exponents_and_striker():
    """The convention keeps the builder's exponents; its striker moves bead 0 at 0.11 m/s."""
    c, s = sim.DISSERTATION_SI.scene("interface", n1=3.0, n2=2.5, at=5, n_beads=12)
    np.testing.assert_array_equal(c.exponents, [3.0] * 5 + [2.5] * 6)
    assert sim.DISSERTATION_SI.striker_velocity == 0.11
    np.testing.assert_array_equal(s.v, [0.11] + [0.0] * 11)
    np.testing.assert_array_equal(s.u, np.zeros(12))
    # positions in metres: centres one diameter apart
    np.testing.assert_allclose(c.positions(), 8e-3 * np.arange(12), rtol=1e-14, atol=1e-18)
    d = sim.DISSERTATION_SI.chain("dimer", n_a=2.5, n_b=4.0, n_beads=6)
    np.testing.assert_array_equal(d.exponents, [2.5, 4.0, 2.5, 4.0, 2.5])


def test_dissertation_si_mass_interface_scales_the_steel_mass():
    """mass_interface in the convention: left beads steel, right beads mass_ratio times steel."""
    c = sim.DISSERTATION_SI.chain("mass_interface", exponent=2.5, mass_ratio=8.0, at=3, n_beads=8)
    np.testing.assert_allclose(c.masses, [M_STEEL] * 4 + [8 * M_STEEL] * 4, rtol=1e-14)
    np.testing.assert_allclose(c.prefactors, A_STEEL, rtol=1e-14)


def test_dissertation_si_rejects_unknown_builder():
    """Only Chain builders are accepted (not sphere builders, not private names)."""
    for name in ("nonsense", "tapered", "_n_beads", "precompressed_bogus"):
        with pytest.raises(ValueError, match=r"^builder must name a Chain builder"):
            sim.DISSERTATION_SI.chain(name, n_beads=5)


ALLOWED_BUILDERS = ("uniform", "segments", "interface", "mass_interface", "impurity", "periodic",
                    "dimer", "disordered", "container")


@pytest.mark.parametrize("name", ["precompressed", "with_walls", "with_heavy_bead", "spheres",
                                  "positions", "n_beads", "__init__", "Uniform", None, 3])
def test_dissertation_si_builder_allow_list(name):
    """Convention.chain accepts only the listed builders; derivations such as precompressed or
    with_walls (which used to fail with a TypeError) and non-strings give a ValueError naming
    builder and listing every allowed builder."""
    with pytest.raises(ValueError, match=r"^builder must name a Chain builder") as info:
        sim.DISSERTATION_SI.chain(name, n_beads=5, exponent=2.5)
    for allowed in ALLOWED_BUILDERS:
        assert repr(allowed) in str(info.value)


@pytest.mark.parametrize(("builder", "params"), [
    ("uniform", dict(n_beads=6, exponent=2.5)),
    ("segments", dict(segments=[sim.Segment(3, 3.0, M_STEEL, A_STEEL),
                                sim.Segment(3, 2.5, M_STEEL, A_STEEL)])),
    ("interface", dict(n1=3.0, n2=2.5, at=2, n_beads=6)),
    ("mass_interface", dict(exponent=2.5, mass_ratio=1.0, at=2, n_beads=6)),
    ("impurity", dict(n=3.0, n_imp=2.5, at=2, n_beads=6)),
    ("periodic", dict(n_beads=6, exponents=(2.5, 3.0))),
    ("dimer", dict(n_a=2.5, n_b=3.0, n_beads=6)),
    ("disordered", dict(n_mean=3.0, epsilon=0.2, seed=1, n_beads=6, start=2)),
    ("container", dict(n_beads=6, exponent=2.5, inside=(2, 4), mass_ratio=1.0)),
])
def test_dissertation_si_every_allowed_builder_builds(builder, params):
    """Every allowed builder works in the convention: steel masses, the steel a, 8 mm beads."""
    assert builder in ALLOWED_BUILDERS
    c = sim.DISSERTATION_SI.chain(builder, **params)
    assert c.n_beads == 6 and c.units == sim.DISSERTATION_SI.name
    np.testing.assert_allclose(c.masses, M_STEEL, rtol=1e-14)
    np.testing.assert_allclose(c.prefactors, A_STEEL, rtol=1e-14)
    np.testing.assert_allclose(c.diameters, 8e-3, rtol=1e-15)


# -------------------------------------------------------------------------- scales
def test_scales_for_uniform_steel_chain():
    """for_scene: L = (V sqrt(M/a0))^(2/n0), T = L/V; reference contact scaled to a = 1, m = 1."""
    c, s = sim.DISSERTATION_SI.scene("uniform", n_beads=10, exponent=2.5)
    sc = sim.Scales.for_scene(c, s)
    length = (0.11 * math.sqrt(M_STEEL / A_STEEL)) ** (2 / 2.5)
    assert sc.length == pytest.approx(length, rel=1e-13)
    assert sc.time == pytest.approx(length / 0.11, rel=1e-13)
    assert sc.mass == pytest.approx(M_STEEL, rel=1e-14)
    assert sc.velocity == pytest.approx(0.11, rel=1e-14)
    assert sc.reference_exponent == 2.5
    scaled = sc.scale_chain(c)
    assert abs(scaled.prefactors[0] - 1.0) < 1e-12
    np.testing.assert_allclose(scaled.prefactors, 1.0, rtol=1e-12)
    np.testing.assert_allclose(scaled.masses, 1.0, rtol=1e-14)
    np.testing.assert_allclose(scaled.diameters, 8e-3 / length, rtol=1e-13)
    st = sc.scale_state(s)
    np.testing.assert_allclose(st.v, [1.0] + [0.0] * 9, rtol=1e-14)


def test_scales_mixed_exponents_and_fastest_bead():
    """Scaled prefactors are (a_i/a0) L^(n_i - n0); V is the fastest initial speed; walls, forces
    and precompression are scaled as length, force and length."""
    c = Chain(masses=[2.0, 2.0, 6.0, 6.0], exponents=[2.5, 3.5, 2.2], prefactors=[3.0, 0.5, 7.0],
              precompression=[0.0, 0.01, -0.02], external_force=[0.1, 0.0, 0.0, -0.1],
              right_wall=sim.Wall(4.0, 9.0, precompression=0.03))
    s = sim.two_strikers(c, 0.2, 0.5)
    sc = sim.Scales.for_scene(c, s)
    v, m0, a0, n0 = 0.5, 2.0, 3.0, 2.5
    length = (v * math.sqrt(m0 / a0)) ** (2 / n0)
    assert sc.length == pytest.approx(length, rel=1e-13)
    assert sc.time == pytest.approx(length / v, rel=1e-13)
    scaled = sc.scale_chain(c)
    n = np.array([2.5, 3.5, 2.2])
    np.testing.assert_allclose(scaled.prefactors, np.array([3.0, 0.5, 7.0]) / a0 * length ** (n - n0),
                               rtol=1e-12)
    np.testing.assert_allclose(scaled.masses, [1.0, 1.0, 3.0, 3.0], rtol=1e-15)
    np.testing.assert_allclose(scaled.precompression, np.array([0.0, 0.01, -0.02]) / length, rtol=1e-14)
    force_unit = m0 * v**2 / length
    np.testing.assert_allclose(scaled.external_force, np.array([0.1, 0.0, 0.0, -0.1]) / force_unit,
                               rtol=1e-13)
    assert scaled.right_wall.prefactor == pytest.approx(9.0 / a0 * length ** (4.0 - n0), rel=1e-12)
    assert scaled.right_wall.precompression == pytest.approx(0.03 / length, rel=1e-14)
    np.testing.assert_allclose(sc.scale_state(s).v, [0.4, 0, 0, -1.0], rtol=1e-14)


def test_scales_units_names():
    """units(): 'user' is the identity, 'scaled' is (T, L, M), anything else is an error."""
    sc = sim.Scales(mass=2.0, length=3.0, time=5.0, reference_exponent=2.5, reference_mass=2.0)
    user = sc.units("user")
    assert (user.time, user.length, user.mass) == (1.0, 1.0, 1.0)
    scaled = sc.units("scaled")
    assert (scaled.time, scaled.length, scaled.mass) == (5.0, 3.0, 2.0)
    assert scaled.velocity == pytest.approx(0.6) and scaled.energy == pytest.approx(0.72)
    assert scaled.force == pytest.approx(2.0 * 3.0 / 25.0)
    with pytest.raises(ValueError, match=r"^units must be one of"):
        sc.units("SI")


def test_computer_units_of_the_dissertation():
    """Computer units rescale time by beta = sqrt(m0/(1e9 n0)): a 0.11 m/s striker is ~1e-7."""
    c, s = sim.DISSERTATION_SI.scene("uniform", n_beads=10, exponent=2.5)
    run = sim.simulate(c, s, t_end=1e-5)
    beta = math.sqrt(M_STEEL / (1e9 * 2.5))
    v0 = run.velocities(0.0, units="computer")[0]
    assert v0 == pytest.approx(0.11 * beta, rel=1e-12)
    assert 0.9e-7 < v0 < 1.1e-7
    # time is read in the same units: t_c computer units are t_c * beta seconds
    t_c = 0.6e-5 / beta
    np.testing.assert_allclose(run.velocities(t_c, units="computer"),
                               run.velocities(t_c * beta) * beta, rtol=1e-12, atol=1e-20)
    # lengths are unchanged (metres)
    np.testing.assert_allclose(run.displacements(t_c, units="computer"),
                               run.displacements(t_c * beta), rtol=1e-12, atol=1e-18)
    assert run.summary()["units"] == "SI (dissertation convention)"


def test_computer_units_do_not_depend_on_internal_scales():
    """Computer units are a property of the chain, not of the engine's internal scaling."""
    c, s = sim.DISSERTATION_SI.scene("uniform", n_beads=10, exponent=2.5)
    run = sim.simulate(c, s, t_end=1e-5, scales="none", rtol=1e-6, atol=1e-15)
    beta = math.sqrt(M_STEEL / (1e9 * 2.5))
    assert run.velocities(0.0, units="computer")[0] == pytest.approx(0.11 * beta, rel=1e-12)


# --------------------------------------------------------------- units independence
def convert(chain, v0, t_end, length, mass, time):
    """The SI scene in a unit system whose units are ``length`` m, ``mass`` kg, ``time`` s.

    a has units of energy / length^n = mass length^(2-n) / time^2.
    """
    n = chain.exponents
    a_unit = mass * length ** (2 - n) / time**2
    new = Chain(masses=chain.masses / mass, exponents=n, prefactors=chain.prefactors / a_unit,
                diameters=chain.diameters / length, units="rescaled")
    return new, v0 * time / length, t_end / time


@pytest.mark.parametrize(("builder", "params", "t_end"), [
    ("uniform", dict(n_beads=20, exponent=2.5), 2e-4),
    ("interface", dict(n1=3.0, n2=2.5, at=4, n_beads=20), 8e-4),
])
@pytest.mark.parametrize(("length", "mass", "time"), [(1e-3, 1e-3, 1e-3), (1e-3, 1e-6, 1e-6)])
def test_units_independence(builder, params, t_end, length, mass, time):
    """SI and rescaled units (mm, g, ms; mm, mg, us) give the same motion.

    A Hertz chain, and an interface 3.0 -> 2.5 where a mixes scales (docs/model.md §2): the
    rescaled chain is the same physical chain, so once converted back every number agrees.
    """
    c_si = sim.DISSERTATION_SI.chain(builder, **params)
    c_new, v_new, t_new = convert(c_si, 0.11, t_end, length, mass, time)
    if (length, mass, time) == (1e-3, 1e-3, 1e-3):
        # by hand: 1 m/s = 1 mm/ms, 1 N/m^n = 1e(3 - 3n) g mm^(2-n) / ms^2
        assert v_new == pytest.approx(0.11, rel=1e-15)
        np.testing.assert_allclose(c_new.prefactors, A_STEEL * 10 ** (3 - 3 * c_si.exponents),
                                   rtol=1e-13)
        np.testing.assert_allclose(c_new.masses, M_STEEL * 1e3, rtol=1e-14)
    run_si = sim.simulate(c_si, sim.striker(c_si, 0.11), t_end=t_end, rtol=1e-10)
    run_new = sim.simulate(c_new, sim.striker(c_new, v_new), t_end=t_new, rtol=1e-10)
    v_si = run_si.final_state.v
    v_back = run_new.final_state.v * length / time
    assert np.max(np.abs(v_si[params.get("at", 0) + 3:])) > 0.01   # a pulse is well inside
    np.testing.assert_allclose(v_back, v_si, rtol=1e-8, atol=1e-8 * np.max(np.abs(v_si)))
    u_si = run_si.final_state.u
    np.testing.assert_allclose(run_new.final_state.u * length, u_si, rtol=1e-8,
                               atol=1e-8 * np.max(np.abs(u_si)))
    assert run_new.t_end * time == pytest.approx(run_si.t_end, rel=1e-13)
    # The step counts are not compared: the scaled problems agree only to rounding, which the
    # step controller amplifies once contacts open (a 1e-15 change of a moves the count by a
    # few, differently with each numpy build). The motion above agreeing to 1e-8 is what a
    # unit-dependent tolerance would break.


@pytest.mark.parametrize(("mass", "prefactor", "v0"), [(1.0, 1.0, 1.0), (2.0, 3.0, 0.5)])
def test_scales_none_matches_default(mass, prefactor, v0):
    """Integrating in user units (scales='none') and in scene units gives the same final state."""
    c = Chain.uniform(20, 2.5, mass=mass, prefactor=prefactor)
    s = sim.striker(c, v0)
    scene = sim.Scales.for_scene(c, s)
    if (mass, prefactor, v0) == (1.0, 1.0, 1.0):
        assert (scene.mass, scene.length, scene.time) == (1.0, 1.0, 1.0)
    # a time in which the pulse travels about 10 beads, in the scene's time unit
    t_end = 10.0 * scene.time
    default = sim.simulate(c, s, t_end=t_end, rtol=1e-10)
    plain = sim.simulate(c, s, t_end=t_end, rtol=1e-10, scales="none")
    assert plain.scales == sim.Scales.identity(c)
    v_ref = default.final_state.v
    assert np.max(np.abs(v_ref)) > 0.3 * v0 and abs(v_ref[0]) < 0.5 * v0   # the pulse has left
    np.testing.assert_allclose(plain.final_state.v, v_ref, rtol=1e-7, atol=1e-7 * v0)
    u_ref = default.final_state.u
    np.testing.assert_allclose(plain.final_state.u, u_ref, rtol=1e-7, atol=1e-7 * np.max(np.abs(u_ref)))
    # and momentum m * v0 is conserved in both (free chain, no walls)
    assert np.sum(c.masses * plain.final_state.v) == pytest.approx(mass * v0, rel=1e-9)
    assert np.sum(c.masses * v_ref) == pytest.approx(mass * v0, rel=1e-9)


@pytest.mark.parametrize("exponent", [2.5, 3.0])
def test_the_transit_time_follows_the_exact_amplitude_scaling(exponent):
    """A power-law chain has no scale of its own: a striker k times faster gives the same
    motion, overlaps scaled by k**(2/n) and times by k**((2 - n)/n)."""
    conv = sim.DISSERTATION_SI
    ratio = conv.with_striker(4 * conv.striker_velocity).transit(exponent) / conv.transit(exponent)
    assert ratio == pytest.approx(4.0 ** ((2.0 - exponent) / exponent), rel=1e-6)
    # a pulse crosses a steel bead of 8 mm in tens to hundreds of microseconds (the same
    # prefactor on a micrometre overlap makes n = 3 the softer contact)
    assert 1e-5 < conv.transit(exponent) < 1e-3


def test_time_axis_takes_the_unit_from_the_chain_unit_system():
    conv = sim.DISSERTATION_SI
    chain = conv.chain("uniform", exponent=2.5, n_beads=5)
    for span, unit, factor in ((2.0, "s", 1.0), (0.0276, "ms", 1e3), (3e-6, "µs", 1e6),
                               (5e-10, "ns", 1e9), (5e-13, "ns", 1e9)):
        axis = sim.time_axis(chain.units, span)
        assert (axis.unit, axis.label) == (unit, f"time ({unit})")
        assert axis(span) == pytest.approx(span * factor)
    # a convention of its own is measured in seconds too; any other system is drawn as it is
    other = sim.Convention("SI, 2 mm beads", 2e-3, sim.STEEL, 0.5)
    assert sim.time_axis(other.chain("uniform", exponent=2.5, n_beads=5).units, 0.01).unit == "ms"
    axis = sim.time_axis(sim.Chain.uniform(5, 2.5).units, 0.01)
    assert (axis.factor, axis.label, axis.unit) == (1.0, "time (user units)", "")


def test_time_axis_refuses_a_span_that_is_not_a_time_and_a_system_that_is_not_a_name():
    with pytest.raises(ValueError, match="span must be finite"):
        sim.time_axis("user", float("nan"))
    with pytest.raises(ValueError, match="system must be a unit system's name"):
        sim.time_axis(sim.DISSERTATION_SI, 1.0)
