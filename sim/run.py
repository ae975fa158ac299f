"""The result of a simulation: final state, dense access, statistics, accuracy and status."""

from __future__ import annotations

import dataclasses
import enum

import numpy as np

from sim import _display, export, plotting, storage
from sim.chain import Chain, Wall
from sim.dense import Step, StepRecord
from sim.model import ChainODE, displacements_from_q
from sim.state import State
from sim.stop import StopReason
from sim.units import Scales

#: The kind and format version of a kept run (:meth:`Run.save`); a file of a newer version
#: is refused with a request to upgrade.
RUN_KIND = "granular-quasiparticles run"
RUN_FORMAT_VERSION = 1
_FIELDS = ("q", "v", "a", "jerk")


class Status(enum.Enum):
    """How a run ended. ``remedy`` says what to change when it did not succeed."""

    SUCCESS = "success"
    INACCURATE = "inaccurate"
    STEP_FAILED = "step_failed"
    NON_FINITE = "non_finite"
    MAX_STEPS = "max_steps"
    MAX_MEMORY = "max_memory"
    INTERRUPTED = "interrupted"
    UNSTABLE = "unstable"

    @property
    def failed(self) -> bool:
        """True for the statuses that :func:`sim.simulate` raises on by default."""
        return self not in (Status.SUCCESS, Status.INACCURATE)

    @property
    def remedy(self) -> str:
        return _REMEDIES[self]


_REMEDIES = {
    Status.SUCCESS: "",
    Status.INACCURATE: "tighten rtol/atol or take a smaller dt (fixed-step schemes), or use a "
                       "higher-order method such as DOP853",
    Status.STEP_FAILED: "tighten rtol/atol or pass a smaller max_step; exponents close to 1 "
                        "make first contacts infinitely stiff",
    Status.NON_FINITE: "tighten rtol/atol or pass a smaller max_step, or take a smaller dt "
                       "(fixed-step schemes); check the chain for extreme prefactors or masses",
    Status.MAX_STEPS: "raise max_steps, shorten t_end, or check that the stop rule can happen",
    Status.MAX_MEMORY: "pass keep='none' with observers that keep only what they need "
                       "(sim.Probe, the detectors), shorten t_end, or raise memory_limit",
    Status.INTERRUPTED: "run again; the steps computed before the interruption are kept",
    Status.UNSTABLE: "the energy error passed 100%, so the scheme blew up: take a smaller dt "
                     "(fixed-step schemes) or tighten rtol/atol",
}


class SimulationError(RuntimeError):
    """A run failed; ``error.run`` holds everything computed up to the failure."""

    def __init__(self, message, run):
        super().__init__(message)
        self.run = run


class AccuracyWarning(UserWarning):
    """A run finished but its energy error exceeds the bound it was given."""


class StepSizeWarning(UserWarning):
    """A fixed step resolves the fastest contact with too few steps (:mod:`sim.guards`)."""


class BudgetWarning(UserWarning):
    """A run is predicted to reach ``max_steps`` or its memory limit before ``t_end``."""


@dataclasses.dataclass(frozen=True)
class Stats:
    """Work done by a run."""

    n_steps: int            #: accepted steps
    n_rejected: int | None  #: rejected step attempts (None where the scheme hides them)
    n_fev: int              #: right-hand-side (force) evaluations by the solver
    n_jev: int              #: Jacobian evaluations
    n_fev_output: int       #: force evaluations for the dense output and energy (one a step)
    wall_time: float        #: seconds
    #: fixed-step schemes: beads integrated per step, on average, and at most (the active
    #: window; the whole chain without it)
    window_mean: float | None = None
    window_widest: int | None = None
    #: fixed-step schemes: steps retaken (in part) in ``contact_substeps`` sub-steps because a
    #: contact opened or closed fast in them
    n_refined: int | None = None
    #: ``method="auto"``: the scheme and step picked, and why
    picked: str | None = None


class Run(_display.Summary):
    """A finished (or failed) simulation.

    Attributes
    ----------
    chain : Chain
        The chain, in the caller's units.
    initial_state, final_state : State
        States at ``t = 0`` and ``t_end`` (caller's units).
    t_end : float
        Where the run ended.
    status : Status
    message : str
        What happened, with the remedy when it did not succeed.
    stop_reason : StopReason
        Why it ended: ``T_END``, the stop rule's reason, ``INTERRUPTED`` or ``FAILURE`` (the
        rule's own words, such as the bead a pulse reached, are in ``message``).
    stats : Stats
    energy_error : float
        Relative total-energy deviation at ``t_end`` (see Notes).
    energy_error_max : float
        Its largest magnitude over all step ends.
    method, rtol, atol, dt :
        How it was integrated: tolerances (scaled units) of an adaptive scheme, or the step
        ``dt`` (caller's time units) of a fixed-step one; the others are None.

    Notes
    -----
    The energy error is ``(E(t) - E(0)) / E_moving`` with ``E_moving`` the energy in motion:
    the larger of the energy put in (the initial total energy minus that of the chain at rest,
    ``u = v = 0``) and the largest kinetic energy the run reaches. A precompression that is
    released (a compressed pair flying apart) counts through the kinetic energy; one held
    statically does not dilute the error. A scene started at rest (driven by external forces,
    or a precompressed chain left alone) is measured against the larger of its largest kinetic
    energy and its initial total energy. The dissertation's figure, the relative change of the
    kinetic energy between the start and a steady state, is :meth:`kinetic_energy_change`.
    """

    def __init__(self, *, chain: Chain, initial_state: State, scales: Scales, system: ChainODE,
                 records: list[StepRecord], dense: bool, t_end: float, final_record: StepRecord,
                 status: Status, message: str, stop_reason: StopReason, stats: Stats,
                 energy_error: float, energy_error_max: float, method: str, rtol: float | None,
                 atol: float | None, dt: float | None = None):
        self.chain = chain
        self.initial_state = initial_state
        self.scales = scales
        self._system = system
        self._records = records
        self._times = np.array([r.t for r in records]) * scales.time
        self.dense = dense
        self.t_end = t_end
        self._final = final_record
        self.status = status
        self.message = message
        self.stop_reason = stop_reason
        self.stats = stats
        self.energy_error = energy_error
        self.energy_error_max = energy_error_max
        self.method, self.rtol, self.atol, self.dt = method, rtol, atol, dt

    def _display(self):
        """Name and key numbers for ``repr`` and the notebook display (:mod:`sim._display`)."""
        seconds = _display.si_units(self.chain.units)["time"]
        how = [("rtol", f"{self.rtol:.3g}")] if self.rtol is not None else []
        if self.dt is not None:
            how.append(("dt", _display.number(self.dt, seconds)))
        return "Run", [("method", self.method), *how, ("status", self.status.value),
                       ("stop_reason", self.stop_reason.value),
                       ("t_end", f"{self.t_end:.6g}{' ' + seconds if seconds else ''}"),
                       ("steps", str(self.stats.n_steps)),
                       ("energy_error", f"{self.energy_error:.2e}"),
                       ("N", str(self.chain.n_beads)), ("keep", "dense" if self.dense else "none"),
                       _display.units_row(self.chain.units)]

    # ------------------------------------------------------------------ access
    @property
    def final_state(self) -> State:
        """State at ``t_end`` in the caller's units.

        Raises ``ValueError`` when that state is not finite (a run that overflowed), naming
        how the run ended and its remedy; the steps before it stay readable.
        """
        u, v = self._to_user_u(self._final), self._final.v * self.scales.velocity
        if not (np.all(np.isfinite(u)) and np.all(np.isfinite(v))):
            raise ValueError(f"the final state at t = {self.t_end:.6g} is not finite: the run "
                             f"ended {self.status.value} ({self.message}); the steps before it "
                             f"are still in run.step_times and the dense output")
        return State(u, v)

    @property
    def nbytes(self) -> int:
        """Memory held by the stored dense output, in bytes."""
        return sum(r.nbytes for r in self._records)

    @property
    def step_times(self) -> np.ndarray:
        """Step end times kept in the dense output, from 0 (caller's units), shape (K,)."""
        self._need_dense()
        return self._times[self._times <= self.t_end].copy()

    def step_velocities(self, beads=None) -> np.ndarray:
        """Velocities at the stored step ends (caller's units), shape (len(beads), K).

        Column ``k`` belongs to ``step_times[k]``; cheap (no interpolation), for locating
        features before refining them on the dense output.
        """
        self._need_dense()
        sel = slice(None) if beads is None else beads
        k = len(self.step_times)
        return np.stack([r.v[sel] for r in self._records[:k]], axis=-1) * self.scales.velocity

    @property
    def n_stored_steps(self) -> int:
        """Number of steps in the dense output (``len(step_times) - 1``)."""
        return len(self.step_times) - 1 + int(self._times[-1] > self.t_end)

    def step(self, k) -> Step:
        """Stored step ``k`` (1-based, spanning ``step_times[k-1]`` to ``step_times[k]``)."""
        self._need_dense()
        if not 1 <= k <= self.n_stored_steps:
            raise ValueError(f"k must lie in 1..{self.n_stored_steps}; got {k}")
        old, new = self._records[k - 1], self._records[k]
        last = new.t * self.scales.time >= self.t_end
        return Step(k, old, new, self.scales, self._system.delta,
                    t_end=self.t_end if last else None)

    def steps(self):
        """Iterate over the stored steps as :class:`sim.dense.Step` (for offline analysis)."""
        for k in range(1, self.n_stored_steps + 1):
            yield self.step(k)

    def _to_user_u(self, record):
        return displacements_from_q(record.q) * self.scales.length

    def _need_dense(self):
        if not self.dense:
            raise ValueError("this run kept no dense output; simulate(..., keep='dense') keeps it")

    def _at(self, t, units, evaluate):
        """Evaluate ``evaluate(step, t_user)`` at times ``t`` given in ``units``."""
        self._need_dense()
        unit = self.scales.units(units)
        t_arr = np.asarray(t, dtype=float) * unit.time
        flat = np.atleast_1d(t_arr)
        if np.any(~np.isfinite(flat)) or np.any(flat < 0) or np.any(flat > self.t_end * (1 + 1e-12)):
            raise ValueError(f"t must lie in [0, t_end = {self.t_end / unit.time!r}] "
                             f"({units} units); got values from {flat.min() / unit.time!r} "
                             f"to {flat.max() / unit.time!r}")
        k = np.clip(np.searchsorted(self._times, flat, side="left"), 1, len(self._times) - 1)
        out = None
        for step_index in np.unique(k):
            sel = np.nonzero(k == step_index)[0]
            step = Step(int(step_index), self._records[step_index - 1], self._records[step_index],
                        self.scales, self._system.delta)
            values = evaluate(step, flat[sel])
            if out is None:
                out = np.empty((*values.shape[:-1], flat.size))
            out[..., sel] = values
        return out[..., 0] if t_arr.ndim == 0 else out

    def velocities(self, t, units="user"):
        """Bead velocities at ``t``: shape (N,) for a scalar, (N, len(t)) for an array.

        ``units`` is ``"user"`` (the chain's units), ``"scaled"`` or ``"computer"`` (the
        dissertation's); ``t`` is read in the same units.
        """
        v = self._at(t, units, lambda s, tt: s.velocities(tt))
        return v / self.scales.units(units).velocity

    def displacements(self, t, units="user"):
        """Bead displacements at ``t``, shaped like :meth:`velocities`."""
        return self._at(t, units, lambda s, tt: s.displacements(tt)) / self.scales.units(units).length

    def compressions(self, t, units="user"):
        """Signed compressions ``Delta_i + u_i - u_{i+1}``; shape (N-1,) or (N-1, len(t))."""
        return self._at(t, units, lambda s, tt: s.compressions(tt)) / self.scales.units(units).length

    def overlaps(self, t, units="user"):
        """Contact overlaps ``max(compression, 0)``, shaped like :meth:`compressions`."""
        return np.maximum(self.compressions(t, units), 0.0)

    def kinetic_energy(self, t, units="user"):
        """Kinetic energy per bead, shaped like :meth:`velocities`."""
        v = self.velocities(t, units)
        m = self.chain.masses / self.scales.units(units).mass
        return 0.5 * (m if v.ndim == 1 else m[:, None]) * v**2

    def potential_energy(self, t, units="user"):
        """Potential energy per contact, shaped like :meth:`compressions`."""
        from sim.kernels import contact_potential

        unit = self.scales.units(units)
        c = self.compressions(t, units) * unit.length
        n, a = self.chain.exponents, self.chain.prefactors
        if c.ndim == 2:
            n, a = n[:, None], a[:, None]
        return contact_potential(c, n, a) / unit.energy

    def energy(self, t, units="user"):
        """Total energy (kinetic + contacts + walls - external work) at ``t``."""
        t_arr = np.atleast_1d(np.asarray(t, dtype=float))
        unit = self.scales.units(units)
        energy_scale = self.scales.units("scaled").energy
        out = np.array([self._system.total_energy(self._state_vector(tt * unit.time))
                        for tt in t_arr]) * energy_scale / unit.energy
        return out[0] if np.ndim(t) == 0 else out

    def _state_vector(self, t_user):
        return self._at(t_user, "user", lambda s, tt: s.state_vector(tt[0])[:, None])

    def kinetic_energy_change(self) -> float:
        """``(K(t_end) - K(0)) / K(0)``: the dissertation's accuracy figure (at a steady state)."""
        m = self.chain.masses
        k0 = 0.5 * np.sum(m * self.initial_state.v**2)
        k1 = 0.5 * np.sum(m * self.final_state.v**2)
        return float((k1 - k0) / k0) if k0 > 0 else float("nan")

    # ------------------------------------------------------------------ keeping
    def save(self, path):
        """Keep the run in one ``.npz`` file: the chain, the initial state, every stored
        record of the dense output (losslessly, as kept), the status, statistics and energy
        errors. :func:`load_run` reads it back; ``velocities(t)`` and any analysis are then
        identical to this run's.

        Returns
        -------
        pathlib.Path
            The file written (``.npz`` appended when missing).
        """
        c = self.chain
        arrays = {"masses": c.masses, "exponents": c.exponents, "prefactors": c.prefactors,
                  "precompression": c.precompression, "external_force": c.external_force,
                  "u0": self.initial_state.u, "v0": self.initial_state.v,
                  **_pack_records(self._records, "records"),
                  **_pack_records([self._final], "final")}
        if c.diameters is not None:
            arrays["diameters"] = c.diameters
        meta = {
            "units": c.units, "walls": [None if w is None else dataclasses.asdict(w)
                                        for w in (c.left_wall, c.right_wall)],
            "scales": dataclasses.asdict(self.scales), "dense": self.dense, "t_end": self.t_end,
            "status": self.status.value, "message": self.message,
            "stop_reason": self.stop_reason.value, "stats": dataclasses.asdict(self.stats),
            "energy_error": self.energy_error, "energy_error_max": self.energy_error_max,
            "method": self.method, "rtol": self.rtol, "atol": self.atol, "dt": self.dt,
        }
        return storage.write_archive(path, RUN_KIND, RUN_FORMAT_VERSION, meta, arrays)

    @classmethod
    def load(cls, path) -> Run:
        """The run kept by :meth:`save` at ``path`` (also :func:`sim.load_run`)."""
        meta, arrays = storage.read_archive(path, RUN_KIND, RUN_FORMAT_VERSION)
        left, right = (None if w is None else Wall(**w) for w in meta["walls"])
        chain = Chain(arrays["masses"], arrays["exponents"], arrays["prefactors"],
                      arrays["precompression"], arrays["external_force"], left_wall=left,
                      right_wall=right, diameters=arrays.get("diameters"), units=meta["units"])
        scales = Scales(**meta["scales"])
        return cls(chain=chain, initial_state=State(arrays["u0"], arrays["v0"]), scales=scales,
                   system=ChainODE(scales.scale_chain(chain)),
                   records=_unpack_records(arrays, "records"), dense=meta["dense"],
                   t_end=meta["t_end"], final_record=_unpack_records(arrays, "final")[0],
                   status=Status(meta["status"]), message=meta["message"],
                   stop_reason=_stop_reason(meta["stop_reason"]), stats=Stats(**meta["stats"]),
                   energy_error=meta["energy_error"], energy_error_max=meta["energy_error_max"],
                   method=meta["method"], rtol=meta["rtol"], atol=meta["atol"], dt=meta["dt"])

    def plot(self, ax=None, n_times=400):
        """The run's velocity space-time map: bead index against time, coloured by the velocity
        in the run's units, with a colour bar (:func:`sim.plotting.plot_run`).

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw; default the current Axes (``plt.gca()``).
        n_times : int
            Number of times sampled evenly from 0 to ``t_end``.

        Returns
        -------
        matplotlib.axes.Axes
            The Axes drawn on.
        """
        return plotting.plot_run(self, ax=ax, n_times=n_times)

    def to_xarray(self, times=None, beads=None):
        """The run as an ``xarray.Dataset`` (:func:`sim.export.to_xarray`)."""
        return export.to_xarray(self, times, beads)

    def summary(self) -> dict:
        """One flat row describing the run (for tables)."""
        return {
            "method": self.method, "rtol": self.rtol, "atol": self.atol, "dt": self.dt,
            "status": self.status.value, "stop_reason": self.stop_reason.value,
            "t_end": self.t_end,
            "steps": self.stats.n_steps, "rejected": self.stats.n_rejected,
            "fev": self.stats.n_fev, "jev": self.stats.n_jev,
            "fev_output": self.stats.n_fev_output, "window_mean": self.stats.window_mean,
            "wall_time": self.stats.wall_time, "energy_error": self.energy_error,
            "energy_error_max": self.energy_error_max, "units": self.chain.units,
        }


def load_run(path) -> Run:
    """The run kept by :meth:`Run.save` at ``path``.

    Raises ``FileNotFoundError`` for a missing file, ``ValueError`` for a truncated or damaged
    one and for one written by a newer format version.
    """
    return Run.load(path)


def _pack_records(records, prefix) -> dict:
    """The records as flat arrays: times, and per field the spans' lengths, starts, sizes
    and concatenated values."""
    arrays = {f"{prefix}_t": np.array([r.t for r in records], dtype=float)}
    spans = [r.spans() for r in records]
    for k, field in enumerate(_FIELDS):
        arrays[f"{prefix}_{field}_length"] = np.array([s[k][0] for s in spans], dtype=np.int64)
        arrays[f"{prefix}_{field}_first"] = np.array([s[k][1] for s in spans], dtype=np.int64)
        arrays[f"{prefix}_{field}_size"] = np.array([s[k][2].size for s in spans], dtype=np.int64)
        arrays[f"{prefix}_{field}_values"] = np.concatenate([s[k][2] for s in spans])
    return arrays


def _stop_reason(text: str) -> StopReason:
    # files written before the reason was an enum keep a pulse rule's bead in it
    return StopReason.PULSE_REACHED if text.startswith("pulse reached") else StopReason(text)


def _unpack_records(arrays, prefix) -> list[StepRecord]:
    times = arrays[f"{prefix}_t"]
    columns = []
    for field in _FIELDS:
        sizes = arrays[f"{prefix}_{field}_size"]
        values = np.split(arrays[f"{prefix}_{field}_values"], np.cumsum(sizes)[:-1])
        columns.append(zip(arrays[f"{prefix}_{field}_length"], arrays[f"{prefix}_{field}_first"],
                           values, strict=True))
    return [StepRecord.from_spans(float(t), spans)
            for t, *spans in zip(times, *columns, strict=True)]
