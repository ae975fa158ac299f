"""
A two-body collision against the analytic contact time
======================================================

Two beads, the first moving at ``v`` onto the second at rest, with the contact energy
``a δⁿ``. The collision is elastic: the beads leave with the two-body velocities
``(m−M)/(m+M) v`` and ``2m/(m+M) v``, and the contact lasts

``τ = (2δ_max/v) √π Γ(1+1/n) / Γ(1/2+1/n)``,  ``δ_max = (μ v²/(2a))^(1/n)``,

with ``μ`` the reduced mass (docs/model.md §5), written out below as ``contact_time``. The
gap detector places the moment the contact opens on the dense output, so the measured
duration can be set against ``τ`` to the solver's tolerance.
"""

import math

import matplotlib.pyplot as plt
import numpy as np

import quasiparticle as qp
import sim


def contact_time(mu, v, n, a):
    """The two-body contact time ``τ`` of docs/model.md §5: reduced mass ``mu``, approach
    speed ``v``, contact energy ``a δⁿ``."""
    delta_max = (mu * v**2 / (2 * a)) ** (1 / n)
    return 2 * delta_max / v * math.sqrt(math.pi) * math.gamma(1 + 1 / n) / math.gamma(0.5 + 1 / n)


a, v = 2.0, 1.0
rows = []
for n in (1.5, 2.0, 2.5, 3.0, 5.0):
    for mass_ratio in (0.25, 1.0, 4.0):
        chain = sim.Chain(masses=[1.0, mass_ratio], exponents=n, prefactors=a)
        gaps = qp.GapEvents()
        run = sim.simulate(chain, sim.striker(chain, v), rtol=1e-11, stop=sim.SteadyState(),
                           observers=[gaps])
        opened = qp.select(gaps.events, kind="gap_open")["t"].iloc[0]
        tau = contact_time(mass_ratio / (1.0 + mass_ratio), v, n, a)
        expected = qp.two_body(1.0, mass_ratio, v, 0.0)
        rows.append((n, mass_ratio, opened, tau,
                     np.max(np.abs(run.final_state.v - expected))))

print(" n     M/m   measured tau   analytic tau   relative diff.   velocity error")
for n, ratio, opened, tau, dv in rows:
    print(f"{n:3.1f}  {ratio:5.2f}  {opened:13.10f}  {tau:13.10f}  {opened / tau - 1:15.1e}  "
          f"{dv:15.1e}")

# %%
# The contact's compression for the equal masses at ``n = 2.5``, run to ``1.5 τ``: it rises
# to ``δ_max``, falls back to zero at ``τ``, where the gap opens, and the beads part.
n = 2.5
tau = contact_time(0.5, v, n, a)
chain = sim.Chain(masses=[1.0, 1.0], exponents=n, prefactors=a)
run = sim.simulate(chain, sim.striker(chain, v), t_end=1.5 * tau, rtol=1e-11)
t = np.linspace(0.0, run.t_end, 400)
fig, ax = plt.subplots(figsize=(6, 3.5), constrained_layout=True)
ax.plot(t, run.compressions(t)[0], label="compression of the contact")
ax.axvline(tau, color="k", ls="--", lw=1, label="analytic contact time τ")
ax.axhline((0.5 * v**2 / (2 * a)) ** (1 / n), color="0.5", ls=":", lw=1, label="δ_max")
ax.axhline(0.0, color="0.8", lw=0.8)
ax.set(xlabel="time", ylabel="compression")
ax.legend(frameon=False, loc="lower left")
plt.show()
