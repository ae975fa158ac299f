"""Quasi-particle masses: the two-body formula and the effective mass it implies.

A bead of mass m at velocity v hitting a mass M at rest leaves with ``r v``,
``r = (m - M) / (m + M)``; a measured ratio ``r = v_out / v_in`` therefore implies the
effective mass ``M = m (1 - r) / (1 + r)`` (docs/model.md §5). Comparing that with the mass of
the collectively moving cluster the detectors find tests whether the cluster acts as one
body. :func:`reflection_mass` does both from a run: it measures the ratio at a bead ahead of
an interface or impurity and reads the mass the pulse was reflected from.
"""

from __future__ import annotations

import numbers

import numpy as np
import pandas as pd

from quasiparticle.waves import reflection_ratio


def two_body(m1, m2, v1, v2):
    """Outgoing velocities of a 1D elastic collision of masses m1, m2 at v1, v2.

    >>> two_body(1.0, 1.0, 1.0, 0.0)
    (0.0, 1.0)
    >>> two_body(1.0, 3.0, 1.0, 0.0)
    (-0.5, 0.5)
    """
    m1, m2, v1, v2 = (np.asarray(x, dtype=float) for x in (m1, m2, v1, v2))
    if np.any(m1 <= 0) or np.any(m2 <= 0):
        raise ValueError("masses m1 and m2 must be > 0")
    total = m1 + m2
    out1 = ((m1 - m2) * v1 + 2 * m2 * v2) / total
    out2 = ((m2 - m1) * v2 + 2 * m1 * v1) / total
    return (float(out1) if out1.ndim == 0 else out1, float(out2) if out2.ndim == 0 else out2)


def effective_mass(m, ratio):
    """Mass ``m (1 - r) / (1 + r)`` that a bead of mass m sees when it rebounds at ``r v``.

    ``ratio`` must lie in (-1, 1]: -1 would be an infinitely heavy wall.
    """
    r = np.asarray(ratio, dtype=float)
    if np.any(r <= -1) or np.any(r > 1):
        raise ValueError(f"ratio must lie in (-1, 1]; got {ratio}")
    out = m * (1 - r) / (1 + r)
    return float(out) if out.ndim == 0 else out


def mass_comparison(m, v_in, v_out, cluster_mass) -> pd.DataFrame:
    """One-row table comparing the effective mass with a cluster's mass.

    Parameters
    ----------
    m : float
        Mass of the incoming bead (the medium's bead mass).
    v_in, v_out : float
        Peak velocity of the incoming pulse and of the reflected one (negative when it
        moves back), measured at the same bead.
    cluster_mass : float
        Mass of the collectively moving cluster that was hit.
    """
    r = v_out / v_in
    m_eff = effective_mass(m, r)
    r_two_body, _ = two_body(m, cluster_mass, 1.0, 0.0)
    return pd.DataFrame([{
        "v_in": v_in, "v_out": v_out, "ratio": r, "effective_mass": m_eff,
        "cluster_mass": cluster_mass, "effective_over_cluster": m_eff / cluster_mass,
        "two_body_ratio": r_two_body,
    }])


def reflection_mass(run, bead, cluster_mass=None) -> pd.DataFrame:
    """The effective mass a pulse was reflected from, measured at ``bead`` of ``run``.

    The incoming and the reflected peak velocities at ``bead``
    (:func:`quasiparticle.waves.reflection_ratio`) give the ratio ``r = v_out / v_in``, and
    the two-body formula the mass that a bead of ``bead``'s mass, rebounding at ``r``, has hit:
    ``m (1 - r) / (1 + r)`` (:func:`effective_mass`, docs/model.md §5). With ``cluster_mass``
    the row also compares that mass with the cluster's (:func:`mass_comparison`).

    The bead should lie ahead of the interface or the impurity, on the side the pulse comes
    from, close enough that the reflected pulse passes it before it spreads out, and far
    enough that the incoming pulse has passed it before the reflected one arrives. The formula
    treats the incoming pulse as one bead of ``bead``'s mass: for a pulse spread over several
    beads the mass read is the one the pulse behaves as if it had hit, not a bead count.

    Parameters
    ----------
    run : sim.Run
        A run long enough for the reflected pulse to pass ``bead`` again.
    bead : int
        Index of the bead measured, ``0 <= bead < run.chain.n_beads``.
    cluster_mass : float, optional
        Mass of the collectively moving cluster that was hit, in the chain's mass units (for
        instance a row's ``mass`` of :attr:`quasiparticle.CollectiveClusters.clusters`).

    Returns
    -------
    pandas.DataFrame
        One row, shape (1, 5), or (1, 8) with ``cluster_mass``:

        - ``bead``: the bead measured;
        - ``v_in``, ``v_out``: the incoming (positive) and the reflected (negative) peak
          velocities, in the run's velocity units;
        - ``ratio``: ``v_out / v_in``, in (-1, 0);
        - ``effective_mass``: the mass implied, in the chain's mass units;
        - ``cluster_mass``, ``effective_over_cluster`` (dimensionless) and ``two_body_ratio``
          (the ratio a bead of ``bead``'s mass would rebound at from a free body of
          ``cluster_mass``), with ``cluster_mass`` only.

    Raises
    ------
    ValueError
        For a bead outside the chain, or when no reflected pulse passed the bead before the
        run ended.

    See Also
    --------
    quasiparticle.waves.reflection_ratio : the peak velocities and their times.
    mass_comparison : the same comparison from velocities measured elsewhere.

    Examples
    --------
    A bead striking a free bead three times as heavy comes back at half its speed, so the
    mass it hit is read back:

    >>> import sim
    >>> chain = sim.Chain(masses=[1.0, 3.0], exponents=2.5, prefactors=1.0)
    >>> run = sim.simulate(chain, sim.striker(chain, 1.0), rtol=1e-10, stop=sim.SteadyState())
    >>> row = reflection_mass(run, 0, cluster_mass=3.0).iloc[0]
    >>> print(f"{row['ratio']:.6f} {row['effective_mass']:.6f} {row['two_body_ratio']:.6f}")
    -0.500000 3.000000 -0.500000
    """
    n_beads = run.chain.n_beads
    if isinstance(bead, bool) or not isinstance(bead, numbers.Integral) or not 0 <= bead < n_beads:
        raise ValueError(f"bead must be an integer bead index in 0..{n_beads - 1} of the chain; "
                         f"got {bead!r}")
    bead = int(bead)
    measured = reflection_ratio(run, bead)
    m = float(run.chain.masses[bead])
    if cluster_mass is None:
        table = pd.DataFrame([{"v_in": measured["v_in"], "v_out": measured["v_out"],
                               "ratio": measured["ratio"],
                               "effective_mass": effective_mass(m, measured["ratio"])}])
    else:
        table = mass_comparison(m, measured["v_in"], measured["v_out"], cluster_mass)
    table.insert(0, "bead", bead)
    return table
