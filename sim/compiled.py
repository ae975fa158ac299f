"""Compiled kernels (numba): the contact forces, and whole steps of the fixed-step schemes.

The contact law's one implementation: the fixed-step schemes, the window and the adaptive
solvers' right-hand side (:class:`sim.model.ChainODE`) all evaluate forces here, checked in the
tests against a plain NumPy statement of the law. Every kernel works on a window of beads ``[lo, hi)`` of the
interleaved state of :mod:`sim.model` (the whole chain is the window ``[0, N)``); the
event-driven active window of :mod:`sim.window` moves those bounds. Inside a window only the
contacts between window beads act; the two edge contacts are kept up to date by the drifts
but exert no force (the window keeps them force-free, :mod:`sim.window`).

Three force laws have loops of their own, each without a branch, so that they vectorise: a
Hertz chain (n = 5/2 on every contact: ``overlap**(3/2)`` by a multiplication and a square
root); a chain whose exponents are all multiples of 1/2 (an interface 3.0 -> 2.5, a dimer
2.5/3.5: selected products of the overlap's square root and powers); and every other chain,
whose contacts take :func:`sim.power.power`, a power from polynomials and bit operations
within one unit in the last place (the C library's ``pow`` cannot vectorise: measured, 6.2 ns
a contact against its 15). The law is a type (:class:`HertzLaw`, :class:`HalfIntegerLaw`,
:class:`GenericLaw`), so each kernel is compiled for the law of the chain it is called with
only, and the optional parts of a step are arguments that are None when unused, which
compiles them out (:func:`splitting_step`, :func:`sim.window.advance`). Measured on a fresh
install (2 cores): the first fixed-step run of a 200-bead Hertz chain took 54 s when the
kernels held all three laws, inlined by numba; 8 s now, 7 of them compiling 24 functions
(``sim: compiling ...`` is printed when that starts). In a
Hertz chain a kick, the drift after it, the forces the next kick needs and, at the end of a
step, that kick too run in one pass over the beads, so a velocity Verlet step is a single
pass; the other laws' forces are evaluated apart, in the vectorised force pass
(:func:`_kick_drift_stage` says why). Measured (``qp kernel``, N = 1e5, every contact closed),
per bead-step, Verlet, PEFRL and Blanes-Moan: Hertz 2.4-3.1, 9-10 and 13.6-15 ns (1.7-1.8
times the floor of one contact evaluation per force evaluation); n = 3 3.9, 11.6 and 17.5;
n = 2.7 9.0, 31 and 45 (1.1-1.2 times the floor). The
kernels take no part in reference counting (``_nrt=False``): with it, every call of a small
kernel cost ~40 ns of atomic operations, which dominated the steps of a small window.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba
import numpy as np
from numba.extending import overload

from sim.chain import Chain
from sim.power import nearest_integer, power


# The force law is a type, not a value: each kernel is compiled for the law of the chain it is
# called with and for no other, so a run compiles one law's loops (a value would compile all
# three into every kernel: measured, 19 s of a 53 s first run). Each law has a code of its own
# so that two laws never compare equal.
class HertzLaw(NamedTuple):
    """Every contact Hertz (n = 5/2): ``overlap**(3/2)`` by a multiplication and a square root."""

    code: int = 1
    label = "Hertz contacts"


class HalfIntegerLaw(NamedTuple):
    """Every exponent a multiple of 1/2 from 2 to 11/2 (:data:`HALF_INTEGER_EXPONENTS`): products
    of the overlap's square root and powers."""

    code: int = 2
    label = "half-integer exponents"


class GenericLaw(NamedTuple):
    """Each contact its own exponent: :func:`sim.power.power`."""

    code: int = 0
    label = "contacts of any exponent"


#: The force laws the loops are specialised for.
HERTZ, HALF_INTEGER, GENERIC = HertzLaw(), HalfIntegerLaw(), GenericLaw()
HALF_INTEGER_EXPONENTS = tuple(k / 2 for k in range(4, 12))

# Small helpers are inlined by LLVM (forceinline), not by numba: numba's own inlining types
# the callee again at every call site, which made compiling the kernels take most of a
# minute. error_model="numpy" as in the kernels they are inlined into: a division then needs
# no zero check, whose branch would keep a loop from vectorising.
_INLINE = {"cache": True, "_nrt": False, "forceinline": True, "error_model": "numpy"}

#: Compression rate (scaled: the striker's speed is one) below which a contact that opens or
#: closes does not make a step be retaken in sub-steps (``contact_substeps``): the error of
#: such a step falls with a high power of that rate, and in a disordered chain's trail slow
#: crossings happen nearly every step, where refining them all would cost more than it gains.
HARD_CROSSING = 0.05
#: Steps over which a bead's gaps must stay open, at their closing rates, for the bead to
#: count as free in a step (:func:`crossing_segments`): a step's stages reach no further than
#: the step itself, and the margin covers the change of rate within it.
FREE_REACH = 2.0

# Loops over beads run over unsigned indices: numba then leaves out its negative-index
# wraparound, whose per-access select otherwise keeps LLVM from vectorising them (measured:
# the Hertz force pass 2x and a velocity Verlet step 2.6x faster). Unsigned and signed
# integers mix into floats in numba, hence the unsigned constants.
_1 = np.uint64(1)
_2 = np.uint64(2)


@numba.njit(**_INLINE)
def _half_integer_power(d, p):
    """``d**p`` for ``p`` one of 1, 3/2, 2, ..., 9/2: the product of ``sqrt(d)``, ``d``,
    ``d**2`` and ``d**4`` picked by the binary digits of ``2 p``. Each factor is picked by
    weights 0 and 1 (``b x + (1 - b)``, exact either way), not by a branch, so that a loop of
    it vectorises."""
    whole = nearest_integer(p - 0.25)   # the floor of a multiple of 1/2
    half = 2.0 * (p - whole)
    pairs = nearest_integer(0.5 * whole - 0.25)
    ones = whole - 2.0 * pairs
    fours = nearest_integer(0.5 * pairs - 0.25)
    twos = pairs - 2.0 * fours
    d2 = d * d
    return ((half * math.sqrt(d) + (1.0 - half)) * (ones * d + (1.0 - ones))
            * (twos * d2 + (1.0 - twos)) * (fours * (d2 * d2) + (1.0 - fours)))


def _overlap_power(d, law, nm1):
    """``d**nm1`` for an overlap ``d >= 0`` by the force ``law`` (compiled code only)."""
    raise NotImplementedError("_overlap_power is compiled code: call it from a kernel")


@overload(_overlap_power, jit_options=_INLINE)
def _overlap_power_of_law(d, law, nm1):
    """The power of the law's type: multiplications and a square root for :class:`HertzLaw`
    and :class:`HalfIntegerLaw`, else :func:`sim.power.power`; each vectorises."""
    kind = getattr(law, "instance_class", None)
    if kind is HertzLaw:
        return lambda d, law, nm1: d * math.sqrt(d)
    if kind is HalfIntegerLaw:
        return lambda d, law, nm1: _half_integer_power(d, nm1)
    if kind is GenericLaw:
        return lambda d, law, nm1: power(d, nm1)
    return None


# error_model="numpy" in every kernel that evaluates forces: the power's division then needs no
# zero check, whose branch would keep the loop from vectorising
@numba.njit(cache=True, _nrt=False, error_model="numpy")
def contact_forces(z, lo, hi, delta, nm1, na, law, wall, force, wall_force):
    """Forces ``n a overlap**(n-1)`` of the contacts between window beads, into ``force``.

    ``force[i]`` is the contact between beads i and i+1, written for ``lo <= i < hi - 1``, by
    the force ``law`` (:data:`HERTZ`, :data:`HALF_INTEGER` or :data:`GENERIC`, whose type
    selects the loop); ``wall_force`` (2,) the left and right wall forces (0 unless the window
    reaches that end). A non-positive overlap is clamped to 0, whose power is 0, so the loop
    has no branch on it and vectorises.
    """
    for i in range(np.uint64(lo), np.uint64(hi - 1)):
        d = max(delta[i] + z[_2 * i + _2], 0.0)
        force[i] = na[i] * _overlap_power(d, law, nm1[i])
    _wall_forces(z, lo, hi, wall, wall_force)


# A wall's force is one power per step end, never in a loop: the C library's, not
# sim.power.power, so that a chain without walls compiles no power at all.
@numba.njit(cache=True, _nrt=False, error_model="numpy")
def _wall_forces(z, lo, hi, wall, wall_force):
    n_beads = (z.shape[0] - 1) // 2
    wall_force[0] = 0.0
    wall_force[1] = 0.0
    if wall[0] != 0.0 and lo == 0:
        d = wall[3] - z[0]
        if d > 0.0:
            wall_force[0] = wall[2] * math.pow(d, wall[1])
    if wall[4] != 0.0 and hi == n_beads:
        d = wall[7] + z[2 * n_beads]
        if d > 0.0:
            wall_force[1] = wall[6] * math.pow(d, wall[5])


@numba.njit(cache=True, _nrt=False)
def accelerations(z, lo, hi, chain, force, wall_force, out):
    """Accelerations of the window beads into ``out[lo:hi]`` from one force evaluation."""
    delta, nm1, na, law, inv_m, w_ext, wall = chain
    contact_forces(z, lo, hi, delta, nm1, na, law, wall, force, wall_force)
    last = hi - 1
    if last == lo:
        out[lo] = (w_ext[lo] + wall_force[0] - wall_force[1]) * inv_m[lo]
        return
    out[lo] = (w_ext[lo] + wall_force[0] - force[lo]) * inv_m[lo]
    for j in range(np.uint64(lo + 1), np.uint64(last)):
        out[j] = (w_ext[j] + force[j - _1] - force[j]) * inv_m[j]
    out[last] = (w_ext[last] + force[last - 1] - wall_force[1]) * inv_m[last]


@numba.njit(cache=True, _nrt=False)
def _kick(z, lo, hi, c, inv_m, w_ext, force, wall_force):
    """``v += c a`` on the window beads, from the forces at the current state."""
    last = hi - 1
    if last == lo:
        z[2 * lo + 1] += c * (w_ext[lo] + wall_force[0] - wall_force[1]) * inv_m[lo]
        return
    z[2 * lo + 1] += c * (w_ext[lo] + wall_force[0] - force[lo]) * inv_m[lo]
    for j in range(np.uint64(lo + 1), np.uint64(last)):
        z[_2 * j + _1] += c * (w_ext[j] + force[j - _1] - force[j]) * inv_m[j]
    z[2 * last + 1] += c * (w_ext[last] + force[last - 1] - wall_force[1]) * inv_m[last]


@numba.njit(cache=True, _nrt=False)
def _drift(z, lo, hi, c):
    """``q += c D v`` on the coordinates ``q_lo ... q_hi`` (the two edges included)."""
    n_beads = (z.shape[0] - 1) // 2
    if lo == 0:
        z[0] += c * z[1]
    else:
        z[2 * lo] += c * (z[2 * lo - 1] - z[2 * lo + 1])
    for i in range(np.uint64(lo + 1), np.uint64(hi)):
        z[_2 * i] += c * (z[_2 * i - _1] - z[_2 * i + _1])
    if hi == n_beads:
        z[2 * n_beads] += c * z[2 * n_beads - 1]
    else:
        z[2 * hi] += c * (z[2 * hi - 1] - z[2 * hi + 1])


@numba.njit(**_INLINE)
def _force_and_kick(i, q, v, left_force, c_after, delta, nm1, na, inv_m, w_ext, force, law):
    """Contact ``i``'s force at its drifted coordinate ``q`` (into ``force[i]``), and the
    velocity ``v`` of bead ``i`` after the kick ``c_after`` with it; returns both."""
    overlap = max(delta[i] + q, 0.0)
    f = na[i] * _overlap_power(overlap, law, nm1[i])
    force[i] = f
    return f, v + c_after * (w_ext[i] + left_force - f) * inv_m[i]


@numba.njit(**_INLINE)
def _kick_drift_pass(z, lo, hi, c, d, c_after, delta, nm1, na, inv_m, w_ext, force, wall_force,
                     law):
    """A kick ``v += c a``, the drift ``q += d D v`` after it and, with a force ``law`` (as in
    :func:`contact_forces`), the contact forces at the drifted state and the kick
    ``v += c_after a`` with them (``c_after`` may be 0), in one pass over the beads; with
    ``law=None`` a pass that updates no forces (compiled without them). The walls' forces are
    the caller's.

    Bead ``j - 1`` is finished while bead ``j`` is kicked and drifted: its right contact's
    new force is known then (its left one's was found the bead before), so the kick after
    the drift is made on it, and its velocity stored, without a second pass.
    """
    n_beads = (z.shape[0] - 1) // 2
    last = hi - 1
    right = force[lo] if lo < last else wall_force[1]
    v = z[2 * lo + 1] + c * (w_ext[lo] + wall_force[0] - right) * inv_m[lo]
    if lo == 0:
        z[0] += d * v
    else:
        z[2 * lo] += d * (z[2 * lo - 1] - v)
    previous = v
    left_force = 0.0   # the new force of the left window contact of bead j - 1
    # force[j - 1] is read (old) before it is overwritten (new), and force[j] is still old
    for j in range(np.uint64(lo + 1), np.uint64(last)):
        i = j - _1
        v = z[_2 * j + _1] + c * (w_ext[j] + force[i] - force[j]) * inv_m[j]
        q = z[_2 * j] + d * (previous - v)
        z[_2 * j] = q
        if law is not None:
            left_force, previous = _force_and_kick(i, q, previous, left_force, c_after, delta,
                                                   nm1, na, inv_m, w_ext, force, law)
        z[_2 * i + _1] = previous
        previous = v
    if last > lo:
        i = last - 1
        v = z[2 * last + 1] + c * (w_ext[last] + force[i] - wall_force[1]) * inv_m[last]
        q = z[2 * last] + d * (previous - v)
        z[2 * last] = q
        if law is not None:
            left_force, previous = _force_and_kick(i, q, previous, left_force, c_after, delta,
                                                   nm1, na, inv_m, w_ext, force, law)
        z[2 * i + 1] = previous
    if hi == n_beads:
        z[2 * n_beads] += d * v
    else:
        z[2 * hi] += d * (v - z[2 * hi + 1])
    if law is not None:
        v += c_after * (w_ext[last] + left_force) * inv_m[last]
    z[2 * last + 1] = v


def _kick_drift_stage(z, lo, hi, c, d, c_after, delta, nm1, na, law, inv_m, w_ext, wall, force,
                      wall_force):
    """A kick ``v += c a``, the drift ``q += d D v`` after it, the forces at the drifted state
    (walls included) and the kick ``v += c_after a`` with them (``c_after`` may be 0), in
    place (compiled code only).

    The law's type selects how (:func:`_stage_of_law`): a Hertz chain evaluates its forces
    inside the kick-drift pass, the other laws apart, in the vectorised force pass after it.
    Measured, a Blanes-Moan step of a 9-bead window (the common case: a pulse's window, min
    of 40 x 2000 steps): Hertz 270 ns inside against 350 apart; n = 3 (half-integer) 546
    against 250; n = 2.7 (the generic power, whose latency the pass's sequential loop cannot
    hide) 1560 against 530.
    """
    raise NotImplementedError("_kick_drift_stage is compiled code: call it from a kernel")


def _forces_inside(z, lo, hi, c, d, c_after, delta, nm1, na, law, inv_m, w_ext, wall, force,
                   wall_force):
    _kick_drift_pass(z, lo, hi, c, d, c_after, delta, nm1, na, inv_m, w_ext, force, wall_force,
                     law)
    # the walls' new forces, and their part of the kick after the drift
    _wall_forces(z, lo, hi, wall, wall_force)
    z[2 * lo + 1] += c_after * wall_force[0] * inv_m[lo]
    z[2 * hi - 1] -= c_after * wall_force[1] * inv_m[hi - 1]


def _forces_apart(z, lo, hi, c, d, c_after, delta, nm1, na, law, inv_m, w_ext, wall, force,
                  wall_force):
    _kick_drift_pass(z, lo, hi, c, d, 0.0, delta, nm1, na, inv_m, w_ext, force, wall_force, None)
    contact_forces(z, lo, hi, delta, nm1, na, law, wall, force, wall_force)
    if c_after != 0.0:
        _kick(z, lo, hi, c_after, inv_m, w_ext, force, wall_force)


@overload(_kick_drift_stage, jit_options=_INLINE)
def _stage_of_law(z, lo, hi, c, d, c_after, delta, nm1, na, law, inv_m, w_ext, wall, force,
                  wall_force):
    """:func:`_forces_inside` for a Hertz chain, else :func:`_forces_apart`: only the one a
    chain's law takes is compiled."""
    return _forces_inside if getattr(law, "instance_class", None) is HertzLaw else _forces_apart


def drift_first(kinds):
    """What :func:`splitting_step` takes for a composition's ``kinds`` (0 kick, 1 drift): None
    when it starts with a kick, else True.

    Raises
    ------
    ValueError
        When kicks and drifts do not alternate, or the composition does not end as it starts
        (the two kinds of composition the step takes).
    """
    kinds = np.asarray(kinds)
    if kinds.size == 0 or np.any(kinds[1:] == kinds[:-1]) or kinds[0] != kinds[-1]:
        raise ValueError(f"kinds must alternate kicks (0) and drifts (1) and end as they start; "
                         f"got {kinds.tolist()}")
    return None if kinds[0] == 0 else True


@numba.njit(cache=True, _nrt=False, error_model="numpy")
def splitting_step(z, lo, hi, h, kinds, coefs, drift_first, delta, nm1, na, law, inv_m, w_ext,
                   wall, force, wall_force, have_force):
    """One kick/drift composition of step ``h`` on the window, in place.

    ``kinds[k]`` is 0 for a kick ``v += c h a`` and 1 for a drift ``q += c h D v``, kicks and
    drifts alternating; ``drift_first`` is :func:`drift_first` of them (None when the
    composition starts and ends with a kick, which then compiles without drifts at the ends).
    ``force`` holds the forces at the current ``z`` when ``have_force``. Each kick is made in
    one pass with the drift after it and, when another kick follows, the forces that kick
    needs (:func:`_kick_drift_stage`); a kick that ends a composition is made in the pass
    before it. Returns ``(have_force, force evaluations)``.
    """
    evaluations = 0
    stages = kinds.shape[0]
    k = 0
    if drift_first is not None:
        _drift(z, lo, hi, coefs[0] * h)
        have_force = False
        k = 1
    while k < stages:   # kinds[k] is a kick
        c = coefs[k] * h
        if not have_force:
            contact_forces(z, lo, hi, delta, nm1, na, law, wall, force, wall_force)
            evaluations += 1
        d = coefs[k + 1] * h
        if drift_first is not None and k + 2 == stages:
            # the composition ends with this drift: no forces after it
            _kick_drift_pass(z, lo, hi, c, d, 0.0, delta, nm1, na, inv_m, w_ext, force,
                             wall_force, None)
            return False, evaluations
        ends = k + 3 == stages   # the kick after the drift ends the composition
        c_after = coefs[k + 2] * h if ends else 0.0
        _kick_drift_stage(z, lo, hi, c, d, c_after, delta, nm1, na, law, inv_m, w_ext, wall,
                          force, wall_force)
        have_force = True
        evaluations += 1
        k += 3 if ends else 2
    return have_force, evaluations


@numba.njit(**_INLINE)
def _crossing(before, after, min_change):
    """A contact opened or closed (a zero overlap counts as open: beads that just touch close
    a contact), its compression changing by more than ``min_change``."""
    return ((before > 0.0) != (after > 0.0)) & (abs(after - before) > min_change)


@numba.njit(cache=True, _nrt=False)
def contact_crossed(z_old, z_new, lo, hi, delta, min_change):
    """True when a window contact opened or closed, its compression changing by more than
    ``min_change`` (a zero overlap counts as open: beads that just touch close a contact)."""
    crossed = False   # a reduction over every contact, not an early return: it vectorises
    for i in range(np.uint64(lo), np.uint64(hi - 1)):
        crossed |= _crossing(delta[i] + z_old[_2 * i + _2], delta[i] + z_new[_2 * i + _2],
                             min_change)
    return crossed


@numba.njit(**_INLINE)
def _open_throughout(z_old, z_new, p, delta, horizon):
    """Whether contact ``p`` stayed open over a step from ``z_old`` to ``z_new``: open at both
    ends by more than its compression covers in ``horizon`` at the faster of its two rates,
    so that no stage of the step saw it carry force."""
    before = delta[p] + z_old[2 * p + 2]
    after = delta[p] + z_new[2 * p + 2]
    rate = max(abs(z_old[2 * p + 1] - z_old[2 * p + 3]), abs(z_new[2 * p + 1] - z_new[2 * p + 3]))
    return max(before, after) + horizon * rate <= 0.0


@numba.njit(**_INLINE)
def _free_bead(z_old, z_new, j, lo, hi, delta, w_ext, wall, horizon):
    """Whether window bead ``j`` felt no force over the step: no external force, and each of
    its contacts is a window edge (force-free by the window's rules) or stayed open; a bead
    against a wall is not free."""
    n_beads = (z_new.shape[0] - 1) // 2
    if w_ext[j] != 0.0 or (j == 0 and wall[0] != 0.0) or (j == n_beads - 1 and wall[4] != 0.0):
        return False
    left = j == lo or _open_throughout(z_old, z_new, j - 1, delta, horizon)
    return left and (j == hi - 1 or _open_throughout(z_old, z_new, j, delta, horizon))


@numba.njit(cache=True, _nrt=False)
def crossing_segments(z_old, z_new, lo, hi, delta, w_ext, wall, h, segments):
    """The parts of the window a step must be retaken in, around its contact crossings.

    Each part ``[a, b)`` holds the contacts that opened or closed (by the rule of
    :func:`contact_crossed`, faster than :data:`HARD_CROSSING`) and reaches out to the nearest
    free bead on either side (:func:`_free_bead`, over :data:`FREE_REACH` steps), or to the
    window's edge. A free bead moves at a constant velocity through the step, so a part evolves over
    the step independently of the rest of the window: retaken alone, from ``z_old``, in
    sub-steps, it gives what retaking the whole window would give inside the part.

    Parameters
    ----------
    z_old, z_new : ndarray, shape (2N+1,)
        The state before and after the step.
    lo, hi : int
        The window ``[lo, hi)``.
    delta : ndarray, shape (N-1,)
        Precompressions.
    w_ext : ndarray, shape (N,)
        External forces (a bead under one is never free).
    wall : ndarray, shape (8,)
        The walls of :class:`Kernel`.
    h : float
        The step (scaled time).
    segments : ndarray, shape (N, 2), int
        Receives the parts ``(a, b)``, in order.

    Returns
    -------
    int
        How many parts (0 when no contact crossed).
    """
    min_change, horizon = HARD_CROSSING * h, FREE_REACH * h
    count = 0
    i = lo
    while i < hi - 1:
        if not _crossing(delta[i] + z_old[2 * i + 2], delta[i] + z_new[2 * i + 2], min_change):
            i += 1
            continue
        a = i
        while a > lo and not _free_bead(z_old, z_new, a - 1, lo, hi, delta, w_ext, wall, horizon):
            a -= 1
        b = i + 2
        while b < hi and not _free_bead(z_old, z_new, b, lo, hi, delta, w_ext, wall, horizon):
            b += 1
        segments[count, 0], segments[count, 1] = a, b
        count += 1
        i = b
    return count


# reassociating the two sums lets them vectorise; it changes them only by rounding
@numba.njit(cache=True, _nrt=False, fastmath={"reassoc"})
def window_energy(z, lo, hi, delta, nm1, na, law, wall, masses, exponents, force,
                  have_force, wall_force, w_ext, external):
    """Kinetic and potential energy of the window beads and their contacts.

    Reuses the forces when they are current (``a overlap**n = overlap F / n``); otherwise
    evaluates them (returned as the third value, the number of evaluations). With
    ``external`` forces (whose window is the whole chain) the potential includes their
    work, ``-sum_j F_j u_j``, with ``u_j`` rebuilt from the relative coordinates.
    """
    evaluations = 0
    if not have_force:
        contact_forces(z, lo, hi, delta, nm1, na, law, wall, force, wall_force)
        evaluations = 1
    kinetic = 0.0
    for j in range(np.uint64(lo), np.uint64(hi)):
        v = z[_2 * j + _1]
        kinetic += masses[j] * v * v
    kinetic *= 0.5
    potential = 0.0
    for i in range(np.uint64(lo), np.uint64(hi - 1)):
        d = max(delta[i] + z[_2 * i + _2], 0.0)
        potential += d * force[i] / exponents[i]
    n_beads = masses.shape[0]
    if wall_force[0] != 0.0:
        potential += (wall[3] - z[0]) * wall_force[0] / (wall[1] + 1.0)
    if wall_force[1] != 0.0:
        potential += (wall[7] + z[2 * n_beads]) * wall_force[1] / (wall[5] + 1.0)
    if external:
        u = z[0]
        potential -= w_ext[0] * u
        for j in range(1, n_beads):
            u -= z[2 * j]
            potential -= w_ext[j] * u
    return kinetic, potential, evaluations


@numba.njit(cache=True, _nrt=False)   # not inlined: four calls would compile the power four times
def _contact_motion(d, rate, law, nm1, na):
    """Force of a contact at overlap ``d`` (0 if open) and its rate of change at the
    compression rate ``rate``: ``dF/dt = (n - 1) F / d * rate``."""
    if d <= 0.0:
        return 0.0, 0.0
    f = na * _overlap_power(d, law, nm1)
    return f, nm1 * f / d * rate


@numba.njit(cache=True, _nrt=False)
def bead_motion(z, b, lo, hi, chain):
    """Acceleration and jerk of bead ``b`` from its contacts inside the window ``[lo, hi)``
    (0, 0 for a bead outside it): what a probe reads at a step end, in O(1)."""
    delta, nm1, na, law, inv_m, w_ext, wall = chain
    if b < lo or b >= hi:
        return 0.0, 0.0
    n_beads = inv_m.shape[0]
    v = z[2 * b + 1]
    f, df = w_ext[b], 0.0
    if b > lo:
        g, dg = _contact_motion(delta[b - 1] + z[2 * b], z[2 * b - 1] - v, law, nm1[b - 1],
                                na[b - 1])
        f, df = f + g, df + dg
    if b < hi - 1:
        g, dg = _contact_motion(delta[b] + z[2 * b + 2], v - z[2 * b + 3], law, nm1[b], na[b])
        f, df = f - g, df - dg
    if b == 0 and lo == 0 and wall[0] != 0.0:
        g, dg = _contact_motion(wall[3] - z[0], -v, GENERIC, wall[1], wall[2])
        f, df = f + g, df + dg
    if b == n_beads - 1 and hi == n_beads and wall[4] != 0.0:
        g, dg = _contact_motion(wall[7] + z[2 * n_beads], v, GENERIC, wall[5], wall[6])
        f, df = f - g, df - dg
    return f * inv_m[b], df * inv_m[b]


@numba.njit(cache=True, _nrt=False)
def _beads_motion(z, beads, chain, acc, jerk):
    n_beads = chain[4].shape[0]
    for k in range(beads.shape[0]):
        acc[k], jerk[k] = bead_motion(z, beads[k], 0, n_beads, chain)


class Kernel:
    """The compiled kernels' view of a chain (arrays laid out once).

    ``chain`` is the tuple the kernels take: ``(delta, n - 1, n a, law, 1 / m, external
    forces, walls)``, the ``law`` (also :attr:`law`) :data:`HERTZ`, :data:`HALF_INTEGER` or
    :data:`GENERIC`, with ``walls = [has_left, nL - 1, nL aL, deltaL, has_right, ...]``.
    """

    def __init__(self, chain: Chain):
        n = chain.exponents
        law = (HERTZ if n.size and np.all(n == 2.5)
               else HALF_INTEGER if np.all(np.isin(n, HALF_INTEGER_EXPONENTS)) else GENERIC)
        wall = np.zeros(8)
        for offset, w in ((0, chain.left_wall), (4, chain.right_wall)):
            if w is not None:
                wall[offset:offset + 4] = (1.0, w.exponent - 1.0, w.exponent * w.prefactor,
                                           w.precompression)
        self.n_beads = chain.n_beads
        self.law = law
        self.delta = np.ascontiguousarray(chain.precompression, dtype=float)
        self.masses = np.ascontiguousarray(chain.masses, dtype=float)
        self.exponents = np.ascontiguousarray(n, dtype=float)
        self.prefactors = np.ascontiguousarray(chain.prefactors, dtype=float)
        self.chain = (self.delta, np.ascontiguousarray(n - 1.0), np.ascontiguousarray(n * chain.prefactors),
                      law, 1.0 / self.masses,
                      np.ascontiguousarray(chain.external_force, dtype=float), wall)
        self.force = np.zeros(max(len(n), 1))
        self.wall_force = np.zeros(2)

    def accelerations(self, z, out=None):
        """Accelerations of every bead, shape (N,)."""
        out = np.empty(self.n_beads) if out is None else out
        accelerations(z, 0, self.n_beads, self.chain, self.force, self.wall_force, out)
        return out

    def forces(self, z):
        """Contact forces of every contact, shape (N-1,) (a view of the kernel's buffer)."""
        delta, nm1, na, law, _, _, wall = self.chain
        contact_forces(z, 0, self.n_beads, delta, nm1, na, law, wall, self.force,
                       self.wall_force)
        return self.force[:self.n_beads - 1]

    def bead_motion(self, z, beads):
        """Accelerations and jerks of the beads ``beads`` (B,) of the whole chain, each (B,)."""
        beads = np.ascontiguousarray(beads, dtype=np.int64)
        acc, jerk = np.empty(beads.shape[0]), np.empty(beads.shape[0])
        _beads_motion(z, beads, self.chain, acc, jerk)
        return acc, jerk

    def step(self, z, h, kinds, coefs, have_force, lo=0, hi=None):
        """One composition on the window ``[lo, hi)`` (default the whole chain)."""
        hi = self.n_beads if hi is None else hi
        delta, nm1, na, law, inv_m, w_ext, wall = self.chain
        return splitting_step(z, lo, hi, h, kinds, coefs, drift_first(kinds), delta, nm1, na, law,
                              inv_m,
                              w_ext, wall, self.force, self.wall_force, have_force)

    def crossed(self, z_old, z_new, lo=0, hi=None, min_change=0.0):
        hi = self.n_beads if hi is None else hi
        return contact_crossed(z_old, z_new, lo, hi, self.delta, min_change)
