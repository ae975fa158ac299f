"""Wave measurements (docs/model.md §5): velocity peaks, wave speed, and the shape collapse."""

from __future__ import annotations

import numpy as np
import scipy.optimize

from sim import Run


def peak(run: Run, bead: int, sign: int = 1, after: float = 0.0) -> tuple[float, float]:
    """Time and value of the largest (``sign=-1``: most negative) velocity of ``bead``.

    Only times from ``after`` on are searched. The largest step-end value picks the candidate
    steps; the extremum is then refined on the dense output of the two steps around it, so
    the time is not tied to the step grid.

    Returns
    -------
    (t_peak, v_peak) : tuple of float
        In the run's (caller's) units; ``v_peak`` keeps its sign.
    """
    if sign not in (1, -1):
        raise ValueError(f"sign must be 1 or -1; got {sign}")
    times = run.step_times
    v = sign * run.step_velocities([bead])[0]
    v[times < after] = -np.inf
    j = int(np.argmax(v))
    best_t, best_v = float(times[j]), float(v[j])
    for k in (j, j + 1):  # step k spans [times[k-1], times[k]]
        if not 1 <= k <= run.n_stored_steps:
            continue
        step = run.step(k)
        lo = max(step.t_old, after)
        if lo >= step.t:
            continue
        res = scipy.optimize.minimize_scalar(
            lambda t, step=step: -sign * step.velocities(t, beads=[bead])[0], bounds=(lo, step.t),
            method="bounded", options={"xatol": 1e-12 * max(step.t, 1e-300)})
        if -res.fun > best_v:
            best_t, best_v = float(res.x), float(-res.fun)
    return best_t, sign * best_v


def reflection_ratio(run: Run, bead: int) -> dict:
    """Incoming and reflected peak velocities at ``bead`` and their ratio ``v_out / v_in``.

    ``v_in`` is the largest positive velocity of the bead, ``v_out`` its most negative one
    after that (the reflected pulse passing back). Both in the run's units.
    """
    t_in, v_in = peak(run, bead)
    t_out, v_out = peak(run, bead, sign=-1, after=t_in)
    if v_out >= 0:
        raise ValueError(f"bead {bead} never moves backwards after the incoming peak: no "
                         f"reflected pulse passed it before t_end")
    return {"t_in": t_in, "v_in": v_in, "t_out": t_out, "v_out": v_out, "ratio": v_out / v_in}


def wave_speed(run: Run, first: int, last: int) -> dict:
    """Speed of the velocity peak between beads ``first`` and ``last``.

    Distances come from the chain's bead diameters (``Chain.positions``), so the speed is in
    length units per time unit, or in beads per time unit for a chain without diameters.

    Returns
    -------
    dict
        ``speed``, ``t_first``, ``t_last``, ``distance``, ``v_first``, ``v_last``.
    """
    if not 0 <= first < last < run.chain.n_beads:
        raise ValueError(f"need 0 <= first < last < {run.chain.n_beads}; got first={first}, "
                         f"last={last}")
    t1, v1 = peak(run, first)
    t2, v2 = peak(run, last)
    x = run.chain.positions()
    distance = float(x[last] - x[first])
    if t2 <= t1:
        raise ValueError(f"the peak at bead {last} (t={t2:.6g}) does not follow the one at bead "
                         f"{first} (t={t1:.6g}): run long enough for the pulse to pass both")
    return {"speed": distance / (t2 - t1), "t_first": t1, "t_last": t2, "distance": distance,
            "v_first": v1, "v_last": v2}


def continuum_shape(tau, amplitude, b, center, n):
    """The continuum solitary-wave shape ``A |cos(B (tau - tau0))|^(2/(n-2))`` (0 outside
    ``|tau - tau0| < pi / (2B)``), docs/model.md §5-§6."""
    phase = b * (np.asarray(tau, dtype=float) - center)
    inside = np.abs(phase) < 0.5 * np.pi
    return np.where(inside, amplitude * np.abs(np.cos(np.where(inside, phase, 0.0)))
                    ** (2.0 / (n - 2.0)), 0.0)


def _fit_shape(tau, v, n):
    """Least-squares ``(A, B, tau0)`` and the residual of the continuum shape on samples."""
    k = int(np.argmax(v))
    top = v[k]
    above = tau[v >= 0.5 * top]
    half = 0.5 * (above.max() - above.min()) if above.size > 1 else 1.0
    # |cos(B tau)|^(2/(n-2)) = 1/2 at tau = half width
    b0 = np.arccos(2.0 ** (-(n - 2.0) / 2.0)) / max(half, 1e-12)
    res = scipy.optimize.least_squares(
        lambda p: continuum_shape(tau, p[0], p[1], p[2], n) - v, x0=[top, b0, tau[k]],
        x_scale=[top, b0, half + 1e-12])
    return res.x, float(np.sum(res.fun**2))


def shape_collapse(t, v, x, n, speed_guess):
    """The wave speed that best collapses velocity samples onto the continuum shape.

    Each sample ``v[k, i]`` (bead at position ``x[i]``, time ``t[k]``) is moved to the
    co-moving coordinate ``tau = x - V t``; the continuum shape is fitted to the samples
    above half the maximum, and ``V`` is chosen to minimise that fit's misfit (docs/model.md §5).

    Parameters
    ----------
    t : ndarray, shape (K,)
        Sample times.
    v : ndarray, shape (K, B)
        Velocities of B beads at those times (a single wave passing them, moving right).
    x : ndarray, shape (B,)
        Bead positions (length units; bead indices give beads per time unit).
    n : float
        Contact exponent (> 2).
    speed_guess : float
        A speed within 20% (e.g. from peak arrivals); the search stays within it.

    Returns
    -------
    dict
        ``speed``, ``b`` (so the wavelength is ``pi / b``), ``wavelength``, ``amplitude``,
        ``center`` (the fitted shape's centre in the co-moving coordinate ``x - speed t``),
        ``misfit`` (relative residual: RMS over the peak velocity), ``samples``.
    """
    t, v, x = np.asarray(t, float), np.asarray(v, float), np.asarray(x, float)
    if not n > 2:
        raise ValueError(f"n must be > 2 for a solitary wave; got {n}")
    if v.shape != (t.size, x.size):
        raise ValueError(f"v must have shape (len(t), len(x)) = {(t.size, x.size)}; got {v.shape}")
    times, places = np.meshgrid(t, x, indexing="ij")
    keep = v >= 0.5 * v.max()
    tk, xk, vk = times[keep], places[keep], v[keep]

    def misfit(speed):
        return _fit_shape(xk - speed * tk, vk, n)[1]

    res = scipy.optimize.minimize_scalar(misfit, bounds=(0.8 * speed_guess, 1.2 * speed_guess),
                                         method="bounded",
                                         options={"xatol": 1e-9 * speed_guess})
    (amplitude, b, center), rss = _fit_shape(xk - res.x * tk, vk, n)
    return {"speed": float(res.x), "b": float(abs(b)), "wavelength": float(np.pi / abs(b)),
            "amplitude": float(amplitude), "center": float(center),
            "misfit": float(np.sqrt(rss / vk.size) / vk.max()), "samples": int(vk.size)}


def leading_pulse(chain, state, floor=0.3):
    """The leading pulse of a snapshot: the right-moving pulse furthest ahead that carries
    at least ``floor`` times the energy of the strongest pulse (so a weak precursor of a
    train is not taken for it); None if there is none.

    ``state`` holds displacements ``u`` and velocities ``v`` (a :class:`sim.State`); the
    pulses are those of :func:`quasiparticle.pulses.segment_pulses`, their radiated tails cut
    off at the velocity minimum behind the peak.
    """
    from quasiparticle.pulses import segment_pulses

    compressions = chain.precompression + state.u[:-1] - state.u[1:]
    pulses = segment_pulses(state.v, compressions, chain.masses, chain.exponents,
                            chain.prefactors)
    if not pulses:
        return None
    strongest = max(p["energy"] for p in pulses)
    ahead = [p for p in pulses if p["direction"] > 0 and p["energy"] >= floor * strongest]
    return max(ahead, key=lambda p: p["position"]) if ahead else None


def leading_pulse_track(chain, snapshots, first, last, tail_beads) -> dict:
    """The leading pulse (:func:`leading_pulse`) of every snapshot, where it lies between beads
    ``first`` and ``last``, with the energy it leaves behind.

    Parameters
    ----------
    chain : sim.Chain
    snapshots : mapping of float to sim.State
        States by time (a :class:`sim.Probe`'s ``snapshots``), in order of time.
    first, last : float
        The positions (beads) a pulse is kept between.
    tail_beads : int
        The tail is the energy of the beads from ``tail_beads`` behind the pulse's first bead
        to 2 behind it.

    Returns
    -------
    dict
        Arrays of the kept snapshots, each shape (K,): ``t``, the pulse's position ``x``
        (beads) and energy ``e``, and ``tail``, the tail's energy over the pulse's.
    """
    kept = []
    for t, state in snapshots.items():
        p = leading_pulse(chain, state)
        if p is not None and first <= p["position"] <= last:
            behind = bead_energies(chain, state)[max(p["first"] - tail_beads, 0):
                                                 max(p["first"] - 2, 0)].sum()
            kept.append((t, p["position"], p["energy"], behind / p["energy"]))
    t, x, e, tail = np.array(kept, dtype=float).reshape(-1, 4).T
    return {"t": t, "x": x, "e": e, "tail": tail}


def energy_decay(positions, energies) -> dict:
    """Fit ``E(x) = E0 exp(-gamma x)`` by least squares on ``log E`` (docs/model.md §5).

    Parameters
    ----------
    positions : array_like, shape (K,)
        Pulse positions (bead diameters).
    energies : array_like, shape (K,)
        Pulse energies there (> 0).

    Returns
    -------
    dict
        ``gamma`` (per bead) and its standard error ``gamma_err``, ``E0``, ``points``.
    """
    x = np.asarray(positions, dtype=float)
    e = np.asarray(energies, dtype=float)
    if x.shape != e.shape or x.size < 3:
        raise ValueError(f"need at least 3 matching positions and energies; got {x.shape} and "
                         f"{e.shape}")
    if np.any(~(e > 0)):
        raise ValueError("energies must be positive to fit a logarithm")
    coef, cov = np.polyfit(x, np.log(e), 1, cov=True) if x.size > 3 else (
        np.polyfit(x, np.log(e), 1), np.full((2, 2), np.nan))
    return {"gamma": float(-coef[0]), "gamma_err": float(np.sqrt(cov[0, 0])),
            "E0": float(np.exp(coef[1])), "points": int(x.size)}


def bead_energies(chain, state) -> np.ndarray:
    """Energy of each bead: its kinetic energy plus half the potential energy of each of its
    contacts (so the sum over beads is the chain's energy without walls).

    Parameters
    ----------
    chain : sim.Chain
    state : sim.State
        Displacements ``u`` and velocities ``v``, shape (N,) each.

    Returns
    -------
    ndarray, shape (N,)
        In the chain's energy unit (J in SI).
    """
    u, v = np.asarray(state.u, dtype=float), np.asarray(state.v, dtype=float)
    overlap = np.maximum(chain.precompression + u[:-1] - u[1:], 0.0)
    contact = chain.prefactors * overlap ** chain.exponents
    energy = 0.5 * chain.masses * v**2
    energy[:-1] += 0.5 * contact
    energy[1:] += 0.5 * contact
    return energy


def energy_transfer(v, masses) -> np.ndarray:
    """Bead-to-bead energy transfer ratios ``E_i / E_(i-1)`` of a passing pulse, with ``E_i``
    the largest kinetic energy of bead i over the samples.

    Parameters
    ----------
    v : array_like, shape (K, B)
        Velocities of B consecutive beads at K times (the pulse passes all of them).
    masses : array_like, shape (B,)

    Returns
    -------
    ndarray, shape (B - 1,)
        Above one: bead i got more energy than bead i - 1.
    """
    v, masses = np.asarray(v, dtype=float), np.asarray(masses, dtype=float)
    if v.ndim != 2 or masses.shape != (v.shape[1],) or v.shape[1] < 2:
        raise ValueError(f"v must have shape (K, B) with B >= 2 and masses shape (B,); got "
                         f"{v.shape} and {masses.shape}")
    peak = 0.5 * masses * np.max(v**2, axis=0)
    return peak[1:] / peak[:-1]


def sampled_peaks(t, v):
    """Per column: the time and value of the peak of sampled velocities, from the parabola
    through the largest sample and its two neighbours.

    Parameters
    ----------
    t : array_like, shape (K,)
        Sample times, increasing.
    v : array_like, shape (K, B)
        Samples of B beads.

    Returns
    -------
    times, values : ndarray, shape (B,)
        NaN where the largest sample is the first or last one (the peak was not recorded).
    """
    t, v = np.asarray(t, dtype=float), np.asarray(v, dtype=float)
    k = np.argmax(v, axis=0)
    times, values = np.full(v.shape[1], np.nan), np.full(v.shape[1], np.nan)
    for i, j in enumerate(k):
        if 0 < j < len(t) - 1:
            tt, vv = t[j - 1:j + 2], v[j - 1:j + 2, i]
            c2, c1, c0 = np.polyfit(tt - tt[1], vv, 2)
            if c2 < 0:
                times[i] = tt[1] - c1 / (2 * c2)
                values[i] = c0 - c1**2 / (4 * c2)
    return times, values
