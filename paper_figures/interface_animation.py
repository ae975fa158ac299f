"""An animation of the 3.0 -> 2.5 interface with its events (GIF), and a filmstrip of it (PNG)."""

from __future__ import annotations

import matplotlib.patches as mpatches
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.animation import PillowWriter
from matplotlib.lines import Line2D

import quasiparticle as qp
from paper_figures.context import STYLE, subplots
from studies.interface import scene_run_with_events

NAME = "interface_animation"
CAPTION = """Velocity profile of the 3.0 -> 2.5 interface over time (SI), gap and cluster events listed as
they happen: the GIF beside this PNG, which shows four of its frames (start, first event, mid-events, end)."""
#: Frames of the GIF (quick: fewer) and their rate; pixels per inch of a frame.
FRAMES, QUICK_FRAMES, FPS, GIF_DPI = 96, 48, 12, 80
#: Beads shown before the interface, and beads on each side whose events are listed.
BEHIND, NEAR = 20, 3
#: Lines of the event log (the latest events).
LOG_LINES = 10
PURPLE = "tab:purple"


def describe(event) -> str:
    """One short line for an event of the timeline."""
    kind = str(event.kind)
    if kind.startswith("gap"):
        return f"gap {event.contact}|{event.contact + 1} {'opens' if kind == 'gap_open' else 'closes'}"
    verb = {"cluster_birth": "forms", "cluster_death": "ends", "cluster_merge": "merges",
            "cluster_split": "splits"}[kind]
    return f"collective cluster {verb} ({event.first}-{event.last})"


class Frames:
    """The frames of :func:`compute`'s ``data``: :meth:`setup` draws the static parts on a pair
    of axes (the profile and the event log) and returns an ``update(k)`` that shows frame ``k``."""

    def __init__(self, data):
        self.at, self.events, self.clusters = data["at"], data["events"], data["clusters"]
        self.times, self.t_end, self.beads, self.v = (data[k] for k in ("times", "t_end",
                                                                        "beads", "v"))
        top = float(np.abs(self.v).max())
        self.ylim = (-1.1 * top, 1.1 * top)

    def setup(self, profile, log):
        lo, hi = self.ylim
        profile.axvspan(self.at - 0.5, self.beads[-1] + 0.5, color="0.93", zorder=0)
        profile.axvline(self.at - 0.5, color="k", ls="--", lw=0.9)
        profile.text(self.at - 1.5, 0.9 * hi, "n = 3.0", ha="right", fontsize=9)
        profile.text(self.at + 0.5, 0.9 * hi, "n = 2.5", ha="left", fontsize=9)
        profile.axhline(0, color="0.5", lw=0.6)
        spans = [(c, profile.add_patch(mpatches.Rectangle(
            (c.first - 0.5, lo), c.last - c.first + 1, hi - lo, color=PURPLE, alpha=0.25,
            visible=False))) for c in self.clusters.itertuples()]
        (line,) = profile.plot(self.beads, self.v[:, 0], "-o", color="tab:red", ms=2.5, lw=1.2)
        marks = []
        for e in self.events.itertuples():
            gap = str(e.kind).startswith("gap")
            x = e.contact + 0.5 if gap else 0.5 * (e.first + e.last)
            marker = {"gap_open": "v", "gap_close": "^"}.get(str(e.kind), "o")
            (mark,) = profile.plot(x, 0.88 * lo, marker, color="tab:orange" if gap else PURPLE,
                                   ms=7, visible=False)
            marks.append((e.t, mark))
        profile.set(xlim=(self.beads[0] - 0.5, self.beads[-1] + 0.5), ylim=self.ylim,
                    xlabel="bead index", ylabel="velocity (mm/s)")
        profile.legend(handles=[
            mpatches.Patch(color=PURPLE, alpha=0.25, label="collective cluster"),
            Line2D([], [], color="tab:orange", marker="v", ls="none", label="gap opens"),
            Line2D([], [], color="tab:orange", marker="^", ls="none", label="gap closes"),
            Line2D([], [], color=PURPLE, marker="o", ls="none", label="cluster event")],
            loc="lower right", fontsize=7.5)
        log.set_axis_off()
        log.set_title("events at the interface", fontsize=10)
        rows = [log.text(0.0, 0.95 - 0.095 * j, "", fontsize=8, transform=log.transAxes)
                for j in range(LOG_LINES)]
        lines = [f"{e.t * 1e3:.3f} ms  {describe(e)}" for e in self.events.itertuples()]

        def update(k):
            t = self.times[k]
            line.set_ydata(self.v[:, k])
            profile.set_title(f"t = {t * 1e3:.3f} ms")
            for c, span in spans:
                end = c.t_death if np.isfinite(c.t_death) else self.t_end
                span.set_visible(bool(c.t_birth <= t <= end))
            for t_event, mark in marks:
                mark.set_visible(bool(t_event <= t))
            shown = lines[:int(np.searchsorted(self.events["t"].to_numpy(), t, side="right"))]
            shown = shown[-LOG_LINES:]
            for j, row in enumerate(rows):
                row.set_text(shown[j] if j < len(shown) else "")
                row.set_color("k" if j == len(shown) - 1 else "0.4")
            return [line, *rows]

        update(0)
        return update


def compute(ctx) -> dict:
    """The run of the scene "interface-down", its gap and collective-cluster events near the
    interface, and the velocity profiles (mm/s) at the frames' times (s; fewer when quick)."""
    found = scene_run_with_events("interface-down")
    run, timeline, at = found["run"], found["timeline"], found["scene"].interface
    timeline = timeline[timeline["source"].isin(["gaps", "collective_clusters"])]
    events = qp.select(timeline, beads=(at - NEAR, at + NEAR))
    clusters = found["clusters"]
    arrival = float(events["t"].min()) if len(events) else 0.5 * run.t_end
    n_frames = QUICK_FRAMES if ctx.quick else FRAMES
    times = np.linspace(0.8 * arrival, run.t_end, n_frames)
    beads = np.arange(at - BEHIND, run.chain.n_beads)
    # the PNG's frames: before, during and after the events, and the last
    picks = [0, *np.searchsorted(times, events["t"].quantile([0.0, 0.5])), n_frames - 1] \
        if len(events) else np.linspace(0, n_frames - 1, 4).astype(int)
    return {"at": at, "events": events, "t_end": run.t_end, "times": times, "beads": beads,
            "clusters": clusters[clusters["kind"] == "collective"].reset_index(drop=True),
            "v": run.velocities(times)[beads] * 1e3,            # mm/s, shape (beads, frames)
            "picks": [int(min(k, n_frames - 1)) for k in picks]}


def plot(data, axes=None):
    """Four frames of the GIF; ``axes``, if given, a 4 x 2 array of them (profile, event log)."""
    fig, axes = subplots(axes, 4, 2, figsize=(10, 11), gridspec_kw={"width_ratios": (2.3, 1)})
    frames = Frames(data)
    for (profile, log), k in zip(axes, data["picks"], strict=True):
        frames.setup(profile, log)(k)
    return fig


def animate(data, path):
    """Write the GIF of every frame to ``path``; returns ``path``."""
    frames = Frames(data)
    with plt.rc_context(STYLE):
        fig, (profile, log) = plt.subplots(1, 2, figsize=(10, 4), dpi=GIF_DPI,
                                           gridspec_kw={"width_ratios": (2.3, 1)})
    update = frames.setup(profile, log)
    fig.canvas.draw()
    fig.set_layout_engine("none")   # lay out once, not on every frame
    writer = PillowWriter(fps=FPS)
    with plt.rc_context(STYLE), writer.saving(fig, path, dpi=GIF_DPI):
        for k in range(len(data["times"])):   # one draw per frame (FuncAnimation.save draws twice)
            update(k)
            writer.grab_frame()
    plt.close(fig)
    return path


def key(data) -> str:
    times = data["times"]
    return (f"{len(times)} frames ({times[0] * 1e3:.2f}-{times[-1] * 1e3:.2f} ms, {FPS} fps), "
            f"{len(data['events'])} events shown at the interface")
