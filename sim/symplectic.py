"""Fixed-step symplectic splitting schemes for ``m u'' = F(u)``.

Each scheme alternates kicks ``v += c h a(q)`` and drifts ``q += d h D v`` (``D`` takes the
velocity differences, so the drift moves the relative coordinates of :mod:`sim.model`
exactly as it moves the displacements and keeps overlaps accurate). They share the step
protocol of :mod:`sim.integrators` and the dense output of :mod:`sim.dense`, which the
driver builds from ``u, v, a`` and the jerk at both step ends.

- ``verlet``: velocity Verlet, order 2, one force evaluation a step (kick-drift-kick, the last
  kick's forces reused).
- ``pefrl``: the position-extended Forest-Ruth-like scheme of Omelyan, Mryglod & Folk (2002),
  order 4, four evaluations.
- ``blanes_moan``: the 6-stage optimised Runge-Kutta-Nystrom scheme SRKN6b of Blanes & Moan
  (2002), order 4, six evaluations (kick first and last, forces reused).

Contact onset is not smooth (the force ~ overlap**(n-1)), so the observed order on a real
scene is lower than the nominal one. Measured on a 20-bead Hertz chain struck at unit speed
(final velocities against a tight DOP853 run, dt = T/1000 ... T/8000, T = 20): velocity
Verlet 2.0, PEFRL 2.2, Blanes-Moan 1.8; on a smooth (gap-free, precompressed) chain they
show their nominal 2, 4, 4 (tests/test_symplectic.py). The error comes from the steps in
which a contact opens or closes fast (the striker's first touch, the struck end's
fragmentation), which is where refining the step pays (``contact_substeps``).
"""

from __future__ import annotations

import numpy as np

from sim.compiled import Kernel, crossing_segments
from sim.dense import differences
from sim.integrators import Integrator, StepStatus
from sim.window import Probe, Scheme, WindowedStepper


class Splitting(Integrator):
    """A symmetric kick/drift composition with fixed step ``dt`` (scaled units).

    Subclasses set ``kicks`` and ``drifts`` (fractions of the step) and ``kick_first``; the
    last step is shortened to land on ``t_bound``. ``compiled=True`` takes the steps in the
    numba loop of :mod:`sim.window` (``window=True`` moves the event-driven active window, else
    the whole chain is integrated); ``compiled=False`` uses the NumPy kernels, whole chain.
    ``pace`` (compiled only), ``(periods, reference)`` of :func:`sim.guards.pace_periods`: the
    step follows the stiffest contact being integrated, ``dt`` being the step of a contact of
    period ``reference`` (:meth:`sim.window.WindowedStepper.set_pace`).
    """

    kicks: tuple = ()
    drifts: tuple = ()
    kick_first = True
    order = 0

    def __init__(self, system, t0, z0, t_bound, *, dt, compiled=True, contact_substeps=1,
                 window=False, pace=None):
        super().__init__(system, t0, z0, t_bound, rtol=None, atol=None)
        if not dt > 0 or not np.isfinite(dt):
            raise ValueError(f"dt must be a positive, finite step; got {dt}")
        self.dt = float(dt)
        if isinstance(contact_substeps, bool) or not isinstance(contact_substeps, int) \
                or contact_substeps < 1:
            raise ValueError(f"contact_substeps must be an integer >= 1; got {contact_substeps!r}")
        self.contact_substeps = contact_substeps
        self._n_refined = 0
        # the walls as the crossing rule reads them (sim.compiled.Kernel): only whether each is there
        self._walls = np.zeros(8)
        self._walls[[0, 4]] = (system.left is not None, system.right is not None)
        self._segments = np.empty((system.n_beads, 2), dtype=np.int64)   # the parts to retake
        self._acc = None   # forces at the current state, kept when the last stage was a kick
        self._stages = _interleave(self.kicks, self.drifts, self.kick_first)
        self.stepper = None
        if (window or pace is not None) and not compiled:
            raise ValueError("the active window and paced steps run in the compiled kernel: "
                             "pass compiled=True")
        if compiled:
            # a kernel of its own: the loop keeps its forces in the kernel's buffers between
            # calls, which the system's kernel (energies, step-end records) would overwrite
            self.stepper = WindowedStepper(Kernel(system.chain), self.z, self.t, window=window)
            self._kinds = np.array([0 if kind == "kick" else 1 for kind, _ in self._stages])
            self._coefs = np.array([c for _, c in self._stages])
            self._scheme = Scheme.of(self._kinds, self._coefs)
            self._fev_seen = 0
            if pace is not None:
                self.stepper.set_pace(*pace, self.dt)

    @classmethod
    def evaluations_per_step(cls) -> int:
        """Force evaluations of a step once running: one per kick, less one when the
        composition starts and ends with a kick (the last kick's forces are the next first's)."""
        ends = cls.kick_first and len(cls.kicks) > len(cls.drifts)
        return len(cls.kicks) - int(ends)

    @property
    def n_refined(self) -> int:
        """Steps retaken in sub-steps because a contact opened or closed."""
        return self.stepper.n_refined if self.stepper is not None else self._n_refined

    def _step_impl(self):
        if self.stepper is not None:
            self._run_compiled(self.t_bound, 1, None)
            self.stepper.materialize()
            return True, None
        remaining = self.t_bound - self.t
        # the last step lands on t_bound; a rounding sliver joins the step before it
        last = remaining <= self.dt * (1 + 1e-9)
        h = remaining if last else self.dt
        z = self._numpy_advance(self.z.copy(), h)
        if self.contact_substeps > 1:
            z = self._refine(self.z, z, h)
        self.z = z
        self.t = self.t_bound if last else self.t + h
        return True, None

    def advance(self, t_stop, max_steps, probe_beads=None, probe_out=None):
        """Take up to ``max_steps`` steps towards ``t_stop`` (<= ``t_bound``) in the compiled loop.

        Coasting coordinates are left stale (``stepper.materialize()`` brings them up to
        date). Returns the flag of :func:`sim.window.advance`; ``probe_out`` receives a row of
        probe samples per step.
        """
        probe = None if probe_beads is None or len(probe_beads) == 0 else Probe(probe_beads,
                                                                                probe_out)
        done, flag = self._run_compiled(min(t_stop, self.t_bound), max_steps, probe)
        if done:
            self.n_steps += done
            if self.t >= self.t_bound:
                self.status = StepStatus.FINISHED
        return done, flag

    def _run_compiled(self, t_stop, max_steps, probe):
        done, flag = self.stepper.advance(t_stop, max_steps, self.dt, self._scheme,
                                          self.contact_substeps, probe)
        self.system.n_fev += self.stepper.n_fev - self._fev_seen
        self._fev_seen = self.stepper.n_fev
        if done:
            self.t_old = self.t if done == 1 else None
            self.t = self.stepper.t
        return done, flag

    def _refine(self, z_old, z_new, h):
        """``z_new`` with the parts of the chain around its contact crossings retaken in
        sub-steps (:func:`sim.compiled.crossing_segments`, the rule of the compiled loop):
        the whole chain is sub-stepped and the parts are taken from it."""
        segments = self._segments
        count = crossing_segments(z_old, z_new, 0, self.system.n_beads, self.system.delta,
                                  self.system.w_ext, self._walls, h, segments)
        if count == 0:
            return z_new
        self._n_refined += 1
        acc_new, self._acc = self._acc, None
        z_fine = z_old.copy()
        for _ in range(self.contact_substeps):
            z_fine = self._numpy_advance(z_fine, h / self.contact_substeps)
        acc_fine = self._acc
        for a, b in segments[:count]:
            z_new[2 * a:2 * b + 1] = z_fine[2 * a:2 * b + 1]
            if acc_new is not None and acc_fine is not None:
                acc_new[a:b] = acc_fine[a:b]
        self._acc = acc_new if acc_fine is not None else None
        return z_new

    def _numpy_advance(self, z, h):
        """One composition of step ``h`` applied to ``z`` in place (NumPy); returns ``z``."""
        q, v = z[0::2], z[1::2]
        acc = self._acc
        for kind, c in self._stages:
            if kind == "kick":
                if acc is None:
                    self.system.n_fev += 1
                    acc = self.system.accelerations(z)
                v += c * h * acc
            else:
                q += c * h * differences(v)
                acc = None
        self._acc = acc
        return z


def _interleave(kicks, drifts, kick_first):
    first, second = (kicks, drifts) if kick_first else (drifts, kicks)
    names = ("kick", "drift") if kick_first else ("drift", "kick")
    out = []
    for k in range(len(first)):
        out.append((names[0], first[k]))
        if k < len(second):
            out.append((names[1], second[k]))
    return out


class Verlet(Splitting):
    name, order = "verlet", 2
    kicks, drifts = (0.5, 0.5), (1.0,)


_XI, _LAMBDA, _CHI = 0.1786178958448091, -0.2123418310626054, -0.06626458266981849


class PEFRL(Splitting):
    name, order = "pefrl", 4
    kick_first = False
    drifts = (_XI, _CHI, 1.0 - 2.0 * (_CHI + _XI), _CHI, _XI)
    kicks = (0.5 * (1.0 - 2.0 * _LAMBDA), _LAMBDA, _LAMBDA, 0.5 * (1.0 - 2.0 * _LAMBDA))


_B1, _B2, _B3 = 0.0829844064174052, 0.396309801498368, -0.0390563049223486
_A1, _A2 = 0.245298957184271, 0.604872665711080


class BlanesMoan(Splitting):
    name, order = "blanes_moan", 4
    kicks = (_B1, _B2, _B3, 1.0 - 2.0 * (_B1 + _B2 + _B3), _B3, _B2, _B1)
    drifts = (_A1, _A2, 0.5 - (_A1 + _A2), 0.5 - (_A1 + _A2), _A2, _A1)


#: The fixed-step schemes, by name (they take ``dt``, not tolerances).
FIXED_STEP_METHODS = {cls.name: cls for cls in (Verlet, PEFRL, BlanesMoan)}
