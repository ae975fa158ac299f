"""The increasing exponent interface 3.0 -> 3.5 (docs/model.md §7.2): gaps open, beads fly, gaps
close."""

from __future__ import annotations

import numpy as np

import quasiparticle as qp
import sim
from paper_figures.context import subplots
from paper_figures.style import PALETTE, TEXT
from quasiparticle.plots import (
    EVENT_MARKER_SIZE,
    EVENT_MARKERS,
    VELOCITY_COLOURS,
    velocity_colorbar,
    velocity_norm,
)
from quasiparticle.waves import reflection_ratio
from studies.interface import MARGIN, scene_run_with_events, snapshot_pulses

NAME = "interface_up"
CAPTION = """Interface 3.0 → 3.5 at bead 50 (SI, dotted): (a) velocities, (b) contact compressions,
(c) the chain at each gap opening ▼, closing ▲, (d) space-time; late closings send small pulses."""
#: Contacts watched on each side of the interface contact (which joins beads at-1 and at).
SIDE = 1
#: Beads shown on each side of the interface in the event snapshots.
ZOOM = 8
#: Line colours and styles of the watched contacts (left of, at, right of the interface):
#: none of them an event's colour.
CONTACT_LINES = ((PALETTE[0], "-"), (PALETTE[3], "-"), ("0.4", "--"))
#: Area (points squared) of the event markers: the space-time diagram's.
MARKER_AREA = EVENT_MARKER_SIZE


def _pulse_peaks(chain, state, at):
    """The two foremost transmitted pulses and the strongest reflected one of a snapshot."""
    pulses = snapshot_pulses(chain, state)
    right = sorted((p for p in pulses if p["direction"] > 0 and p["first"] >= at),
                   key=lambda p: -p["position"])
    left = [p for p in pulses if p["direction"] < 0 and MARGIN <= p["first"] and p["last"] < at]
    reflected = max(left, key=lambda p: p["energy"]) if left else None
    return right[:2], reflected


def compute(ctx) -> dict:
    """The run of the scene "interface-up" and its gap events on the interface contacts, with
    the snapshots, compressions and peak ratios drawn (SI: s, m, m/s)."""
    found = scene_run_with_events("interface-up")
    scene, run, timeline = found["scene"], found["run"], found["timeline"]
    chain, at = scene.chain, scene.interface
    contacts = np.arange(at - 1 - SIDE, at + SIDE)
    events = timeline[timeline["source"] == "gaps"]
    events = events[events["contact"].isin(contacts)].reset_index(drop=True)
    events["contact"] = events["contact"].astype(int)

    # (a) before and after: the incoming pulse, then (when the reflection passes bead at/2)
    # the leading and secondary transmitted pulses and the reflected one
    t_arrive = float(events["t"].iloc[0])
    t_after = reflection_ratio(run, at // 2)["t_out"]
    after = sim.State(run.displacements(t_after), run.velocities(t_after))
    (lead, *second), reflected = _pulse_peaks(chain, after, at)
    named = [(lead, "leading"), *((p, "secondary") for p in second), (reflected, "reflected")]
    # amplitudes from the peak velocities of single beads (refined on the dense output)
    probe_right, probe_left = at + 10, at // 2
    _, v_lead = qp.peak(run, probe_right)
    t_passed = qp.peak(run, probe_right + 10)[0]
    _, v_second = qp.peak(run, probe_right, after=t_passed)

    # (b) the signed compression of the interface contacts
    times = np.linspace(0.6 * t_arrive, run.t_end, 1500)
    compression = run.compressions(times)

    # (c) the chain near the interface at each event (one row per event)
    shown = np.arange(at - ZOOM, at + ZOOM)
    v0 = float(scene.state.v.max())
    interface = events[events["contact"] == at - 1]
    t_open = float(interface.loc[interface["kind"] == "gap_open", "t"].iloc[0])
    t_close = float(interface.loc[(interface["kind"] == "gap_close") & (interface["t"] > t_open),
                                  "t"].iloc[0])
    return {"run": run, "at": at, "n_beads": chain.n_beads, "contacts": contacts,
            "exponents": chain.exponents[contacts], "events": events,
            "snapshots": [(t, label, run.velocities(t))
                          for t, label in ((0.75 * t_arrive, "before"), (t_after, "after"))],
            "named": [(p["peak"], p["v_peak"], label) for p, label in named if p is not None],
            "probe_right": probe_right, "probe_left": probe_left,
            "peak_ratio": v_second / v_lead,
            "reflection": reflection_ratio(run, probe_left)["ratio"],
            "times": times, "compression": {c: compression[c] for c in contacts},
            "shown": shown, "v_events": run.velocities(events["t"].to_numpy())[shown].T / v0,
            "t_open": t_open, "t_close": t_close}


def plot(data, axes=None):
    """The four panels; ``axes``, if given, a 2 x 2 array of them."""
    run, at, events, contacts = data["run"], data["at"], data["events"], data["contacts"]
    ms = 1e3
    fig, axes = subplots(axes, 2, 2, width=TEXT, aspect=0.9)
    (snap, gap), (strobe, spacetime) = axes

    # (a) before and after: the incoming pulse, then the leading and secondary transmitted
    # pulses and the reflected one
    beads = np.arange(data["n_beads"])
    for (t, label, v), colour in zip(data["snapshots"], (PALETTE[0], PALETTE[3]), strict=True):
        snap.plot(beads, v * ms, color=colour, label=f"{label}: $t$ = {t * ms:.1f} ms")
    for peak, v_peak, label in data["named"]:
        snap.annotate(label, (peak, v_peak * ms), xytext=(4, 0), textcoords="offset points",
                      va="bottom" if v_peak > 0 else "center")
    snap.text(0.02, 0.98, f"peak ratios (beads {data['probe_right']}, {data['probe_left']}):\n"
              f"secondary/leading {data['peak_ratio']:.3f}\n"
              f"reflected/incoming {data['reflection']:.3f}", transform=snap.transAxes, va="top")
    snap.axvline(at - 0.5, color="k", ls=":", lw=0.8)
    snap.set_yscale("symlog", linthresh=0.1)
    snap.set(xlabel="bead index", ylabel="velocity (mm/s, symlog)", ylim=(-200, 1e5),
             title="(a) velocities before and after")
    snap.legend(loc="lower right").set_in_layout(False)

    # (b) the signed compression of the interface contacts, with the detected events
    times = data["times"]
    for c, n, (colour, style) in zip(contacts, data["exponents"], CONTACT_LINES, strict=True):
        gap.plot(times * ms, data["compression"][c] * 1e6, color=colour, ls=style,
                 label=f"beads {c}|{c + 1}, $n = {n:g}$")
    for kind in ("gap_open", "gap_close"):
        rows = events[events["kind"] == kind]
        marker, colour = EVENT_MARKERS[kind]
        gap.scatter(rows["t"] * ms, np.zeros(len(rows)), marker=marker, s=MARKER_AREA, color=colour,
                    edgecolor="k", linewidths=0.6, zorder=4, label=kind.replace("_", " "))
    gap.axhline(0, color="0.5", lw=0.6)
    gap.set_yscale("symlog", linthresh=0.1)
    gap.set(xlabel="time (ms)", ylabel="signed compression (µm, symlog)", ylim=(-3e3, 1e6),
            title="(b) the interface contacts")
    gap.legend(loc="upper right").set_in_layout(False)

    # (c) the chain near the interface at each event (one row per event)
    image = strobe.pcolormesh(data["shown"], np.arange(len(events)), data["v_events"],
                              shading="nearest", cmap=VELOCITY_COLOURS, norm=velocity_norm(),
                              rasterized=True)
    for k, row in events.iterrows():
        marker, colour = EVENT_MARKERS[row["kind"]]
        strobe.scatter(row["contact"] + 0.5, k, marker=marker, s=MARKER_AREA, color=colour,
                       edgecolors="k", linewidths=0.6, zorder=3)
    strobe.set_yticks(np.arange(len(events)),
                      [f"{r.t * ms:.2f}, {r.kind.replace('gap_', '')} {r.contact}"
                       for r in events.itertuples()])
    strobe.invert_yaxis()
    strobe.axvline(at - 0.5, color="k", ls=":", lw=0.8)
    strobe.grid(False)
    strobe.set(xlabel="bead index", ylabel="gap event: time (ms), kind, contact",
               title="(c) the chain at each gap event")
    velocity_colorbar(image, strobe)

    # (d) the space-time diagram around the interface with the same events
    qp.plot_timeline(run, events, ax=spacetime, kinds=("gap_open", "gap_close"))
    spacetime.axvline(at - 0.5, color="k", ls=":", lw=0.8)
    spacetime.set_xlim(at - 25, at + 40)
    spacetime.set_title("(d) space-time")
    spacetime.legend(loc="lower right").set_in_layout(False)
    return fig


def key(data) -> str:
    at, contacts, ms = data["at"], data["contacts"], 1e3
    t_open, t_close = data["t_open"], data["t_close"]
    parts = [f"interface gap (beads {at - 1}|{at}) open {(t_close - t_open) * ms:.2f} ms "
             f"({t_open * ms:.2f} -> {t_close * ms:.2f} ms)"]
    parts.append(f"secondary/leading peak {data['peak_ratio']:.3f} (bead {data['probe_right']}), "
                 f"reflected/incoming {data['reflection']:.3f} (bead {data['probe_left']})")
    return "; ".join(parts) + (f"; {len(data['events'])} gap events on contacts "
                               f"{contacts[0]}..{contacts[-1]}")
