"""A run as labelled arrays: an ``xarray.Dataset`` that writes to netCDF or zarr.

``xarray`` is a dependency of the toolkit and netCDF-3 files need nothing more than SciPy; zarr
stores need ``zarr`` (``pip install 'granular-quasiparticles[export]'``). The ``units`` attributes are
CF/UDUNITS strings (:func:`to_xarray`'s notes), so that cf-xarray and pint can read them.
"""

from __future__ import annotations

import numpy as np

from sim import storage
from sim.systems import is_si

#: The CF/UDUNITS units of each quantity (by its dimension) of a chain in SI units; None where
#: no one unit exists (a prefactor's, ``J m-n``, depends on its contact's exponent).
SI_UNITS = {"time": "s", "length": "m", "length/time": "m s-1", "mass": "kg", "dimensionless": "1",
            "energy / length**exponent": None}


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
        ``precompression`` (contact). Attributes: the unit system, the method, its
        tolerances or step, the status, the energy errors and the package version (all
        numbers or strings, so that netCDF takes them).

    Notes
    -----
    Units are CF/UDUNITS strings that cf-xarray and pint read. A chain in SI units (``units``
    ``"SI"``, the sphere builders', or a :class:`sim.Convention`'s name) gets ``m``, ``s``,
    ``m s-1``, ``kg`` and ``1``; its ``prefactor`` (``J m-n``, a unit that depends on each
    contact's exponent) has no ``units`` attribute. A chain in any other unit system
    (``"scaled"``, ``"user"``, ...) gets ``1`` on every quantity: its numbers are
    dimensionless in that system, which the ``unit_system`` attribute names.

    Attributes of every quantity: ``units`` (as above), ``long_name``, ``quantity`` (its
    dimension in words, e.g. ``"length/time"``) and ``unit_system`` (the chain's ``units``).
    Attributes of the dataset: ``unit_system`` and, as before, ``units_label`` (both the
    chain's ``units``), and ``time_units`` and ``length_units``, the units of times and
    lengths in the same CF form (``s`` and ``m``, or ``1``).
    """
    # imported here: at the top it would add some 0.4 s to every `import sim`
    import xarray as xr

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
    si = is_si(label)

    def described(quantity, long_name):
        """The attributes of a quantity of dimension ``quantity`` (a key of ``SI_UNITS``)."""
        attrs = {"long_name": long_name, "quantity": quantity, "unit_system": label}
        if not si:
            attrs["units"] = "1"
        elif SI_UNITS.get(quantity) is not None:
            attrs["units"] = SI_UNITS[quantity]
        return attrs

    attrs = {
        "title": "granular chain run", "unit_system": label, "units_label": label,
        "time_units": SI_UNITS["time"] if si else "1",
        "length_units": SI_UNITS["length"] if si else "1",
        "method": run.method, "rtol": _number(run.rtol), "atol": _number(run.atol),
        "dt": _number(run.dt), "status": run.status.value, "stop_reason": run.stop_reason.value,
        "t_end": run.t_end, "energy_error": run.energy_error,
        "energy_error_max": run.energy_error_max, "n_beads": n,
        "package_version": storage.package_version(),
    }
    return xr.Dataset(
        {"velocity": (("time", "bead"), velocity,
                      described("length/time", "bead velocity")),
         "displacement": (("time", "bead"), displacement,
                          described("length",
                                    "bead displacement from its initial place")),
         "compression": (("time", "contact"), compression,
                         described("length",
                                   "contact compression (signed, positive in contact)")),
         "mass": (("bead",), c.masses[beads], described("mass", "bead mass")),
         "exponent": (("contact",), c.exponents[contacts],
                      described("dimensionless", "contact exponent n")),
         "prefactor": (("contact",), c.prefactors[contacts],
                       described("energy / length**exponent",
                                 "contact prefactor a of V = a delta**n")),
         "precompression": (("contact",), c.precompression[contacts],
                            described("length",
                                      "static precompression of the contact"))},
        coords={"time": ("time", times, described("time", "time")),
                "bead": ("bead", beads.astype(np.int32), {"long_name": "bead index"}),
                "contact": ("contact", contacts.astype(np.int32),
                            {"long_name": "contact index (between bead i and i + 1)"})},
        attrs=attrs)



def _number(value):
    """``value`` as a float, NaN for None (netCDF attributes hold no None)."""
    return float("nan") if value is None else float(value)
