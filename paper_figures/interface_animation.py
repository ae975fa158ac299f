"""An animation of the 3.0 -> 2.5 interface with its events (GIF), and a filmstrip of it (PNG)."""

from __future__ import annotations

import matplotlib.patches as mpatches
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.animation import PillowWriter
from matplotlib.lines import Line2D

import quasiparticle as qp
from paper_figures.context import subplots
from paper_figures.style import PALETTE, TEXT, figure_size
from quasiparticle.plots import EVENT_MARKERS
from studies.interface import scene_run_with_events

NAME = "interface_animation"
CAPTION = """Velocity profile at the interface 3.0 → 2.5 (SI) over time, its events a row each (the
first on top, the latest larger): four frames of the GIF beside this PNG, which lists the events."""
#: Frames of the GIF (quick: fewer), their rate, and the GIF's pixels per inch (its frames are
#: :data:`paper_figures.style.TEXT` wide, in the house fonts).
FRAMES, QUICK_FRAMES, FPS, GIF_DPI = 96, 48, 12, 120
#: Beads shown before the interface, and beads on each side whose events are listed.
BEHIND, NEAR = 20, 3
#: Lines of the event log (the latest events).
LOG_LINES = 10
#: Colours of the velocity profile and of the collective cluster's span.
PROFILE_COLOUR, CLUSTER_COLOUR = PALETTE[0], PALETTE[4]
#: Marker sizes (points) of the events in the strip: the latest, and the earlier ones.
LATEST, EARLIER = 7.0, 5.0


def describe(event) -> str:
    """One short line for an event of the timeline."""
    kind = str(event.kind)
    if kind.startswith("gap"):
        verb = "opens" if kind == "gap_open" else "closes"
        return f"gap {event.contact}|{event.contact + 1} {verb}"
    verb = {"cluster_birth": "forms", "cluster_death": "ends", "cluster_merge": "merges",
            "cluster_split": "splits"}[kind]
    return f"cluster {verb} ({event.first}-{event.last})"


class Frames:
    """The frames of :func:`compute`'s ``data``: :meth:`setup` draws the static parts of one
    frame (the velocity profile, the strip of events below it, the event log if asked for) and
    returns an ``update(k)`` that shows frame ``k``.

    The strip has one row per event, in the order they happen (the first on top), so that
    events at neighbouring beads do not hide each other: each is marked at its place (a gap
    between its two beads, a cluster at its first bead) once it has happened, the latest
    larger.
    """

    def __init__(self, data):
        self.at, self.events, self.clusters = data["at"], data["events"], data["clusters"]
        self.times, self.t_end, self.beads, self.v = (data[k] for k in ("times", "t_end",
                                                                        "beads", "v"))
        top = float(np.abs(self.v).max())
        self.ylim = (-1.1 * top, 1.1 * top)

    def legend_handles(self) -> list:
        """Legend entries for the collective cluster's span and every event kind shown."""
        handles = [mpatches.Patch(color=CLUSTER_COLOUR, alpha=0.3, lw=0,
                                  label="collective cluster")]
        for kind in dict.fromkeys(self.events["kind"]):
            marker, colour = EVENT_MARKERS[kind]
            handles.append(Line2D([], [], ls="none", marker=marker, color=colour, mec="k",
                                  mew=0.6, ms=EARLIER, label=kind.replace("_", " ")))
        return handles

    def setup(self, profile, strip, log=None):
        """Draw the static parts on the axes ``profile``, ``strip`` (below it) and ``log``
        (optional); returns ``update(k)``, which shows frame ``k`` and returns what changed."""
        lo, hi = self.ylim
        xlim = (self.beads[0] - 0.5, self.beads[-1] + 0.5)
        for ax in (profile, strip):
            ax.axvspan(self.at - 0.5, self.beads[-1] + 0.5, color="0.93", zorder=0)
            ax.axvline(self.at - 0.5, color="k", ls=":", lw=0.8)
        profile.text(self.at - 1.5, 0.97 * hi, "$n = 3.0$", ha="right", va="top")
        profile.text(self.at + 0.5, 0.97 * hi, "$n = 2.5$", ha="left", va="top")
        profile.axhline(0, color="0.5", lw=0.6)
        spans = [(c, profile.add_patch(mpatches.Rectangle(
            (c.first - 0.5, lo), c.last - c.first + 1, hi - lo, color=CLUSTER_COLOUR, alpha=0.3,
            lw=0, visible=False))) for c in self.clusters.itertuples()]
        (line,) = profile.plot(self.beads, self.v[:, 0], "-o", color=PROFILE_COLOUR, ms=2,
                               lw=0.8)
        profile.set(xlim=xlim, ylim=self.ylim, ylabel="velocity (mm/s)")
        profile.tick_params(labelbottom=False)

        marks = []
        for row, e in enumerate(self.events.itertuples()):
            marker, colour = EVENT_MARKERS[str(e.kind)]
            x = e.bead + (0.5 if str(e.kind).startswith("gap") else 0.0)
            (mark,) = strip.plot(x, row, marker, color=colour, mec="k", mew=0.6, ms=EARLIER,
                                 visible=False, clip_on=False)
            marks.append((e.t, mark))
        strip.set(xlim=xlim, ylim=(len(marks) - 0.5, -0.5), yticks=[], xlabel="bead index",
                  ylabel="events\n(in order)")
        strip.grid(False, axis="y")

        rows, lines = [], [f"{e.t * 1e3:.3f} ms  {describe(e)}" for e in self.events.itertuples()]
        if log is not None:
            log.set_axis_off()
            log.set_title("events at the interface")
            rows = [log.text(0.0, 1.0 - 0.07 * j, "", va="top", transform=log.transAxes)
                    for j in range(LOG_LINES)]
        happened = self.events["t"].to_numpy()

        def update(k):
            t = self.times[k]
            line.set_ydata(self.v[:, k])
            profile.set_title(f"$t$ = {t * 1e3:.3f} ms")
            for c, span in spans:
                end = c.t_death if np.isfinite(c.t_death) else self.t_end
                span.set_visible(bool(c.t_birth <= t <= end))
            count = int(np.searchsorted(happened, t, side="right"))
            for j, (_, mark) in enumerate(marks):
                mark.set_visible(j < count)
                mark.set_markersize(LATEST if j == count - 1 else EARLIER)
            shown = lines[:count][-LOG_LINES:]
            for j, row in enumerate(rows):
                row.set_text(shown[j] if j < len(shown) else "")
                row.set_color("k" if j == len(shown) - 1 else "0.4")
            return [line, *(span for _, span in spans), *(mark for _, mark in marks), *rows]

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
    """Four frames of the GIF, without its event log; ``axes``, if given, a 4 x 2 array: rows
    0 and 2 the profiles, rows 1 and 3 their event strips, the frames in reading order."""
    fig, axes = subplots(axes, 4, 2, width=TEXT, aspect=0.8,
                         gridspec_kw={"height_ratios": (2, 1.2, 2, 1.2)})
    frames = Frames(data)
    pairs = [(axes[r, c], axes[r + 1, c]) for r in (0, 2) for c in (0, 1)]
    for (profile, strip), k in zip(pairs, data["picks"], strict=True):
        frames.setup(profile, strip)(k)
    first = pairs[0][0]
    first.legend(handles=frames.legend_handles(), loc="lower right", ncols=2)
    fig.align_ylabels()
    return fig


def animate(data, path):
    """Write the GIF of every frame to ``path`` (:data:`GIF_DPI`); returns ``path``."""
    frames = Frames(data)
    fig = plt.figure(figsize=figure_size(TEXT, 0.5), dpi=GIF_DPI)
    axes = fig.subplot_mosaic([["profile", "log"], ["strip", "log"]],
                              width_ratios=(2.1, 1), height_ratios=(2, 1.2))
    update = frames.setup(axes["profile"], axes["strip"], axes["log"])
    axes["log"].legend(handles=frames.legend_handles(), loc="lower left")
    fig.align_ylabels()
    fig.canvas.draw()
    fig.set_layout_engine("none")   # lay out once, not on every frame
    writer = PillowWriter(fps=FPS)
    with writer.saving(fig, path, dpi=GIF_DPI):
        for k in range(len(data["times"])):   # one draw per frame (FuncAnimation.save draws twice)
            update(k)
            writer.grab_frame()
    plt.close(fig)
    return path


def key(data) -> str:
    times = data["times"]
    return (f"{len(times)} frames ({times[0] * 1e3:.2f}-{times[-1] * 1e3:.2f} ms, {FPS} fps), "
            f"{len(data['events'])} events shown at the interface")
