"""
Strike a Hertz chain and draw its velocity map
==============================================

A chain of 100 steel beads (the Hertz exponent ``n = 5/2``) is struck at bead 0 at 0.11 m/s,
in the dissertation's SI convention (docs/model.md §2). The striker's momentum forms one
solitary wave that travels down the chain at constant speed and shape; the beads behind it
come to rest, and the first few rebound. The run stops when the pulse reaches bead 80.
"""

import matplotlib.pyplot as plt
import numpy as np

import quasiparticle as qp
import sim

chain, state = sim.DISSERTATION_SI.scene("uniform", exponent=2.5, n_beads=100)
run = sim.simulate(chain, state, method="DOP853", rtol=1e-10, stop=sim.PulseReaches(80))
print(run.status.value, run.message)
print(f"t_end = {run.t_end * 1e3:.3f} ms, {run.stats.n_steps} steps, "
      f"energy error {run.energy_error:.1e}")

# %%
# The wave's speed between beads 20 and 60, from the times its peak passes them, against
# the continuum (Nesterenko) prediction for the same peak velocity (docs/model.md §6).
speed = qp.wave_speed(run, 20, 60)
continuum = qp.nesterenko_speed(2.5, sim.DISSERTATION_SI.prefactor, sim.DISSERTATION_SI.mass,
                                2 * sim.DISSERTATION_SI.radius, speed["v_last"])
print(f"peak velocity {speed['v_last'] / 0.11:.3f} of the striker's, wave speed "
      f"{speed['speed']:.1f} m/s, continuum {continuum:.1f} m/s")

# %%
# The space-time diagram: bead index against time, coloured by the velocity over the
# striker's speed on a symmetric log scale, so that the weak rebound at the struck end shows
# beside the wave.
fig, ax = plt.subplots(figsize=(7, 4.5), constrained_layout=True)
qp.plots.space_time(run, ax=ax)
ax.set_title("steel Hertz chain struck at 0.11 m/s")
plt.show()

# %%
# Velocity snapshots along the chain: the same pulse at three times.
fig, ax = plt.subplots(figsize=(7, 3), constrained_layout=True)
beads = np.arange(chain.n_beads)
for frac in (0.3, 0.6, 0.9):
    t = frac * run.t_end
    ax.plot(beads, run.velocities(t) / 0.11, label=f"t = {t * 1e3:.2f} ms")
ax.set(xlabel="bead index", ylabel="velocity / striker speed")
ax.legend(frameon=False)
plt.show()
