"""Tests of sim.Chain, its builders, the initial states and the argument checks of simulate.

Expected layouts come from the builders' docstrings and docs/model.md §1, §4 and §7 (contact i
joins beads i and i+1); physical expectations (Hertz prefactors, sphere masses, static
precompression) are recomputed here from the formulas, not read back from the code.
"""

import dataclasses
import math
import re

import numpy as np
import pytest

import sim
from sim import Chain, Segment, Wall

STEEL_Y, STEEL_SIGMA, STEEL_RHO = 2.26e11, 0.3, 7650.0


def hertz(r1, y1, s1, r2, y2, s2):
    """docs/model.md §2, written out independently of sim.materials."""
    d = 0.75 * ((1 - s1**2) / y1 + (1 - s2**2) / y2)
    return 2.0 / (5.0 * d) * math.sqrt(r1 * r2 / (r1 + r2))


def ball_mass(r, rho):
    return rho * 4.0 / 3.0 * math.pi * r**3


# ---------------------------------------------------------------------------- builders
def test_uniform_layout():
    """uniform: N masses, N-1 contacts, all alike; no precompression, force, walls."""
    c = Chain.uniform(7, 3.5, mass=2.0, prefactor=0.25)
    assert c.n_beads == 7 and c.n_contacts == 6
    np.testing.assert_array_equal(c.masses, np.full(7, 2.0))
    np.testing.assert_array_equal(c.exponents, np.full(6, 3.5))
    np.testing.assert_array_equal(c.prefactors, np.full(6, 0.25))
    np.testing.assert_array_equal(c.precompression, np.zeros(6))
    np.testing.assert_array_equal(c.external_force, np.zeros(7))
    assert c.left_wall is None and c.right_wall is None and c.diameters is None
    np.testing.assert_array_equal(c.positions(), np.arange(7.0))


def test_segments_joining_contact_belongs_to_later_segment():
    """segments: the contact joining two segments has the later segment's n and a."""
    c = Chain.segments([Segment(2, 3.0, mass=1.0, prefactor=1.0),
                        Segment(3, 2.5, mass=4.0, prefactor=2.0),
                        Segment(1, 4.0, mass=0.5, prefactor=3.0)])
    # beads: 0 1 | 2 3 4 | 5 ; contacts 0 (0-1) | 1 (1-2) 2 3 | 4 (4-5)
    np.testing.assert_array_equal(c.masses, [1, 1, 4, 4, 4, 0.5])
    np.testing.assert_array_equal(c.exponents, [3.0, 2.5, 2.5, 2.5, 4.0])
    np.testing.assert_array_equal(c.prefactors, [1.0, 2.0, 2.0, 2.0, 3.0])


def test_interface_layout():
    """interface: contacts 0..at-1 have n1, at.. have n2; with mass2 beads at+1.. have mass2."""
    n_beads, at = 12, 5
    c = Chain.interface(3.0, 2.5, at=at, n_beads=n_beads, mass=1.5, prefactor=2.0, mass2=6.0,
                        prefactor2=0.5)
    assert c.n_beads == n_beads
    i = np.arange(n_beads - 1)
    np.testing.assert_array_equal(c.exponents, np.where(i < at, 3.0, 2.5))
    np.testing.assert_array_equal(c.prefactors, np.where(i < at, 2.0, 0.5))
    np.testing.assert_array_equal(c.masses, np.where(np.arange(n_beads) <= at, 1.5, 6.0))
    plain = Chain.interface(3.0, 3.5, at=at, n_beads=n_beads, mass=1.5)
    np.testing.assert_array_equal(plain.masses, np.full(n_beads, 1.5))
    np.testing.assert_array_equal(plain.prefactors, np.full(n_beads - 1, 1.0))


def test_mass_interface_layout():
    """mass_interface: equal contacts, beads at+1.. have mass * mass_ratio."""
    c = Chain.mass_interface(2.5, 0.125, at=3, n_beads=8, mass=2.0, prefactor=3.0)
    np.testing.assert_array_equal(c.exponents, np.full(7, 2.5))
    np.testing.assert_array_equal(c.prefactors, np.full(7, 3.0))
    np.testing.assert_array_equal(c.masses, [2, 2, 2, 2, 0.25, 0.25, 0.25, 0.25])


@pytest.mark.parametrize(("at", "s"), [(0, 1), (4, 1), (3, 3), (6, 2), (7, 1), (0, 8)])
def test_impurity_layout(at, s):
    """impurity: contacts at..at+s-1 have n_imp, the others n; masses uniform."""
    n_beads = 9
    c = Chain.impurity(4.0, 2.5, at=at, n_beads=n_beads, s=s, mass=3.0, prefactor=2.0)
    i = np.arange(n_beads - 1)
    np.testing.assert_array_equal(c.exponents, np.where((i >= at) & (i < at + s), 2.5, 4.0))
    np.testing.assert_array_equal(c.masses, np.full(n_beads, 3.0))
    np.testing.assert_array_equal(c.prefactors, np.full(n_beads - 1, 2.0))


def test_periodic_and_dimer_patterns():
    """periodic repeats exponent and mass patterns from index 0; dimer alternates n_a, n_b."""
    c = Chain.periodic(8, exponents=(2.5, 3.0, 4.0), masses=(1.0, 0.2), prefactor=5.0)
    np.testing.assert_array_equal(c.exponents, [2.5, 3.0, 4.0, 2.5, 3.0, 4.0, 2.5])
    np.testing.assert_array_equal(c.masses, [1.0, 0.2] * 4)
    np.testing.assert_array_equal(c.prefactors, np.full(7, 5.0))
    d = Chain.dimer(2.5, 3.5, n_beads=7, mass=2.0)
    np.testing.assert_array_equal(d.exponents, [2.5, 3.5, 2.5, 3.5, 2.5, 3.5])
    np.testing.assert_array_equal(d.masses, np.full(7, 2.0))
    md = Chain.periodic(5, exponents=2.5, masses=(1.0, 0.3))
    np.testing.assert_array_equal(md.masses, [1.0, 0.3, 1.0, 0.3, 1.0])
    np.testing.assert_array_equal(md.exponents, np.full(4, 2.5))


def test_disordered_seed_and_bounds():
    """disordered: a seed names one chain; entry section monodisperse; |n - n_mean| <= eps."""
    kw = dict(n_mean=3.0, epsilon=0.4, n_beads=300, start=20)
    a, b = Chain.disordered(seed=7, **kw), Chain.disordered(seed=7, **kw)
    other = Chain.disordered(seed=8, **kw)
    np.testing.assert_array_equal(a.exponents, b.exponents)
    np.testing.assert_array_equal(a.masses, b.masses)
    assert not np.array_equal(a.exponents, other.exponents)
    np.testing.assert_array_equal(a.exponents[:20], np.full(20, 3.0))
    tail = a.exponents[20:]
    assert tail.shape == (279,)
    assert np.all(np.abs(tail - 3.0) <= 0.4)
    assert np.all(tail != 3.0)                       # every contact behind the entry is drawn
    # uniform in [-1, 1]: 279 draws spread over most of the interval
    assert tail.min() < 3.0 - 0.3 and tail.max() > 3.0 + 0.3
    np.testing.assert_array_equal(a.masses, np.ones(300))   # mass_sigma = 0: no mass disorder


def test_disordered_mass_sigma():
    """mass_sigma: beads > start get mass (1 + q sigma), |q| <= 1; beads <= start keep mass."""
    c = Chain.disordered(3.0, 0.0, seed=3, n_beads=200, start=10, mass=2.0, mass_sigma=0.5)
    np.testing.assert_array_equal(c.exponents, np.full(199, 3.0))   # epsilon = 0
    np.testing.assert_array_equal(c.masses[:11], np.full(11, 2.0))
    m = c.masses[11:]
    assert np.all((m >= 1.0) & (m <= 3.0))
    assert np.all(m != 2.0)
    assert m.min() < 1.2 and m.max() > 2.8
    same = Chain.disordered(3.0, 0.0, seed=3, n_beads=200, start=10, mass=2.0, mass_sigma=0.5)
    np.testing.assert_array_equal(c.masses, same.masses)


def test_tapered_spheres():
    """tapered: R_{i+1} = (1-q) R_i, masses rho 4/3 pi R^3, Hertz prefactor per pair, diameters."""
    q, r0, n_beads = 0.1, 4e-3, 6
    c = Chain.tapered(n_beads, q, r0, STEEL_Y, STEEL_SIGMA, STEEL_RHO)
    radii = c.diameters / 2
    assert radii[0] == pytest.approx(r0, rel=1e-15)
    np.testing.assert_allclose(radii[1:] / radii[:-1], 1 - q, rtol=1e-14)
    np.testing.assert_allclose(c.masses, [ball_mass(r0 * 0.9**i, STEEL_RHO) for i in range(n_beads)],
                               rtol=1e-13)
    expected = [hertz(r0 * 0.9**i, STEEL_Y, STEEL_SIGMA, r0 * 0.9**(i + 1), STEEL_Y, STEEL_SIGMA)
                for i in range(n_beads - 1)]
    np.testing.assert_allclose(c.prefactors, expected, rtol=1e-13)
    np.testing.assert_array_equal(c.exponents, np.full(n_beads - 1, 2.5))
    assert c.units == "SI"
    grow = Chain.tapered(4, -0.2, r0, STEEL_Y, STEEL_SIGMA, STEEL_RHO)
    np.testing.assert_allclose(grow.diameters[1:] / grow.diameters[:-1], 1.2, rtol=1e-14)


def test_spheres_mixed_materials():
    """spheres: per-bead materials; contact i uses the Hertz law of beads i and i+1."""
    radii = [4e-3, 2e-3, 3e-3]
    young = [2.26e11, 7e10, 1.2e11]
    poisson = [0.3, 0.33, 0.25]
    density = [7650.0, 2700.0, 4500.0]
    c = Chain.spheres(radii, young, poisson, density, exponent=3.0)
    np.testing.assert_allclose(c.masses, [ball_mass(r, d) for r, d in zip(radii, density, strict=True)],
                               rtol=1e-13)
    expected = [hertz(radii[i], young[i], poisson[i], radii[i + 1], young[i + 1], poisson[i + 1])
                for i in range(2)]
    np.testing.assert_allclose(c.prefactors, expected, rtol=1e-13)
    np.testing.assert_allclose(c.prefactors, [sim.hertz_prefactor(radii[i], young[i], poisson[i],
                                                                  radii[i + 1], young[i + 1],
                                                                  poisson[i + 1]) for i in range(2)],
                               rtol=1e-15)
    np.testing.assert_array_equal(c.exponents, [3.0, 3.0])   # Hertz a kept at another n
    np.testing.assert_allclose(c.diameters, 2 * np.array(radii), rtol=1e-15)
    # positions: centres one mean diameter apart (touching spheres)
    np.testing.assert_allclose(c.positions(), [0.0, 6e-3, 11e-3], rtol=1e-13)


def test_container_layout():
    """container: beads start..stop-1 have mass * mass_ratio, the rest mass."""
    c = Chain.container(10, 2.5, inside=(3, 7), mass_ratio=0.125, mass=8.0, prefactor=2.0)
    np.testing.assert_array_equal(c.masses, [8, 8, 8, 1, 1, 1, 1, 8, 8, 8])
    np.testing.assert_array_equal(c.exponents, np.full(9, 2.5))
    np.testing.assert_array_equal(c.prefactors, np.full(9, 2.0))


@pytest.mark.parametrize(("first", "last"), [(0, None), (2, 7)])
def test_precompressed_static_equilibrium(first, last):
    """precompressed(F0): each section contact carries F0; net force on every bead is 0 at u = 0."""
    f0 = 0.7
    base = Chain.interface(3.0, 2.5, at=4, n_beads=10, mass=1.0, prefactor=2.0, mass2=3.0,
                           prefactor2=0.5)
    c = base.precompressed(f0, first=first, last=last)
    last_ = 9 if last is None else last
    n, a, delta = c.exponents, c.prefactors, c.precompression
    section = np.zeros(9, dtype=bool)
    section[first:last_] = True
    # docs/model.md §1: Delta = (F0 / (n a))^(1/(n-1)) inside the section, untouched outside
    np.testing.assert_allclose(delta[section], (f0 / (n * a))[section] ** (1 / (n - 1))[section],
                               rtol=1e-14)
    np.testing.assert_array_equal(delta[~section], 0.0)
    force = n * a * np.maximum(delta, 0.0) ** (n - 1)
    np.testing.assert_allclose(force[section], f0, rtol=1e-12)
    w = np.zeros(10)
    w[first], w[last_] = f0, -f0
    np.testing.assert_array_equal(c.external_force, w)
    net = c.external_force.copy()
    net[:-1] -= force          # contact i pushes bead i towards lower index ...
    net[1:] += force           # ... and bead i+1 towards higher index
    assert np.max(np.abs(net)) <= 1e-12 * f0
    # the base chain is untouched
    np.testing.assert_array_equal(base.precompression, 0.0)
    np.testing.assert_array_equal(base.external_force, 0.0)


def test_precompressed_chain_stays_at_rest():
    """The engine agrees: a precompressed chain released at u = v = 0 does not move."""
    c = Chain.interface(3.0, 2.5, at=4, n_beads=10, prefactor=2.0, mass2=3.0,
                        prefactor2=0.5).precompressed(0.7, first=1, last=8)
    run = sim.simulate(c, sim.State.at_rest(c), t_end=5.0)
    v_scale = run.scales.velocity
    assert np.max(np.abs(run.final_state.v)) < 1e-9 * v_scale
    assert np.max(np.abs(run.final_state.u)) < 1e-9 * np.max(c.precompression)


def test_with_walls_copies_end_contacts():
    """with_walls(True, True): left wall copies contact 0, right wall copies contact N-2."""
    c = Chain.interface(3.0, 2.5, at=3, n_beads=8, prefactor=2.0, prefactor2=0.5)
    w = c.with_walls(left=True, right=True)
    assert w.left_wall == Wall(3.0, 2.0) and w.right_wall == Wall(2.5, 0.5)
    assert w.left_wall.precompression == 0.0
    only_right = c.with_walls(right=Wall(4.0, 7.0, precompression=-0.1))
    assert only_right.left_wall is None
    assert only_right.right_wall == Wall(4.0, 7.0, -0.1)
    assert c.left_wall is None and c.right_wall is None
    np.testing.assert_array_equal(w.masses, c.masses)


@pytest.mark.parametrize("side", ["left", "right"])
def test_with_heavy_bead(side):
    """with_heavy_bead appends a bead of mass_factor x the end mass, copying the end contact."""
    c = Chain.interface(3.0, 2.5, at=3, n_beads=6, mass=2.0, mass2=5.0, prefactor=1.5,
                        prefactor2=0.5, diameters=[1.0, 1.0, 1.0, 1.0, 2.0, 2.0])
    h = c.with_heavy_bead(side=side, mass_factor=100.0)
    assert h.n_beads == 7
    if side == "right":
        np.testing.assert_array_equal(h.masses, [2, 2, 2, 2, 5, 5, 500])
        np.testing.assert_array_equal(h.exponents, [3, 3, 3, 2.5, 2.5, 2.5])
        np.testing.assert_array_equal(h.prefactors, [1.5, 1.5, 1.5, 0.5, 0.5, 0.5])
        np.testing.assert_array_equal(h.diameters, [1, 1, 1, 1, 2, 2, 2])
    else:
        np.testing.assert_array_equal(h.masses, [200, 2, 2, 2, 2, 5, 5])
        np.testing.assert_array_equal(h.exponents, [3, 3, 3, 3, 2.5, 2.5])
        np.testing.assert_array_equal(h.prefactors, [1.5, 1.5, 1.5, 1.5, 0.5, 0.5])
        np.testing.assert_array_equal(h.diameters, [1, 1, 1, 1, 1, 2, 2])
    np.testing.assert_array_equal(h.precompression, np.zeros(6))
    np.testing.assert_array_equal(h.external_force, np.zeros(7))


# ------------------------------------------------------------------------ immutability
ARRAYS = ["masses", "exponents", "prefactors", "precompression", "external_force", "diameters"]


@pytest.mark.parametrize("name", ARRAYS)
def test_arrays_are_read_only(name):
    """Every array of a chain rejects item assignment."""
    c = Chain.uniform(4, 2.5, diameters=1.0)
    arr = getattr(c, name)
    with pytest.raises(ValueError, match="read-only"):
        arr[0] = 42.0
    assert getattr(c, name)[0] != 42.0


def test_chain_is_frozen_and_copies_its_input():
    """Attributes cannot be rebound, and mutating the caller's array leaves the chain intact."""
    masses = np.ones(4)
    c = Chain(masses=masses, exponents=2.5, prefactors=1.0)
    with pytest.raises(dataclasses.FrozenInstanceError):
        c.masses = np.full(4, 2.0)
    with pytest.raises(dataclasses.FrozenInstanceError):
        c.units = "SI"
    masses[0] = 99.0
    assert c.masses[0] == 1.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        Wall(2.5, 1.0).exponent = 3.0


def test_state_arrays_are_read_only():
    """State stores read-only copies too."""
    s = sim.striker(Chain.uniform(3, 2.5), 1.0)
    with pytest.raises(ValueError, match="read-only"):
        s.v[1] = 5.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.u = np.ones(3)


# ------------------------------------------------------------------------- bad input
def good_kwargs():
    return dict(masses=np.ones(4), exponents=np.full(3, 2.5), prefactors=np.ones(3),
                precompression=np.zeros(3), external_force=np.zeros(4), diameters=np.ones(4))


@pytest.mark.parametrize(("name", "length"), [("exponents", 4), ("prefactors", 2),
                                              ("precompression", 4), ("external_force", 3),
                                              ("diameters", 5), ("exponents", 0)])
def test_wrong_length_names_argument(name, length):
    """An array of the wrong length is rejected with its name in the message."""
    kw = good_kwargs()
    kw[name] = np.full(length, 1.5)
    with pytest.raises(ValueError, match=rf"^{name} must be a scalar or have"):
        Chain(**kw)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
@pytest.mark.parametrize("name", ARRAYS)
def test_non_finite_entry_names_argument(name, bad):
    """NaN or infinity in any array is rejected, naming the array."""
    kw = good_kwargs()
    arr = kw[name].copy()
    arr[1] = bad
    kw[name] = arr
    with pytest.raises(ValueError, match=rf"^{name} must be finite; entry 1"):
        Chain(**kw)


@pytest.mark.parametrize("name", ["masses", "prefactors", "diameters"])
@pytest.mark.parametrize("bad", [0.0, -1.0])
def test_non_positive_names_argument(name, bad):
    """Masses, prefactors and diameters must be > 0."""
    kw = good_kwargs()
    arr = kw[name].copy()
    arr[2] = bad
    kw[name] = arr
    with pytest.raises(ValueError, match=rf"^{name} must be > 0; entry 2"):
        Chain(**kw)


def test_builder_scalars_non_positive():
    """Builders reject a non-positive mass or prefactor, naming it."""
    with pytest.raises(ValueError, match="mass must be > 0"):
        Chain.uniform(5, 2.5, mass=0.0)
    with pytest.raises(ValueError, match="prefactors must be > 0"):
        Chain.uniform(5, 2.5, prefactor=-2.0)
    with pytest.raises(ValueError, match="mass_ratio must be > 0"):
        Chain.mass_interface(2.5, 0.0, at=2, n_beads=5)


@pytest.mark.parametrize("n", [1.0, 0.5, -2.5])
def test_exponent_at_most_one_rejected(n):
    """n <= 1 is not a repulsive contact law: rejected for contacts and for walls."""
    with pytest.raises(ValueError, match="exponents must be > 1"):
        Chain.uniform(5, n)
    with pytest.raises(ValueError, match=r"exponents must be > 1.*contact 2 has n"):
        Chain.interface(3.0, n, at=2, n_beads=6)
    with pytest.raises(ValueError, match="wall exponent must be > 1"):
        Wall(n, 1.0)
    with pytest.raises(ValueError, match="wall exponent must be > 1"):
        Chain.uniform(3, 2.5, right_wall=Wall(n, 1.0))


def test_wall_bad_values():
    """Wall prefactor must be > 0 and every wall value finite; a wall must be a sim.Wall."""
    with pytest.raises(ValueError, match="wall prefactor must be > 0"):
        Wall(2.5, 0.0)
    with pytest.raises(ValueError, match="wall precompression must be finite"):
        Wall(2.5, 1.0, precompression=np.nan)
    with pytest.raises(ValueError, match="wall exponent must be finite"):
        Wall(np.inf, 1.0)
    with pytest.raises(ValueError, match=r"left_wall must be a sim\.Wall"):
        Chain.uniform(3, 2.5, left_wall=(2.5, 1.0))


def test_fewer_than_two_beads():
    """N < 2 is rejected both through masses and through n_beads."""
    with pytest.raises(ValueError, match=r"masses must list at least 2 beads"):
        Chain(masses=[1.0], exponents=2.5, prefactors=1.0)
    with pytest.raises(ValueError, match=r"n_beads >= 2"):
        Chain.uniform(1, 2.5)
    with pytest.raises(ValueError, match=r"n_beads >= 2"):
        Chain.dimer(2.5, 3.0, n_beads=1)
    with pytest.raises(ValueError, match="n_beads must be an integer"):
        Chain.uniform(5.0, 2.5)


@pytest.mark.parametrize("at", [0, 9, 10, -1])
def test_interface_at_out_of_range(at):
    """interface needs 1 <= at <= n_beads - 2 (at least one contact on each side)."""
    with pytest.raises(ValueError, match=r"^at must satisfy"):
        Chain.interface(3.0, 2.5, at=at, n_beads=10)


def test_impurity_bad_range():
    """impurity: s must fit in the chain, and so must at .. at+s-1."""
    with pytest.raises(ValueError, match=r"^s must satisfy"):
        Chain.impurity(3.0, 2.5, at=0, n_beads=6, s=6)
    with pytest.raises(ValueError, match=r"^s must satisfy"):
        Chain.impurity(3.0, 2.5, at=0, n_beads=6, s=0)
    with pytest.raises(ValueError, match=r"^at must satisfy"):
        Chain.impurity(3.0, 2.5, at=4, n_beads=6, s=2)       # contacts 4, 5: only 0..4 exist


@pytest.mark.parametrize("q", [1.0, -1.0, 1.5, np.nan])
def test_tapered_q_out_of_range(q):
    """tapered: q outside (-1, 1) would make radii non-positive."""
    with pytest.raises(ValueError, match=r"^q must"):
        Chain.tapered(5, q, 4e-3, STEEL_Y, STEEL_SIGMA, STEEL_RHO)


@pytest.mark.parametrize("sigma", [1.0, 2.0])
def test_disordered_mass_sigma_too_large(sigma):
    """disordered: mass_sigma >= 1 could make masses non-positive."""
    with pytest.raises(ValueError, match=r"^mass_sigma must be < 1"):
        Chain.disordered(3.0, 0.1, seed=1, n_beads=50, mass_sigma=sigma)
    with pytest.raises(ValueError, match=r"^mass_sigma must be >= 0"):
        Chain.disordered(3.0, 0.1, seed=1, n_beads=50, mass_sigma=-0.1)


@pytest.mark.parametrize(("inside", "name"), [((-1, 3), "inside[0]"), ((0, 11), "inside[1]"),
                                              ((4, 4), "inside[1]"), ((10, 11), "inside[0]")])
def test_container_range_out_of_bounds(inside, name):
    """container: 0 <= start < stop <= n_beads."""
    with pytest.raises(ValueError, match="^" + re.escape(name) + " must satisfy"):
        Chain.container(10, 2.5, inside=inside, mass_ratio=0.5)


def test_spheres_bad_materials():
    """spheres/hertz_prefactor: non-positive radius or Young modulus, Poisson ratio out of range."""
    with pytest.raises(ValueError, match="radii must be > 0"):
        Chain.spheres([4e-3, -1e-3], STEEL_Y, STEEL_SIGMA, STEEL_RHO)
    with pytest.raises(ValueError, match="young must be > 0"):
        Chain.spheres([4e-3, 4e-3], [STEEL_Y, 0.0], STEEL_SIGMA, STEEL_RHO)
    with pytest.raises(ValueError, match="poisson must lie in"):
        Chain.spheres([4e-3, 4e-3], STEEL_Y, 0.5, STEEL_RHO)
    with pytest.raises(ValueError, match="density must be finite"):
        Chain.spheres([4e-3, 4e-3], STEEL_Y, STEEL_SIGMA, np.nan)


HUGE = 10**400  # a Python int beyond the float range: float(HUGE) raises OverflowError


@pytest.mark.parametrize(("make", "pattern"), [
    (lambda: sim.striker(Chain.uniform(5, 2.5), HUGE), r"^velocity must be a finite real number"),
    (lambda: Chain.uniform(5, 2.5, mass=HUGE), r"^mass must be a finite real number"),
    (lambda: Chain.uniform(5, HUGE), r"^exponents must hold finite real numbers"),
    (lambda: Chain.uniform(5, 2.5, precompression=[0, HUGE, 0, 0]),
     r"^precompression must hold finite real numbers; entry 1"),
    (lambda: Chain.impurity(3.0, 2.5, at=1, n_beads=5, mass=HUGE), r"^mass must be a finite"),
    (lambda: Chain.mass_interface(2.5, 2.0, at=2, n_beads=5, mass=HUGE), r"^mass must be a finite"),
    (lambda: Chain.interface(3.0, 2.5, at=2, n_beads=5, mass2=HUGE), r"^mass2 must be a finite"),
    (lambda: sim.State(u=[HUGE] * 3, v=[0] * 3), r"^u must hold finite real numbers; entry 0"),
    (lambda: sim.State(u=[0] * 3, v=[0, 0, HUGE]), r"^v must hold finite real numbers; entry 2"),
])
def test_huge_integers_name_argument(make, pattern):
    """Integers too large for a float raise ValueError naming the argument, not OverflowError."""
    with pytest.raises(ValueError, match=pattern) as info:
        make()
    assert len(str(info.value)) < 300                    # the 401 digits are not all printed


@pytest.mark.parametrize(("make", "pattern"), [
    (lambda: sim.striker(Chain.uniform(5, 2.5), 1j), r"^velocity must be a real number"),
    (lambda: Chain.uniform(5, 2.5, mass=1 + 0j), r"^mass must be a real number"),
    (lambda: Chain.uniform(5, 2.5 + 0j), r"^exponents must hold real numbers, not complex"),
    (lambda: Chain.uniform(5, 2.5, prefactor=np.ones(4, dtype=complex)),
     r"^prefactors must hold real numbers, not complex"),
    (lambda: Chain(masses=np.ones(4, dtype=complex), exponents=2.5, prefactors=1.0),
     r"^masses must hold real numbers, not complex"),
    (lambda: sim.State(u=[0, 1j, 0], v=[0] * 3), r"^u must hold real numbers, not complex"),
    (lambda: sim.State(u=[0] * 3, v=[0, 1j, HUGE]), r"^v must hold real numbers; entry 1 is 1j"),
])
def test_complex_numbers_name_argument(make, pattern):
    """Complex entries raise ValueError naming the argument (numpy would raise TypeError or
    silently drop the imaginary part)."""
    with pytest.raises(ValueError, match=pattern):
        make()


@pytest.mark.parametrize("masses", ["abc", "1.0", ["a", "b"], [[1.0, 2.0], [3.0]],
                                    [[1.0, 2.0], [3.0, 4.0]], {"a": 1}, [1.0, None, 1.0],
                                    [True, False], None, 2.0])
def test_chain_wrong_type_masses_names_masses(masses):
    """Strings, ragged or 2-D nesting, dicts, None and booleans as masses: ValueError naming
    masses (not numpy's message about strings or inhomogeneous shapes)."""
    with pytest.raises(ValueError, match=r"^masses must"):
        Chain(masses=masses, exponents=2.5, prefactors=1.0)


@pytest.mark.parametrize(("kwargs", "name"), [
    (dict(exponents=[[2.5, 3.0], [3.5, 4.0]]), "exponents"),
    (dict(exponents=(2.5, 3.0), masses=[[1.0, 2.0]]), "masses"),
    (dict(exponents=np.full((1, 1, 2), 3.0)), "exponents"),
])
def test_periodic_rejects_2d_patterns(kwargs, name):
    """periodic: a 2-D pattern is rejected, naming it, instead of being flattened."""
    with pytest.raises(ValueError, match=rf"^{name} must be a 1-D pattern"):
        Chain.periodic(10, **kwargs)


def test_periodic_pattern_checks():
    """periodic: empty or non-real patterns are rejected by name; a scalar is a 1-entry pattern."""
    with pytest.raises(ValueError, match=r"^exponents pattern must not be empty"):
        Chain.periodic(10, [])
    with pytest.raises(ValueError, match=r"^masses pattern must not be empty"):
        Chain.periodic(10, (2.5, 3.0), masses=())
    with pytest.raises(ValueError, match=r"^exponents must hold real numbers"):
        Chain.periodic(10, ("2.5", "3.0"))
    with pytest.raises(ValueError, match=r"^masses must hold finite real numbers"):
        Chain.periodic(10, (2.5, 3.0), masses=(1.0, HUGE))
    np.testing.assert_array_equal(Chain.periodic(4, 3.0).exponents, [3.0, 3.0, 3.0])


# ---------------------------------------------------------------------- initial states
def test_striker_state():
    """striker: one bead moving, all at rest and touching."""
    c = Chain.uniform(5, 2.5)
    s = sim.striker(c, 0.3)
    np.testing.assert_array_equal(s.u, np.zeros(5))
    np.testing.assert_array_equal(s.v, [0.3, 0, 0, 0, 0])
    s2 = sim.striker(c, -2.0, bead=3)
    np.testing.assert_array_equal(s2.v, [0, 0, 0, -2.0, 0])
    assert s.n_beads == 5 and s.check(c) is s
    with pytest.raises(ValueError, match=r"^bead must satisfy"):
        sim.striker(c, 1.0, bead=5)
    with pytest.raises(ValueError, match=r"^velocity must be finite"):
        sim.striker(c, np.nan)


def test_rectangular_pulse_state():
    """rectangular_pulse: beads first..first+length-1 share the velocity."""
    c = Chain.uniform(8, 2.5)
    s = sim.rectangular_pulse(c, 0.5, length=3, first=2)
    np.testing.assert_array_equal(s.v, [0, 0, 0.5, 0.5, 0.5, 0, 0, 0])
    np.testing.assert_array_equal(s.u, np.zeros(8))
    np.testing.assert_array_equal(sim.rectangular_pulse(c, 1.0, length=8).v, np.ones(8))
    with pytest.raises(ValueError, match=r"^first must satisfy"):
        sim.rectangular_pulse(c, 0.5, length=3, first=6)
    with pytest.raises(ValueError, match=r"^length must satisfy"):
        sim.rectangular_pulse(c, 0.5, length=0)


def test_two_strikers_state():
    """two_strikers: bead 0 moves right, bead N-1 left; speeds are positive numbers."""
    c = Chain.uniform(6, 2.5)
    np.testing.assert_array_equal(sim.two_strikers(c, 1.0).v, [1, 0, 0, 0, 0, -1])
    np.testing.assert_array_equal(sim.two_strikers(c, 1.0, 0.25).v, [1, 0, 0, 0, 0, -0.25])
    np.testing.assert_array_equal(sim.two_strikers(c, 1.0).u, np.zeros(6))


@pytest.mark.parametrize(("args", "name"), [((-1.0,), "velocity"), ((0.0,), "velocity"),
                                            ((-1.0, 1.0), "velocity"), ((1.0, -0.5), "velocity_right"),
                                            ((1.0, 0.0), "velocity_right")])
def test_two_strikers_speeds_must_be_positive(args, name):
    """two_strikers takes speeds (directions are fixed): a speed <= 0 is rejected by name."""
    with pytest.raises(ValueError, match=rf"^{name} must be > 0"):
        sim.two_strikers(Chain.uniform(6, 2.5), *args)


def test_state_validation():
    """State rejects NaN/inf naming u or v, mismatched lengths, and non-1D displacements."""
    with pytest.raises(ValueError, match=r"^u must be finite"):
        sim.State([0.0, np.nan, 0.0], [0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match=r"^v must be finite"):
        sim.State([0.0, 0.0, 0.0], [0.0, 0.0, np.inf])
    with pytest.raises(ValueError, match=r"^v must be a scalar or have 3 entries"):
        sim.State([0.0, 0.0, 0.0], [0.0, 0.0])
    with pytest.raises(ValueError, match=r"^u must be a 1D array"):
        sim.State(np.zeros((2, 2)), np.zeros(4))
    s = sim.State([0.0, 1.0], [2.0, 3.0])
    np.testing.assert_array_equal(s.u, [0.0, 1.0])
    np.testing.assert_array_equal(s.v, [2.0, 3.0])
    np.testing.assert_array_equal(sim.State.at_rest(Chain.uniform(3, 2.5)).v, np.zeros(3))


# ------------------------------------------------------------------ simulate arguments
@pytest.fixture
def scene():
    c = Chain.uniform(5, 2.5)
    return c, sim.striker(c, 1.0)


def test_simulate_state_of_other_chain(scene):
    """A state with the wrong number of beads is rejected, saying how many beads each has."""
    c, _ = scene
    with pytest.raises(ValueError, match="state has 6 beads but the chain has 5"):
        sim.simulate(c, sim.striker(Chain.uniform(6, 2.5), 1.0), t_end=1.0)


@pytest.mark.parametrize(("kwargs", "pattern"), [
    (dict(t_end=0.0), r"^t_end must be > 0"),
    (dict(t_end=-1.0), r"^t_end must be > 0"),
    (dict(t_end=np.nan), r"^t_end must be finite"),
    (dict(t_end=1.0, rtol=0.0), r"^rtol must be > 0"),
    (dict(t_end=1.0, rtol=-1e-9), r"^rtol must be > 0"),
    (dict(t_end=1.0, rtol=1.0), r"^rtol must be < 1"),
    (dict(t_end=1.0, atol=0.0), r"^atol must be > 0"),
    (dict(t_end=1.0, atol=-1e-12), r"^atol must be > 0"),
    (dict(t_end=1.0, method="Euler"), r"^method must be one of"),
    (dict(t_end=1.0, keep="bogus"), r"^keep must be one of"),
    (dict(), r"give t_end .* or stop"),
    (dict(t_end=1.0, scales="SI"), r"^scales must be"),
    (dict(t_end=1.0, max_steps=0), r"^max_steps must be"),
])
def test_simulate_bad_arguments(scene, kwargs, pattern):
    """simulate rejects bad options before integrating, naming the option."""
    c, s = scene
    with pytest.raises(ValueError, match=pattern):
        sim.simulate(c, s, **kwargs)


def test_simulate_rejects_non_chain(scene):
    """simulate checks the types of chain and state."""
    c, s = scene
    with pytest.raises(ValueError, match=r"^chain must be a sim\.Chain"):
        sim.simulate("chain", s, t_end=1.0)
    with pytest.raises(ValueError, match=r"^state must be a sim\.State"):
        sim.simulate(c, np.zeros(5), t_end=1.0)
