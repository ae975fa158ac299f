"""
The event timeline, and selecting from it
=========================================

Steel beads whose contact exponent rises from 3.0 to 3.5 at bead 50 (docs/model.md §7, study
2). The wave that reaches the interface is mostly transmitted, but not at once: a gap opens at
the interface, the beads beside it fly freely, two of them collide alone, and the gaps close
much later, which launches a delayed secondary pulse. Every detector of the default
:class:`quasiparticle.Analysis` writes its findings into one time-ordered table, the timeline
(its schema is in :mod:`quasiparticle.detector`), and :func:`quasiparticle.select` cuts it by
event kind, by bead range and by time window. Times are in seconds (the chain is in SI units)
and printed in milliseconds.
"""

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import quasiparticle as qp
import sim

chain, state = sim.DISSERTATION_SI.scene("interface", n1=3.0, n2=3.5, at=50, n_beads=150)
analysis = qp.Analysis()
run = sim.simulate(chain, state, rtol=1e-10, stop=sim.PulseReaches(135), observers=[analysis])
timeline = analysis.timeline
print(f"{run.message} at t = {run.t_end * 1e3:.2f} ms; {len(timeline)} events")
print(pd.crosstab(timeline["kind"], timeline["source"]).to_string())

# %%
# By kind and bead range
# ----------------------
# ``kind`` takes one kind or a list of them (:data:`quasiparticle.EVENT_KINDS`), ``beads`` an
# inclusive bead range: an event is kept when the beads it concerns meet the range, and a gap
# event concerns the two beads of its contact (contact ``i`` joins beads ``i`` and ``i + 1``).
# Here, every gap event whose beads meet 49 to 51: those of contacts 48 to 51, around the
# interface. A gap opens where the compression of a contact crosses zero, located on the dense
# output between step ends (docs/model.md §5); ``velocity`` is the beads' approach speed
# ``v_i - v_{i+1}`` at that moment, in m/s (negative: they part).
gaps = qp.select(timeline, kind=["gap_open", "gap_close"], beads=(49, 51))
print(gaps.assign(t_ms=gaps["t"] * 1e3)[["t_ms", "kind", "contact", "first", "last", "velocity"]]
      .head(12).to_string(index=False, float_format=lambda x: f"{x:.4g}"))

# %%
# A selection is a plain DataFrame, so pandas does the rest. The interface contact, 49
# (between beads 49 and 50), opens at ``t1``, just after the passing pulse has left gaps at
# the contacts before it; it closes when bead 49 catches up with bead 50 (a collision of
# those two beads alone) and opens again at once.
contact_49 = gaps[gaps["contact"] == 49]
t1 = contact_49["t"].iloc[0]
print(contact_49.assign(t_ms=contact_49["t"] * 1e3)[["t_ms", "kind", "velocity"]]
      .to_string(index=False, float_format=lambda x: f"{x:.4g}"))

# %%
# By time window
# --------------
# ``window`` is an inclusive time window in the run's time unit (here seconds). Over the 4 ms
# after ``t1``, anywhere in the chain, the gaps spread to the right one contact after
# another, while the wave's energy waits on the far side of the open interface.
after = qp.select(timeline, kind=["gap_open", "gap_close"], window=(t1, t1 + 4e-3))
print(f"contact 49 opens at t1 = {t1 * 1e3:.3f} ms; in the next 4 ms:")
print(after.assign(t_ms=after["t"] * 1e3)[["t_ms", "kind", "contact"]]
      .to_string(index=False, float_format=lambda x: f"{x:.3f}"))

# %%
# The three selections together: the gaps around the interface that close after ``t1``. After
# the collision at contact 49, contact 50 closes (bead 50 strikes the second medium and starts
# the secondary pulse), then 51 and 52; contacts 48 to 46 on the left close only some 25 ms later,
# when the reflection starts (the sequence of docs/model.md §9, C6.9).
closing = qp.select(timeline, kind="gap_close", beads=(47, 52), window=(t1, run.t_end))
print(closing.assign(t_ms=closing["t"] * 1e3)[["t_ms", "kind", "contact"]]
      .to_string(index=False, float_format=lambda x: f"{x:.3f}"))


# %%
# The gaps as bars
# ----------------
# Pairing each contact's openings with its next closing gives the times it stays open: a
# chart of the gaps around the interface. A gap still open at the end of the run is drawn to
# ``t_end``.
def open_intervals(events, contact, t_end):
    """The (start, end) times during which ``contact`` is open, from its gap events."""
    rows = events[events["contact"] == contact].sort_values("t")
    intervals, opened = [], None
    for t, kind in zip(rows["t"], rows["kind"], strict=True):
        if kind == "gap_open":
            opened = t
        elif opened is not None:
            intervals.append((opened, t))
            opened = None
    if opened is not None:
        intervals.append((opened, t_end))
    return intervals


contacts = np.arange(44, 57)
gap_events = qp.select(timeline, kind=["gap_open", "gap_close"], beads=(44, 57))
colours = {3.0: "C1", 3.5: "C0"}
fig, ax = plt.subplots(figsize=(7, 4), constrained_layout=True)
for contact in contacts:
    bars = [(start * 1e3, (end - start) * 1e3)
            for start, end in open_intervals(gap_events, contact, run.t_end)]
    n = float(chain.exponents[contact])
    ax.broken_barh(bars, (contact - 0.35, 0.7), color=colours[n],
                   label=f"contacts of n = {n}" if contact in (44, 56) else None)
ax.axhline(49.5, color="k", ls="--", lw=1, label="interface (bead 50 is the first of n = 3.5)")
ax.set(xlabel="time (ms)", ylabel="contact i (joins beads i and i + 1)",
       yticks=contacts[::2], xlim=(0, run.t_end * 1e3), ylim=(43, 60.5),
       title="open gaps around the 3.0 → 3.5 interface")
ax.legend(loc="upper center", ncol=3, frameon=False, fontsize="small")
plt.show()

# %%
# The pulse's arrival, from the ``excite`` events
# -----------------------------------------------
# A bead is excited when its overlap with a neighbour exceeds 0.1% of the largest overlap
# (docs/model.md §5). The first ``excite`` event of each bead is when the wave reached it: the
# slope of this line is the time per bead, which grows some fivefold behind the interface:
# in the SI convention every contact has the same prefactor (docs/model.md §2), so at
# overlaps of micrometres the larger exponent is the softer contact and its wave the slower.
excite = qp.select(timeline, kind="excite", beads=(0, 135))
arrival = excite.groupby("bead")["t"].min()
per_bead_1 = np.polyfit(arrival.index[10:48], arrival.to_numpy()[10:48], 1)[0]
per_bead_2 = np.polyfit(arrival.index[60:130], arrival.to_numpy()[60:130], 1)[0]
print(f"time per bead: {per_bead_1 * 1e3:.3f} ms (n = 3.0), {per_bead_2 * 1e3:.3f} ms (n = 3.5)")

fig, ax = plt.subplots(figsize=(7, 3.5), constrained_layout=True)
ax.plot(arrival.index, arrival.to_numpy() * 1e3, ".", ms=3, label="first excite event")
ax.axvline(50, color="k", ls="--", lw=1, label="interface")
ax.set(xlabel="bead index", ylabel="time (ms)", title="when the wave reaches each bead")
ax.legend(frameon=False)
plt.show()
