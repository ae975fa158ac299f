"""Quasi-particle masses: the two-body formula and the effective mass it implies.

A bead of mass m at velocity v hitting a mass M at rest leaves with ``r v``,
``r = (m - M) / (m + M)``; a measured ratio ``r = v_out / v_in`` therefore implies the
effective mass ``M = m (1 - r) / (1 + r)`` (docs/model.md §5). Comparing that with the mass of
the collectively moving cluster the detectors find tests whether the cluster acts as one
body.
"""

from __future__ import annotations

import numpy as np
import pandas as pd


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
