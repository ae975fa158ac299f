"""The event-driven active window: integrate only the beads where something happens.

A fixed-step scheme advances the beads ``[lo, hi)`` of the window; every other bead coasts,
exactly, at its constant velocity: beads ahead of a pulse sit at rest, and beads behind it
that have been thrown off fly freely. A coasting bead is left out only while its contacts are
force-free, so leaving it out changes nothing. Coasting coordinates are brought up to date
lazily (each relative coordinate remembers when it was last current, ``since``), so a step
costs O(window), not O(N).

The window's rules, checked before every step of size ``h`` (compressions in scaled units,
where the striker's natural overlap is one):

- **grow** at an edge when the edge contact (window bead against coasting bead) would exceed
  the threshold within ``2 h`` at its present rate: the front of a pulse, whose tail decays
  faster than exponentially, is taken in a bead at a time as it arrives;
- **wake**: two coasting beads (or a coasting end bead and a wall) on a collision course
  are scheduled when released, since their velocities are constant (a min-tree of closing
  times finds the next in O(log N)): the window grows to take them in ``2 h`` before they
  touch. A *gentle* collision, whose peak overlap ``(mu w**2 / 2a)**(1/n)`` at approach speed
  ``w`` stays below ``GENTLE_OVERLAP`` (1e-6), is taken instead as instantaneous and
  elastic: its outcome is the exact two-body result and only its timing is off, by less
  than its duration, so gaps are off by less than that overlap. Approach speeds below
  ``ROUNDING_SPEED`` (1e-12) are not scheduled at all: they are the rounding residue of
  beads left at rest behind a pulse (tens of thousands of such "collisions" in a 1000-bead
  traversal, whose number grows with the trail);
- **release** the last bead at an edge when the contact between it and the window stays
  below the threshold for ``8 h`` at its present rate (the hysteresis keeps a bead from
  leaving and returning every step). The window keeps at least two beads.

The threshold is the overlap at which a contact's force is ``1e-12`` of the scale force (for
Hertz, ``1e-8``): what is left out is far below any tolerance, while the super-exponential
front makes the window only a few beads wider than the pulse. A window that reaches the whole
chain (a precompressed chain, colliding pulses) simply is the full chain.

The same kernel runs the full chain with the window fixed at ``[0, N)``: one step loop for
both, which also runs many steps per call when no observer needs each step
(:meth:`WindowedStepper.advance`).

Measured (Blanes-Moan, dt = 1/20 of the bead transit, steel Hertz chain struck at 0.11 m/s):
the window averages 9 beads for N = 1000 and for N = 10 000 alike, and agrees with the full
chain to 2.5e-10 of the striker speed in every velocity (tests/test_window.py). A single
window is kept, so trailing collisions in a disordered chain widen it to about half the
chain; it then costs no more than the full chain.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba
import numpy as np

from sim._kernel_cache import compile_notice
from sim.compiled import Kernel, bead_motion, crossing_segments, drift_first, splitting_step, window_energy

#: Contact force (relative to the scale force) below which a contact counts as force-free.
FORCE_FREE = 1e-12
#: Steps ahead over which an edge contact must stay force-free before its bead is released,
#: and within which a contact about to carry force makes the window grow.
RELEASE_STEPS = 8.0
#: Approach speed (scaled: the striker's is one) below which two coasting beads are not
#: scheduled to collide: the rounding residue of beads left at rest behind a pulse. Such a
#: pair may drift into an overlap of at most this speed times the time elapsed.
ROUNDING_SPEED = 1e-12
#: Peak overlap (scaled) below which a collision between coasting beads is taken as
#: instantaneous and elastic (:func:`_bounce`).
GENTLE_OVERLAP = 1e-6
GROW_STEPS = 2.0

#: Paced steps (:func:`_pace`): the step takes the values ``dt 2**(k / PACE_LEVELS)`` for an
#: integer ``k`` in ``[-PACE_RANGE, PACE_RANGE]``, and the lowest level is remembered over two
#: blocks of ``PACE_BLOCK`` steps, so that the step grows only once a stiffer contact has
#: been gone for a whole block, and shrinks at once.
PACE_LEVELS = 4
PACE_RANGE = 10 * PACE_LEVELS   # 2**10 either way of dt
PACE_BLOCK = 64

# indices into the float state and the integer state of the compiled loop
_T, _KE_OUT, _WORST, _LAST, _KE_PEAK, _BEAD_STEPS, _H, _REFINED_BEAD_STEPS = range(8)
(_LO, _HI, _HAVE_FORCE, _N_FEV, _N_REFINED, _N_FEV_OUT, _WIDEST, _BOUNCES, _BLOCK,
 _LEVEL, _LEVEL_NOW, _LEVEL_BEFORE) = range(12)
# the flags of :func:`advance`
REACHED, PAUSED, NON_FINITE, BLEW_UP = range(4)


class Loop(NamedTuple):
    """The compiled loop's state (:class:`WindowedStepper`), advanced in place."""

    z: np.ndarray          #: (2N+1,) the interleaved state of :mod:`sim.model`
    since: np.ndarray      #: (N+1,) when each relative coordinate was last current
    tree: np.ndarray       #: the min-tree of the coasting coordinates' closing times
    fs: np.ndarray         #: float counters and the time, indexed by ``_T, _KE_OUT, ...``
    ist: np.ndarray        #: int counters and the window, indexed by ``_LO, _HI, ...``
    params: np.ndarray     #: threshold, e0, e_in, blow-up limit, has external forces
    saved: np.ndarray      #: (2N+1,) the state before the step, for a retake
    segments: np.ndarray   #: (N, 2) the parts of a retake
    levels: np.ndarray     #: (N+1,) the contacts' and walls' pace levels


class Model(NamedTuple):
    """The chain as the kernels take it (:class:`sim.compiled.Kernel`), and its force buffers."""

    chain: tuple           #: ``Kernel.chain``
    masses: np.ndarray
    exponents: np.ndarray
    prefactors: np.ndarray
    force: np.ndarray      #: (N-1,) the contact forces last evaluated
    wall_force: np.ndarray  #: (2,) the wall forces last evaluated


class Scheme(NamedTuple):
    """A kick/drift composition: ``kinds`` (0 kick, 1 drift, alternating) and their ``coefs``
    (of the step); ``drift_first``, :func:`sim.compiled.drift_first` of the kinds (its type
    selects the compiled step)."""

    kinds: np.ndarray
    coefs: np.ndarray
    drift_first: bool | None

    @classmethod
    def of(cls, kinds, coefs):
        """The composition of ``kinds`` and ``coefs``, checked (:func:`sim.compiled.drift_first`)."""
        return cls(kinds, coefs, drift_first(kinds))


class Probe(NamedTuple):
    """Beads read at every step end (:func:`advance`)."""

    beads: np.ndarray      #: (B,) the beads
    out: np.ndarray        #: (max_steps, 1 + 3 B) receives ``t, v_b..., a_b..., jerk_b...``


@numba.njit(cache=True, _nrt=False)
def _rate(z, p, n_beads):
    """d q_p / dt: ``v_0`` for ``u_0``, ``v_{N-1}`` for ``u_{N-1}``, else ``v_{p-1} - v_p``."""
    if p == 0:
        return z[1]
    if p == n_beads:
        return z[2 * n_beads - 1]
    return z[2 * p - 1] - z[2 * p + 1]


@numba.njit(cache=True, _nrt=False)
def _coast(z, since, p, t, n_beads):
    z[2 * p] += _rate(z, p, n_beads) * (t - since[p])
    since[p] = t


@numba.njit(cache=True, _nrt=False)
def _closing_time(z, since, p, t, threshold, delta, wall, n_beads):
    """When the contact (or wall contact) of coasting coordinate ``p`` closes; inf if never."""
    r = _rate(z, p, n_beads)
    q = z[2 * p] + r * (t - since[p])
    if p == 0:
        if wall[0] == 0.0:
            return np.inf
        c, r = wall[3] - q, -r
    elif p == n_beads:
        if wall[4] == 0.0:
            return np.inf
        c = wall[7] + q
    else:
        c = delta[p - 1] + q
    if r <= ROUNDING_SPEED:
        return np.inf
    return t + max(-c, 0.0) / r


# The closing times of the coasting coordinates live in a binary min-tree (leaves: one per
# coordinate, inf inside the window), so the next collision is found and updated in O(log N)
# however long the chain.
@numba.njit(cache=True, _nrt=False)
def _set_wake(tree, p, value):
    i = tree.shape[0] // 2 + p
    tree[i] = value
    i //= 2
    while i >= 1:
        tree[i] = min(tree[2 * i], tree[2 * i + 1])
        i //= 2


@numba.njit(cache=True, _nrt=False)
def _next_wake(tree):
    """``(time, coordinate)`` of the earliest scheduled closing."""
    leaves = tree.shape[0] // 2
    i = 1
    while i < leaves:
        i = 2 * i if tree[2 * i] <= tree[2 * i + 1] else 2 * i + 1
    return tree[1], i - leaves


@numba.njit(cache=True, _nrt=False)
def _schedule(z, since, p, t, threshold, delta, wall, n_beads, tree):
    _set_wake(tree, p, _closing_time(z, since, p, t, threshold, delta, wall, n_beads))


@numba.njit(cache=True, _nrt=False)
def _schedule_coasting(z, since, t, threshold, delta, wall, n_beads, tree, lo, hi):
    """Schedule every coordinate outside the window ``[lo, hi]``: the leaves, then the tree
    built bottom-up in O(N)."""
    leaves = tree.shape[0] // 2
    for p in range(n_beads + 1):
        inside = lo <= p <= hi
        tree[leaves + p] = np.inf if inside else _closing_time(z, since, p, t, threshold, delta,
                                                               wall, n_beads)
    for i in range(leaves - 1, 0, -1):
        tree[i] = min(tree[2 * i], tree[2 * i + 1])


@numba.njit(cache=True, _nrt=False)
def _gentle(z, p, masses, exponents, prefactors, wall, n_beads):
    """Whether the collision at coordinate ``p`` is gentle: its peak overlap, from
    ``mu w**2 / 2 = a overlap**n`` at approach speed ``w``, stays below GENTLE_OVERLAP."""
    if p == 0:
        n, a, mu, w = wall[1] + 1.0, wall[2] / (wall[1] + 1.0), masses[0], -z[1]
    elif p == n_beads:
        n, a, mu, w = wall[5] + 1.0, wall[6] / (wall[5] + 1.0), masses[n_beads - 1], \
            z[2 * n_beads - 1]
    else:
        i, j = p - 1, p
        n, a = exponents[i], prefactors[i]
        mu = masses[i] * masses[j] / (masses[i] + masses[j])
        w = z[2 * i + 1] - z[2 * j + 1]
    return 0.5 * mu * w * w <= a * math.pow(GENTLE_OVERLAP, n)


@numba.njit(cache=True, _nrt=False)
def _bounce(z, since, p, t_contact, lo, hi, masses, n_beads, fs):
    """The elastic two-body collision at coordinate ``p`` (or off a wall), at ``t_contact``.

    The coasting coordinates of both beads are brought to the contact time first, so they
    move on from there with the new velocities.
    """
    for k in range(max(p - 1, 0), min(p + 1, n_beads) + 1):
        if k < lo or k > hi:
            _coast(z, since, k, t_contact, n_beads)
    if p == 0:
        z[1] = -z[1]
    elif p == n_beads:
        z[2 * n_beads - 1] = -z[2 * n_beads - 1]
    else:
        i, j = p - 1, p
        before = _kinetic(z, masses, i) + _kinetic(z, masses, j)
        w = z[2 * i + 1] - z[2 * j + 1]
        total = masses[i] + masses[j]
        z[2 * i + 1] -= 2.0 * masses[j] / total * w
        z[2 * j + 1] += 2.0 * masses[i] / total * w
        fs[_KE_OUT] += _kinetic(z, masses, i) + _kinetic(z, masses, j) - before


@numba.njit(cache=True, _nrt=False)
def _kinetic(z, masses, j):
    v = z[2 * j + 1]
    return 0.5 * masses[j] * v * v


@numba.njit(cache=True, _nrt=False)
def _predicted(c, r, horizon):
    return c + horizon * max(r, 0.0)


@numba.njit(cache=True, _nrt=False)
def _update_window(loop, model, t, h):
    """Grow, wake and release (module docstring) before a step of size ``h`` at time ``t``."""
    z, since, tree, fs, ist, params = loop.z, loop.since, loop.tree, loop.fs, loop.ist, loop.params
    masses, exponents, prefactors = model.masses, model.exponents, model.prefactors
    delta, wall = model.chain[0], model.chain[6]
    threshold = params[0]
    n_beads = masses.shape[0]
    lo, hi = ist[_LO], ist[_HI]
    old_lo, old_hi = lo, hi
    grow, release = GROW_STEPS * h, RELEASE_STEPS * h
    # collisions between coasting beads due within the next steps
    while t + grow >= tree[1]:   # the root is the earliest closing: descend only when due
        t_wake, p = _next_wake(tree)
        if _gentle(z, p, masses, exponents, prefactors, wall, n_beads):
            _bounce(z, since, p, t_wake, lo, hi, masses, n_beads, fs)
            ist[_BOUNCES] += 1
            for k in range(max(p - 1, 0), min(p + 1, n_beads) + 1):
                if k < lo or k > hi:
                    _schedule(z, since, k, t_wake, threshold, delta, wall, n_beads, tree)
        elif p < lo:
            new_lo = max(p - 1, 0)
            for k in range(new_lo, lo):
                _coast(z, since, k, t, n_beads)
                _set_wake(tree, k, np.inf)
                fs[_KE_OUT] -= _kinetic(z, masses, k)
            lo = new_lo
        else:
            new_hi = min(p + 1, n_beads)
            for k in range(hi + 1, new_hi + 1):
                _coast(z, since, k, t, n_beads)
                _set_wake(tree, k, np.inf)
            for j in range(hi, new_hi):
                fs[_KE_OUT] -= _kinetic(z, masses, j)
            hi = new_hi
    # edges: a contact between a window bead and a coasting one about to carry force
    while hi < n_beads and _predicted(delta[hi - 1] + z[2 * hi], _rate(z, hi, n_beads),
                                      grow) > threshold:
        _coast(z, since, hi + 1, t, n_beads)
        _set_wake(tree, hi + 1, np.inf)
        fs[_KE_OUT] -= _kinetic(z, masses, hi)
        hi += 1
    while lo > 0 and _predicted(delta[lo - 1] + z[2 * lo], _rate(z, lo, n_beads),
                                grow) > threshold:
        lo -= 1
        _coast(z, since, lo, t, n_beads)
        _set_wake(tree, lo, np.inf)
        fs[_KE_OUT] -= _kinetic(z, masses, lo)
    if lo == old_lo and hi == old_hi:
        # release only a window that did not have to grow for this step
        while hi - lo > 2:
            c = delta[lo] + z[2 * lo + 2]
            free = _predicted(c, _rate(z, lo + 1, n_beads), release) <= threshold
            if lo == 0 and wall[0] != 0.0:
                free = free and _predicted(wall[3] - z[0], -z[1], release) <= threshold
            if not free:
                break
            since[lo] = t
            fs[_KE_OUT] += _kinetic(z, masses, lo)
            _schedule(z, since, lo, t, threshold, delta, wall, n_beads, tree)
            lo += 1
        while hi - lo > 2:
            c = delta[hi - 2] + z[2 * hi - 2]
            free = _predicted(c, _rate(z, hi - 1, n_beads), release) <= threshold
            if hi == n_beads and wall[4] != 0.0:
                free = free and _predicted(wall[7] + z[2 * n_beads], z[2 * n_beads - 1],
                                           release) <= threshold
            if not free:
                break
            since[hi] = t
            fs[_KE_OUT] += _kinetic(z, masses, hi - 1)
            _schedule(z, since, hi, t, threshold, delta, wall, n_beads, tree)
            hi -= 1
    if lo != old_lo or hi != old_hi:
        ist[_LO], ist[_HI] = lo, hi
        ist[_HAVE_FORCE] = 0   # the forces of the new window's contacts are not evaluated
        ist[_WIDEST] = max(ist[_WIDEST], hi - lo)


@numba.njit(cache=True, _nrt=False)
def _paced_level(z, lo, hi, h, delta, wall, levels, n_beads):
    """The lowest pace level (:func:`_pace`) among the window's contacts that carry force or
    will within ``2 h`` at their present rate (walls included); ``PACE_RANGE + 1`` if none."""
    level = PACE_RANGE + 1
    horizon = GROW_STEPS * h
    for i in range(lo, hi - 1):
        if _predicted(delta[i] + z[2 * i + 2], z[2 * i + 1] - z[2 * i + 3], horizon) > 0.0:
            level = min(level, levels[i])
    if lo == 0 and wall[0] != 0.0 and _predicted(wall[3] - z[0], -z[1], horizon) > 0.0:
        level = min(level, levels[n_beads - 1])
    if hi == n_beads and wall[4] != 0.0 and _predicted(
            wall[7] + z[2 * n_beads], z[2 * n_beads - 1], horizon) > 0.0:
        level = min(level, levels[n_beads])
    return level


@numba.njit(cache=True, _nrt=False)
def _pace(fs, ist, level, dt):
    """Set the next step of a paced run: ``dt 2**(k / PACE_LEVELS)``, ``k`` the lowest level
    seen over the last one to two blocks of ``PACE_BLOCK`` steps (a contact's level is its
    period's, at the scene's force, against the first collision's, :class:`WindowedStepper`)."""
    ist[_LEVEL_NOW] = min(ist[_LEVEL_NOW], level)
    ist[_BLOCK] += 1
    if ist[_BLOCK] >= PACE_BLOCK:
        ist[_LEVEL_BEFORE] = ist[_LEVEL_NOW]
        ist[_LEVEL_NOW] = PACE_RANGE + 1
        ist[_BLOCK] = 0
    remembered = min(ist[_LEVEL_NOW], ist[_LEVEL_BEFORE])
    if remembered > PACE_RANGE or remembered == ist[_LEVEL]:   # nothing pushes, or no change
        return
    ist[_LEVEL] = remembered
    fs[_H] = dt * 2.0 ** (remembered / PACE_LEVELS)


@numba.njit(cache=True, _nrt=False)
def _substeps(z, saved, a, b, h, substeps, scheme, model, fs):
    """The beads ``[a, b)`` brought back to ``saved`` and taken ``substeps`` steps of ``h``;
    returns the force evaluations."""
    delta, nm1, na, law, inv_m, w_ext, wall = model.chain
    force, wall_force = model.force, model.wall_force
    for k in range(np.uint64(2 * a), np.uint64(2 * b + 1)):
        z[k] = saved[k]
    have, evaluations = a < 0, 0   # False, a run-time value: a literal would compile the step again
    for _ in range(substeps):
        have, used = splitting_step(z, a, b, h, scheme.kinds, scheme.coefs, scheme.drift_first,
                                    delta, nm1, na, law, inv_m, w_ext, wall, force, wall_force,
                                    have)
        evaluations += used
    fs[_REFINED_BEAD_STEPS] += (b - a) * substeps
    return evaluations


@numba.njit(cache=True, _nrt=False)
def _retake(loop, model, scheme, count, lo, hi, step, substeps):
    """Retake the step's parts ``loop.segments[:count]`` (:func:`sim.compiled.crossing_segments`)
    from ``loop.saved``, each in ``substeps`` sub-steps; the whole window instead if a sub-stepped
    part closed a contact at its edge (the part was then not alone). Returns the force
    evaluations, one part's: a step retaken in parts counts its sub-steps once.

    The forces and wall forces left are those at the new state, as after the step itself.
    """
    z, saved, segments, fs = loop.z, loop.saved, loop.segments, loop.fs
    wall_force = model.wall_force
    delta, inv_m = model.chain[0], model.chain[4]
    n_beads = inv_m.shape[0]
    h = step / substeps
    left_wall, right_wall = wall_force[0], wall_force[1]
    evaluations = 0
    alone = True
    for s in range(count):
        a, b = segments[s, 0], segments[s, 1]
        used = _substeps(z, saved, a, b, h, substeps, scheme, model, fs)
        evaluations += used if s == 0 else 0
        # a part's pass sets the wall forces of the ends it does not reach to zero
        left_wall = wall_force[0] if a == 0 else left_wall
        right_wall = wall_force[1] if b == n_beads else right_wall
        alone = alone and (a == lo or delta[a - 1] + z[2 * a] <= 0.0) and (
            b == hi or delta[b - 1] + z[2 * b] <= 0.0)
    wall_force[0], wall_force[1] = left_wall, right_wall
    if not alone:
        evaluations += _substeps(z, saved, lo, hi, h, substeps, scheme, model, fs)
    return evaluations


@numba.njit(cache=True, _nrt=False)
def advance(loop, model, scheme, t_stop, max_steps, dt, moving, substeps, levels, probe):
    """Take up to ``max_steps`` steps of size ``dt`` (the last one landing on ``t_stop``).

    ``loop`` (:class:`Loop`) is the loop's state, advanced in place; ``model``
    (:class:`Model`) the chain and the force buffers; ``scheme`` (:class:`Scheme`) the
    kick/drift composition. ``params = [threshold, e0, e_in, blow-up limit, has external
    forces]``.

    Four parts of the loop are optional, each ``None`` when a run does without it, and the
    loop is then compiled without it (numba leaves out a branch on an argument that is None,
    so a run compiles only what it uses):

    - ``moving``, ``loop.tree``: the window moves (module docstring), else it stays put;
    - ``substeps`` (> 1): the sub-steps of a step retaken at a contact crossing;
    - ``levels``, ``loop.levels``: the steps are paced by the contacts' levels (N + 1: the
      contacts, then the left and right walls; :func:`_pace`), ``fs[_H]`` being the step now;
    - ``probe`` (:class:`Probe`): beads read at every step end.

    After every step the window's energy (plus the coasting beads' constant kinetic energy) is
    compared with ``e0``; a non-finite energy or an error above the blow-up limit (relative to
    the energy ``e_in`` at the start, or to the peak kinetic energy when there is none) stops the loop.

    Returns ``(steps taken, flag)``, flag one of REACHED, PAUSED (``max_steps`` taken),
    NON_FINITE, BLEW_UP.
    """
    z, fs, ist, params, saved, segments = (loop.z, loop.fs, loop.ist, loop.params, loop.saved,
                                           loop.segments)
    kchain, masses, exponents = model.chain, model.masses, model.exponents
    force, wall_force = model.force, model.wall_force
    kinds, coefs = scheme.kinds, scheme.coefs
    e0, e_in, blow_up = params[1], params[2], params[3]
    n_beads = masses.shape[0]
    delta, nm1, na, law, inv_m, w_ext, wall = kchain
    external = params[4] != 0.0
    done = 0
    while done < max_steps:
        t = fs[_T]
        remaining = t_stop - t
        if remaining <= 0.0:
            return done, REACHED
        h = dt
        if levels is not None:
            h = fs[_H]
        last = remaining <= h * (1.0 + 1e-9)
        step = remaining if last else h
        if moving is not None:
            _update_window(loop, model, t, h)
        lo, hi = ist[_LO], ist[_HI]
        have = ist[_HAVE_FORCE] != 0
        if substeps is not None:
            for k in range(np.uint64(2 * lo), np.uint64(2 * hi + 1)):
                saved[k] = z[k]
        have, evaluations = splitting_step(z, lo, hi, step, kinds, coefs, scheme.drift_first,
                                           delta, nm1, na, law, inv_m, w_ext, wall, force,
                                           wall_force, have)
        ist[_N_FEV] += evaluations
        if substeps is not None:
            # the force law is not smooth where a contact opens or closes: retake the parts
            # of the window around such contacts in sub-steps, which is where a fixed step
            # loses most of its accuracy
            count = crossing_segments(saved, z, lo, hi, delta, w_ext, wall, step, segments)
            if count:
                ist[_N_REFINED] += 1
                ist[_N_FEV] += _retake(loop, model, scheme, count, lo, hi, step, substeps)
        fs[_T] = t_stop if last else t + step
        kinetic, potential, evaluations = window_energy(z, lo, hi, delta, nm1, na, law,
                                                        wall, masses, exponents, force, have,
                                                        wall_force, w_ext, external)
        ist[_N_FEV_OUT] += evaluations
        ist[_HAVE_FORCE] = 1
        if levels is not None:
            _pace(fs, ist, _paced_level(z, lo, hi, h, delta, wall, levels, n_beads), dt)
        kinetic += fs[_KE_OUT]
        deviation = kinetic + potential - e0
        fs[_KE_PEAK] = max(fs[_KE_PEAK], kinetic)
        fs[_LAST] = deviation
        size = abs(deviation) if np.isfinite(deviation) else np.inf
        fs[_WORST] = max(fs[_WORST], size)
        fs[_BEAD_STEPS] += hi - lo
        if probe is not None:
            _read_probe(probe, done, fs[_T], z, lo, hi, kchain)
        done += 1
        if size == np.inf:
            return done, NON_FINITE
        scale = max(e_in, fs[_KE_PEAK]) if e_in > 0.0 else max(fs[_KE_PEAK], abs(e0))
        if scale > 0.0 and size > blow_up * scale:
            return done, BLEW_UP
        if last:
            return done, REACHED
    return done, PAUSED


@numba.njit(cache=True, _nrt=False)
def _read_probe(probe, row, t, z, lo, hi, kchain):
    """Row ``row`` of ``probe.out``: ``t``, then the probe beads' velocities, accelerations and
    jerks (:func:`sim.compiled.bead_motion`)."""
    out, beads = probe.out[row], probe.beads
    n_probe = beads.shape[0]
    out[0] = t
    for k in range(n_probe):
        b = beads[k]
        out[1 + k] = z[2 * b + 1]
        out[1 + n_probe + k], out[1 + 2 * n_probe + k] = bead_motion(z, b, lo, hi, kchain)


@numba.njit(cache=True, _nrt=False)
def _materialize(z, since, fs, ist, n_beads):
    t, lo, hi = fs[_T], ist[_LO], ist[_HI]
    for p in range(lo):
        _coast(z, since, p, t, n_beads)
    for p in range(hi + 1, n_beads + 1):
        _coast(z, since, p, t, n_beads)


#: The loops called (or loaded) in this process, by law and parts (:meth:`WindowedStepper.advance`).
_LOADED: set = set()
_PART_NAMES = ("a moving window", "contact sub-steps", "paced steps", "probes",
               "a drift first")


def force_free_overlap(kernel: Kernel) -> float:
    """The overlap below which every contact's force is under :data:`FORCE_FREE` (scaled)."""
    n, na = kernel.exponents, kernel.exponents * kernel.prefactors
    if n.size == 0:
        return 0.0
    return float(np.min((FORCE_FREE / na) ** (1.0 / (n - 1.0))))


def _reading(state, index, kind, doc):
    """A read-only property: entry ``index`` of the loop's ``state`` array ("fs" or "ist") as
    ``kind``."""
    return property(lambda self: kind(getattr(self, state)[index]), doc=doc)


class WindowedStepper:
    """The state of the compiled step loop: the chain, the window and the counters.

    Parameters
    ----------
    kernel : Kernel
        The compiled view of the (scaled) chain.
    z : ndarray, shape (2N+1,)
        Initial state; advanced in place.
    t0 : float
        Start time (scaled).
    window : bool
        Move the window (else it stays the whole chain).
    """

    def __init__(self, kernel: Kernel, z, t0, *, window):
        self.kernel = kernel
        n = kernel.n_beads
        self.z = z
        self.since = np.full(n + 1, float(t0))
        self.saved = np.empty_like(z)
        self.segments = np.empty((n, 2), dtype=np.int64)
        self.fs = np.zeros(8)
        self.fs[_T] = t0
        self.ist = np.zeros(12, dtype=np.int64)
        self.window = bool(window)
        self.paced = False
        self.tree = np.full(2 * 2 ** int(np.ceil(np.log2(n + 1))), np.inf)
        self.params = np.array([force_free_overlap(kernel), 0.0, 0.0, np.inf,
                                float(np.any(kernel.chain[5] != 0.0))])
        self.levels = np.zeros(n + 1, dtype=np.int64)
        self.loop = Loop(z, self.since, self.tree, self.fs, self.ist, self.params, self.saved,
                         self.segments, self.levels)
        self.model = Model(kernel.chain, kernel.masses, kernel.exponents, kernel.prefactors,
                           kernel.force, kernel.wall_force)
        lo, hi = (self._initial_window() if window else (0, n))
        self.ist[_LO], self.ist[_HI], self.ist[_WIDEST] = lo, hi, hi - lo
        v = z[1:2 * n:2]
        outside = np.r_[0:lo, hi:n]
        self.fs[_KE_OUT] = float(np.sum(0.5 * kernel.masses[outside] * v[outside] ** 2))
        if window:
            _schedule_coasting(z, self.since, float(t0), self.params[0], kernel.delta,
                               kernel.chain[6], n, self.tree, lo, hi)

    def _initial_window(self):
        """The beads that move or carry force, with one neighbour on each side."""
        n, z, threshold = self.kernel.n_beads, self.z, self.params[0]
        busy = z[1:2 * n:2] != 0
        loaded = self.kernel.delta + z[2:2 * n:2] > threshold
        busy[:-1] |= loaded
        busy[1:] |= loaded
        wall = self.kernel.chain[6]
        busy[0] |= wall[0] != 0 and wall[3] - z[0] > threshold
        busy[-1] |= wall[4] != 0 and wall[7] + z[2 * n] > threshold
        if not busy.any():
            return 0, min(2, n)
        first, last = np.flatnonzero(busy)[[0, -1]]
        lo, hi = max(first - 1, 0), min(last + 2, n)
        if hi - lo < 2:
            lo, hi = (0, 2) if lo == 0 else (hi - 2, hi)
        return int(lo), int(hi)

    def set_pace(self, periods, reference, dt):
        """Pace the steps (:func:`_pace`).

        Parameters
        ----------
        periods : ndarray, shape (N + 1,)
            Each contact's period at the scene's largest force (the N - 1 contacts, then the
            left and right walls; inf where there is none), :func:`sim.guards.contact_periods`.
        reference : float
            The period at which the step is ``dt`` (same units as ``periods``).
        dt : float
            The step there (scaled).
        """
        # a contact of any finite period has a level in the range; "none" (PACE_RANGE + 1)
        # marks the walls a chain does not have
        levels = np.floor(PACE_LEVELS * np.log2(periods / reference))
        self.levels[:] = np.where(np.isfinite(periods),
                                  np.clip(levels, -PACE_RANGE, PACE_RANGE), PACE_RANGE + 1)
        self.paced = True
        self.fs[_H] = dt
        self.ist[_LEVEL_NOW] = self.ist[_LEVEL_BEFORE] = PACE_RANGE + 1

    def set_energy_reference(self, e0, e_in, blow_up):
        """The energy the steps are compared with, the energy put in and the blow-up limit."""
        self.params[1:4] = (e0, e_in, blow_up)

    @property
    def bounds(self) -> tuple[int, int]:
        """The window ``[lo, hi)``."""
        return int(self.ist[_LO]), int(self.ist[_HI])

    t = _reading("fs", _T, float, "The time (scaled).")
    worst_deviation = _reading("fs", _WORST, float, "The largest energy deviation so far.")
    last_deviation = _reading("fs", _LAST, float, "The energy deviation after the last step.")
    kinetic_peak = _reading("fs", _KE_PEAK, float, "The largest kinetic energy so far.")
    bead_steps = _reading("fs", _BEAD_STEPS, float, "Beads stepped, summed over the steps.")
    refined_bead_steps = _reading("fs", _REFINED_BEAD_STEPS, float,
                                  "Bead-steps retaken in sub-steps (each sub-step of a part "
                                  "counts its beads).")
    widest = _reading("ist", _WIDEST, int, "The widest the window has been (beads).")
    bounces = _reading("ist", _BOUNCES, int, "Gentle collisions between coasting beads taken as "
                                             "instantaneous (:func:`_bounce`).")
    n_fev = _reading("ist", _N_FEV, int, "Force evaluations of the steps.")
    n_fev_output = _reading("ist", _N_FEV_OUT, int, "Force evaluations for the energy check.")
    n_refined = _reading("ist", _N_REFINED, int, "Steps retaken in sub-steps at a contact.")

    def advance(self, t_stop, max_steps, h, scheme, substeps, probe=None):
        """Run :func:`advance` with the composition ``scheme`` (:meth:`Scheme.of`, made once:
        a step-by-step run calls this every step) and ``probe`` (a :class:`Probe` or None);
        returns ``(steps taken, flag)``."""
        args = (self.loop, self.model, scheme, float(t_stop),
                int(max_steps), float(h), self.tree if self.window else None,
                int(substeps) if substeps > 1 else None, self.levels if self.paced else None,
                probe)
        # the loop is compiled for each law and set of parts: the first call of each may
        # compile, and says so (later ones skip the check)
        parts = (self.window, substeps > 1, self.paced, probe is not None,
                 scheme.drift_first is not None)
        if (self.kernel.law, parts) in _LOADED:
            return advance(*args)
        names = [name for name, used in zip(_PART_NAMES, parts, strict=True) if used]
        with_parts = " and ".join(filter(None, [", ".join(names[:-1]), names[-1]])) if names else ""
        with compile_notice(f"the fixed-step loop for {self.kernel.law.label}"
                            + (f" with {with_parts}" if names else "")):
            result = advance(*args)
        _LOADED.add((self.kernel.law, parts))
        return result

    def materialize(self):
        """Bring every coasting coordinate up to the current time (O(N))."""
        _materialize(self.z, self.since, self.fs, self.ist, self.kernel.n_beads)
