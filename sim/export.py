"""A run as labelled arrays: an ``xarray.Dataset`` that writes to netCDF or zarr.

``xarray`` is an optional dependency (``pip install 'granular-quasiparticles[export]'``, which
brings ``zarr`` too; netCDF-3 files need nothing more than SciPy).
"""

from __future__ import annotations

import numpy as np

from sim import storage


def to_xarray(run, times=None, beads=None):
    """Velocities, displacements and compressions of ``run`` on a grid, as a Dataset.

    Parameters
    ----------
    run : sim.Run
        A run that kept its dense output.
    times : array_like, optional
        Times (the chain's units), shape (T,); default the stored step ends
        (``run.step_times``).
    beads : array_like of int, optional
        Beads, shape (B,); default all. Compressions are given for the contacts between two
        consecutive selected beads.

    Returns
    -------
    xarray.Dataset
        Dimensions ``time``, ``bead`` and ``contact``. Variables ``velocity`` and
        ``displacement`` (time, bead), ``compression`` (time, contact; signed, positive in
        contact), and the chain's ``mass`` (bead), ``exponent``, ``prefactor`` and
        ``precompression`` (contact). Attributes: the unit label and the units of every
        quantity, the method, its tolerances or step, the status, the energy errors and the
        package version (all numbers or strings, so that netCDF takes them).
    """
    try:
        import xarray as xr
    except ImportError as err:
        raise ImportError("run.to_xarray needs xarray: pip install "
                          "'granular-quasiparticles[export]'") from err
    times = run.step_times if times is None else np.asarray(times, dtype=float)
    if times.ndim != 1:
        raise ValueError(f"times must be a 1D array of times; got shape {times.shape}")
    n = run.chain.n_beads
    beads = np.arange(n) if beads is None else np.asarray(beads)
    if beads.ndim != 1 or beads.dtype.kind not in "iu" or beads.size == 0 \
            or beads.min() < 0 or beads.max() >= n:
        raise ValueError(f"beads must be a 1D array of bead indices in 0..{n - 1}; got {beads!r}")
    contacts = beads[:-1][np.diff(beads) == 1]
    velocity = run.velocities(times)[beads].T
    displacement = run.displacements(times)[beads].T
    compression = run.compressions(times)[contacts].T
    c = run.chain
    label = c.units
    attrs = {
        "title": "granular chain run", "units_label": label,
        "time_units": f"time ({label})", "length_units": f"length ({label})",
        "method": run.method, "rtol": _number(run.rtol), "atol": _number(run.atol),
        "dt": _number(run.dt), "status": run.status.value, "stop_reason": run.stop_reason.value,
        "t_end": run.t_end, "energy_error": run.energy_error,
        "energy_error_max": run.energy_error_max, "n_beads": n,
        "package_version": storage.package_version(),
    }
    return xr.Dataset(
        {"velocity": (("time", "bead"), velocity, {"units": f"length/time ({label})"}),
         "displacement": (("time", "bead"), displacement, {"units": f"length ({label})"}),
         "compression": (("time", "contact"), compression, {"units": f"length ({label})"}),
         "mass": (("bead",), c.masses[beads], {"units": f"mass ({label})"}),
         "exponent": (("contact",), c.exponents[contacts]),
         "prefactor": (("contact",), c.prefactors[contacts],
                       {"units": f"energy / length**exponent ({label})"}),
         "precompression": (("contact",), c.precompression[contacts],
                            {"units": f"length ({label})"})},
        coords={"time": ("time", times, {"units": f"time ({label})"}),
                "bead": ("bead", beads.astype(np.int32)),
                "contact": ("contact", contacts.astype(np.int32))},
        attrs=attrs)


def _number(value):
    """``value`` as a float, NaN for None (netCDF attributes hold no None)."""
    return float("nan") if value is None else float(value)
