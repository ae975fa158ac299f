"""The cluster genealogy of the 3.0 -> 3.5 interface event, drawn from the library's networkx
graph."""

from __future__ import annotations

from collections import Counter

import networkx as nx
import numpy as np
from matplotlib.lines import Line2D

import quasiparticle as qp
from paper_figures.context import subplots
from paper_figures.style import PALETTE, TEXT
from quasiparticle.plots import EVENT_MARKER_SIZE, EVENT_MARKERS, run_time_axis
from studies.interface import scene_run_with_events

NAME = "genealogy"
CAPTION = """Cluster lives at the interface 3.0 → 3.5 (SI): (a) one bar per life, in order of birth
(label: beads held longest), arrows for splits and merges; (b) their events, numbered by life."""
#: A life belongs to the interface event when it is born within this many beads of the interface.
NEAR = 3
#: The colour of each kind of cluster life's bar, and of the split and merge arrows.
KIND_COLOURS = {"contact": "0.6", "collective": PALETTE[0]}
ARROW_COLOUR = "0.25"
CLUSTER_KINDS = ("cluster_birth", "cluster_merge", "cluster_split", "cluster_death")
#: Marker area (points squared) of the events in both panels: the space-time diagram's.
SIZE = EVENT_MARKER_SIZE


def interface_lives(graph: nx.DiGraph, at: int) -> nx.DiGraph:
    """The lives born within ``NEAR`` beads of bead ``at`` and their parents and heirs."""
    near = {c for c, d in graph.nodes(data=True)
            if d["birth_first"] <= at + NEAR and d["birth_last"] >= at - 1 - NEAR}
    related = set(near)
    for c in near:
        related |= set(graph.predecessors(c)) | set(graph.successors(c))
    return graph.subgraph(related).copy()


def counts(graph: nx.DiGraph) -> dict:
    """Lives, births (lives not split off another), merges and splits of a genealogy."""
    kinds = [d["kind"] for _, _, d in graph.edges(data=True)]
    split_children = {v for u, v, d in graph.edges(data=True) if d["kind"] == "split"}
    lives = graph.number_of_nodes()
    return {"lives": lives, "births": lives - len(split_children),
            "merges": kinds.count("merge"), "splits": kinds.count("split")}


def lane_order(graph: nx.DiGraph) -> list:
    """The lives of ``graph`` in order of birth (time, then first bead): the lanes, top down."""
    return sorted(graph.nodes, key=lambda c: (graph.nodes[c]["t_birth"],
                                              graph.nodes[c]["birth_first"]))


def life_ends(graph: nx.DiGraph) -> dict:
    """How each life of ``graph`` starts and ends: ``{life: (start, end)}``, the start
    "cluster_split" (split off another) or "cluster_birth", the end "cluster_merge" (absorbed),
    "cluster_death" or None (alive at the end of the run)."""
    split = {v for u, v, d in graph.edges(data=True) if d["kind"] == "split"}
    merged = {u for u, v, d in graph.edges(data=True) if d["kind"] == "merge"}
    return {c: ("cluster_split" if c in split else "cluster_birth",
                "cluster_merge" if c in merged else
                None if np.isnan(d["t_death"]) else "cluster_death")
            for c, d in graph.nodes(data=True)}


def draw_genealogy(graph: nx.DiGraph, t_end: float, ax, scale=1e3):
    """Draw ``graph`` with time along x: one lane per life in order of birth (top down), a bar
    from birth to death, the split and merge arrows at their times, and the start and end of
    each life with the event markers of :data:`quasiparticle.plots.EVENT_MARKERS`; the legend
    below the axes.

    The drawing graph has a node at each birth, at each end, and where an edge meets a lane;
    ``scale`` converts the times (1e3: seconds to ms). Returns the lane of each life (0 on top).
    """
    order = lane_order(graph)
    lane = {c: k for k, c in enumerate(order)}
    end = {c: t_end if np.isnan(d["t_death"]) else d["t_death"] for c, d in graph.nodes(data=True)}
    drawing, pos = nx.DiGraph(), {}
    for c, d in graph.nodes(data=True):
        pos[c, "birth"] = (d["t_birth"] * scale, lane[c])
        pos[c, "end"] = (end[c] * scale, lane[c])
        drawing.add_edge((c, "birth"), (c, "end"), kind="life", colour=KIND_COLOURS[d["kind"]])
    for u, v, d in graph.edges(data=True):
        # a split starts the child (its birth node), a merge ends the absorbed life
        head, tail = (((u, d["t"]), (v, "birth")) if d["kind"] == "split"
                      else ((u, "end"), (v, d["t"])))
        for node in (head, tail):
            if node not in pos:
                pos[node] = (d["t"] * scale, lane[node[0]])
        drawing.add_edge(head, tail, kind=d["kind"])
    lives = [(a, b) for a, b, d in drawing.edges(data=True) if d["kind"] == "life"]
    nx.draw_networkx_edges(drawing, pos, edgelist=lives, ax=ax, width=5, arrows=False,
                           edge_color=[drawing.edges[e]["colour"] for e in lives], alpha=0.6,
                           hide_ticks=False)
    links = [(a, b) for a, b, d in drawing.edges(data=True) if d["kind"] != "life"]
    if links:
        nx.draw_networkx_edges(drawing, pos, edgelist=links, ax=ax, width=1.2, arrows=True,
                               arrowstyle="-|>", arrowsize=9, edge_color=ARROW_COLOUR,
                               node_size=SIZE, connectionstyle="arc3,rad=0.15", hide_ticks=False)
    ends = life_ends(graph)
    starts_and_ends = [(kind, pos[c, "birth"]) for c, (kind, _) in ends.items()]
    starts_and_ends += [(kind, pos[c, "end"]) for c, (_, kind) in ends.items() if kind]
    links_of = Counter(d["kind"] for *_, d in graph.edges(data=True))   # merges and splits
    for kind in CLUSTER_KINDS:
        points = np.array([xy for k, xy in starts_and_ends if k == kind]).reshape(-1, 2)
        if len(points):
            marker, colour = EVENT_MARKERS[kind]
            count = links_of[kind.removeprefix("cluster_")]
            ax.scatter(*points.T, marker=marker, s=SIZE, color=colour, edgecolors="k",
                       linewidths=0.6, zorder=4,
                       label=kind.replace("_", " ") + (f" ({count})" if count else ""))
    alive = np.array([pos[c, "end"] for c, (_, kind) in ends.items() if kind is None])
    if len(alive):
        ax.scatter(*alive.reshape(-1, 2).T, marker=">", s=SIZE, color="0.3", zorder=4,
                   label="alive at the end")
    for c in order:
        x, y = pos[c, "birth"]
        ax.text(x, y - 0.25, f"{graph.nodes[c]['first']}-{graph.nodes[c]['last']}", va="bottom")
    kinds = dict.fromkeys(d["kind"] for _, d in graph.nodes(data=True))
    bars = [Line2D([], [], color=KIND_COLOURS[kind], lw=5, alpha=0.6, label=f"{kind} cluster life")
            for kind in kinds]
    markers, _ = ax.get_legend_handles_labels()
    ax.legend(handles=[*bars, *markers], loc="upper center", bbox_to_anchor=(0.5, -0.16),
              ncols=2)
    ax.set_xlim(-0.03 * t_end * scale, 1.03 * t_end * scale)
    ax.set_yticks(range(len(order)), [f"life {k + 1}" for k in range(len(order))])
    ax.set_ylim(len(order) - 0.5, -0.9)
    ax.tick_params(left=True, bottom=True, labelleft=True, labelbottom=True)
    return lane


def compute(ctx) -> dict:
    """The run of the scene "interface-up" (SI), the genealogy of its interface event and the
    cluster events of those lives."""
    found = scene_run_with_events("interface-up")
    run, at, whole = found["run"], found["scene"].interface, found["genealogy"]
    graph = interface_lives(whole, at)
    lives = list(graph.nodes)
    events = qp.select(found["timeline"], kind=CLUSTER_KINDS)
    related = events["other"].isna() | events["other"].isin(lives)
    events = events[events["cluster"].isin(lives) & related]
    return {"run": run, "at": at, "graph": graph, "events": events, "near": counts(graph),
            "every": counts(whole)}


def plot(data, axes=None):
    """The genealogy and the space-time diagram; ``axes``, if given, a pair of them."""
    run, at, graph, events = data["run"], data["at"], data["graph"], data["events"]
    fig, (tree, spacetime) = subplots(axes, 1, 2, width=TEXT, aspect=0.55,
                                      gridspec_kw={"width_ratios": [1.4, 1]})
    lane = draw_genealogy(graph, run.t_end, tree)
    tree.set(xlabel="time (ms)", ylabel="cluster life (label: beads held longest)",
             title=f"(a) lives born near the interface (bead {at})")
    tree.grid(True, axis="x")
    tree.grid(False, axis="y")

    # the same lives' events in space-time, each life's start numbered as its lane
    axis = run_time_axis(run)
    qp.plot_timeline(run, events, ax=spacetime, kinds=CLUSTER_KINDS)
    spacetime.get_legend().remove()   # the genealogy's legend names the same markers
    ends = life_ends(graph)
    for c, k in lane.items():
        start = events[(events["cluster"] == c) & (events["kind"] == ends[c][0])]
        if start.empty:
            continue
        start = start.iloc[0]
        spacetime.annotate(str(k + 1), (start["bead"], axis(start["t"])),
                           xytext=(-5 if k % 2 else 5, 0), textcoords="offset points",
                           ha="right" if k % 2 else "left", va="center")
    spacetime.axvline(at - 0.5, color="k", ls=":", lw=0.8)
    spacetime.set_xlim(0, at + 40)
    spacetime.set_title("(b) their events in space-time")
    return fig


def key(data) -> str:
    near, every = data["near"], data["every"]
    return (f"interface event: {near['lives']} cluster lives, {near['births']} births, "
            f"{near['merges']} merges, {near['splits']} splits (whole run: {every['lives']} lives, "
            f"{every['births']} births, {every['merges']} merges, {every['splits']} splits)")
