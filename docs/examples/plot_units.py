"""
The engine's units: one scene in SI and in scaled units
=======================================================

The engine integrates in scaled variables of order one (docs/model.md §2, :mod:`sim.units`):
from bead 0's mass ``M``, contact 0's prefactor ``a0`` and exponent ``n0`` and the striker's
speed ``V``, the length and time units are ``L = (V √(M/a0))^(2/n0)`` and ``T = L/V``. A
tolerance therefore means the same thing whatever units the chain is given in.

Here the dissertation's steel chain (SI: kilograms, metres, seconds) is run as it is, and
again after converting it to the scaled units by hand. The two runs agree to the tolerance
(their step counts differ by a few: the adaptive step control answers rounding-level
differences), and either can be read in the other's units.
"""

import matplotlib.pyplot as plt
import numpy as np

import sim

chain_si, state_si = sim.DISSERTATION_SI.scene("uniform", exponent=2.5, n_beads=60)
scales = sim.Scales.for_scene(chain_si, state_si)
print(f"M = {scales.mass:.4g} kg, L = {scales.length:.4g} m, T = {scales.time:.4g} s, "
      f"V = L/T = {scales.velocity:.4g} m/s")

# %%
# The same chain in the scaled units: bead masses, prefactors and the striker's speed are
# all 1 (up to rounding), and one time unit is T.
chain_scaled = scales.scale_chain(chain_si)
state_scaled = scales.scale_state(state_si)
print("scaled:", chain_scaled.masses[0], chain_scaled.prefactors[0], state_scaled.v[0])

run_si = sim.simulate(chain_si, state_si, rtol=1e-10, stop=sim.PulseReaches(45))
run_scaled = sim.simulate(chain_scaled, state_scaled, rtol=1e-10, stop=sim.PulseReaches(45))
for name, run in (("SI", run_si), ("scaled", run_scaled)):
    print(f"{name:>6}: t_end = {run.t_end:.6g} ({run.chain.units}), {run.stats.n_steps} steps, "
          f"energy error {run.energy_error:.2e}")
print(f"t_end(SI) / T = {run_si.t_end / scales.time:.10f}")

# %%
# Any run reports in the chain's units by default, and in the scaled units or the
# dissertation's "computer units" on request; times are read in the units asked for.
t_scaled = 0.5 * run_scaled.t_end
v_from_si = run_si.velocities(t_scaled, units="scaled")
v_scaled = run_scaled.velocities(t_scaled)
print(f"largest difference of the scaled velocities at t = {t_scaled:.3f} T: "
      f"{np.max(np.abs(v_from_si - v_scaled)):.1e}")
computer = run_si.scales.units("computer")
print(f"one computer time unit = {computer.time:.4g} s; "
      f"t_end = {run_si.t_end / computer.time:.4f} computer units")

# %%
# The two runs, each in its own units, on one pair of axes: bead 30's velocity.
t = np.linspace(0.0, run_scaled.t_end, 300)
fig, ax = plt.subplots(figsize=(6, 3.5), constrained_layout=True)
ax.plot(t, run_scaled.velocities(t)[30], lw=3, alpha=0.4, label="run in scaled units")
ax.plot(t, run_si.velocities(t * scales.time)[30] / scales.velocity, "k--", lw=1,
        label="SI run, converted")
ax.set(xlabel="time / T", ylabel="velocity of bead 30 / V")
ax.legend(frameon=False)
plt.show()
