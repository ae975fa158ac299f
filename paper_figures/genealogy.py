"""The cluster genealogy of the 3.0 -> 3.5 interface event, drawn from the library's networkx graph."""

from __future__ import annotations

import networkx as nx
import numpy as np
from matplotlib.lines import Line2D

import quasiparticle as qp
from paper_figures.context import subplots
from studies.interface import scene_run_with_events

NAME = "genealogy"
CAPTION = """Cluster genealogy at the exponent interface 3.0 -> 3.5 (SI): one bar per cluster life (label: the
beads it held longest), arrows for splits and merges; right, the same events on the space-time diagram."""
#: A life belongs to the interface event when it is born within this many beads of the interface.
NEAR = 3
EDGE_COLOURS = {"split": "tab:pink", "merge": "tab:brown"}
KIND_COLOURS = {"contact": "tab:blue", "collective": "tab:purple"}
CLUSTER_KINDS = ("cluster_birth", "cluster_merge", "cluster_split", "cluster_death")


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
    return {"lives": graph.number_of_nodes(), "births": graph.number_of_nodes() - len(split_children),
            "merges": kinds.count("merge"), "splits": kinds.count("split")}


def draw_genealogy(graph: nx.DiGraph, t_end: float, ax, scale=1e3):
    """Draw ``graph`` with time along x: one lane per life (ordered by the beads it held
    longest), a bar from birth to death, and the split/merge edges at their times.

    The drawing graph has a node at each birth, at each end, and where an edge meets a lane;
    ``scale`` converts the times (1e3: seconds to ms). Returns the lane of each life.
    """
    order = sorted(graph.nodes, key=lambda c: (0.5 * (graph.nodes[c]["first"] + graph.nodes[c]["last"]),
                                               graph.nodes[c]["t_birth"]))
    lane = {c: k for k, c in enumerate(order)}
    end = {c: t_end if np.isnan(d["t_death"]) else d["t_death"] for c, d in graph.nodes(data=True)}
    drawing, pos = nx.DiGraph(), {}
    for c, d in graph.nodes(data=True):
        pos[c, "birth"] = (d["t_birth"] * scale, lane[c])
        pos[c, "end"] = (end[c] * scale, lane[c])
        drawing.add_edge((c, "birth"), (c, "end"), kind="life", colour=KIND_COLOURS[d["kind"]])
    for u, v, d in graph.edges(data=True):
        # a split starts the child (its birth node), a merge ends the absorbed life
        head, tail = ((u, d["t"]), (v, "birth")) if d["kind"] == "split" else ((u, "end"), (v, d["t"]))
        for node in (head, tail):
            if node not in pos:
                pos[node] = (d["t"] * scale, lane[node[0]])
        drawing.add_edge(head, tail, kind=d["kind"], colour=EDGE_COLOURS[d["kind"]])
    lives = [(a, b) for a, b, d in drawing.edges(data=True) if d["kind"] == "life"]
    nx.draw_networkx_edges(drawing, pos, edgelist=lives, ax=ax, width=5, arrows=False,
                           edge_color=[drawing.edges[e]["colour"] for e in lives], alpha=0.55,
                           hide_ticks=False)
    for kind, colour in EDGE_COLOURS.items():
        links = [(a, b) for a, b, d in drawing.edges(data=True) if d["kind"] == kind]
        if links:
            nx.draw_networkx_edges(drawing, pos, edgelist=links, ax=ax, width=1.6, arrows=True,
                                   arrowstyle="-|>", arrowsize=14, edge_color=colour, node_size=40,
                                   connectionstyle="arc3,rad=0.15", hide_ticks=False)
    births = [(c, "birth") for c in graph.nodes]
    nx.draw_networkx_nodes(drawing, pos, nodelist=births, ax=ax, node_size=40, hide_ticks=False,
                           node_color=[KIND_COLOURS[graph.nodes[c]["kind"]] for c, _ in births],
                           edgecolors="k", linewidths=0.6)
    alive = [(c, "end") for c in graph.nodes if np.isnan(graph.nodes[c]["t_death"])]
    nx.draw_networkx_nodes(drawing, pos, nodelist=alive, ax=ax, node_size=40, node_shape=">",
                           node_color="0.3", hide_ticks=False)
    labels = {node: f"{graph.nodes[node[0]]['first']}-{graph.nodes[node[0]]['last']}"
              for node in births}
    nx.draw_networkx_labels(drawing, {n: (x, y + 0.3) for n, (x, y) in pos.items()}, labels=labels,
                            ax=ax, font_size=8, horizontalalignment="left", hide_ticks=False)
    handles = [Line2D([], [], color=colour, lw=5, alpha=0.55, label=f"{kind} cluster life")
               for kind, colour in KIND_COLOURS.items()
               if any(d["kind"] == kind for _, d in graph.nodes(data=True))]
    handles += [Line2D([], [], color=colour, lw=1.6, marker=">", label=f"{kind} ({count})")
                for kind, colour in EDGE_COLOURS.items()
                if (count := sum(d["kind"] == kind for *_, d in graph.edges(data=True)))]
    handles.append(Line2D([], [], color="0.3", marker=">", ls="none", label="alive at the end"))
    ax.legend(handles=handles, loc="center right")
    ax.set_xlim(-0.05 * t_end * scale, 1.38 * t_end * scale)   # room for the legend
    ax.set_yticks(range(len(order)), [f"#{c} {graph.nodes[c]['kind']}" for c in order], fontsize=8)
    ax.set_ylim(-0.6, len(order) - 0.2)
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
    events = events[events["cluster"].isin(lives) & (events["other"].isna() | events["other"].isin(lives))]
    return {"run": run, "at": at, "graph": graph, "events": events, "near": counts(graph),
            "every": counts(whole)}


def plot(data, axes=None):
    """The genealogy and the space-time diagram; ``axes``, if given, a pair of them."""
    run, at = data["run"], data["at"]
    fig, (tree, spacetime) = subplots(axes, 1, 2, figsize=(13, 4.8),
                                      gridspec_kw={"width_ratios": [1.45, 1]})
    draw_genealogy(data["graph"], run.t_end, tree)
    tree.set(xlabel="time (ms)", ylabel="cluster life (lane: beads held longest)",
             title=f"genealogy of the clusters born at the interface (bead {at}) and their relatives")
    tree.grid(True, axis="x")

    qp.plot_timeline(run, data["events"], ax=spacetime, kinds=CLUSTER_KINDS)
    spacetime.axvline(at - 0.5, color="k", ls="--", lw=0.8)
    spacetime.set_xlim(0, at + 40)
    spacetime.set_title("the same lives' events in space-time")
    return fig


def key(data) -> str:
    near, every = data["near"], data["every"]
    return (f"interface event: {near['lives']} cluster lives, {near['births']} births, "
            f"{near['merges']} merges, {near['splits']} splits (whole run: {every['lives']} lives, "
            f"{every['births']} births, {every['merges']} merges, {every['splits']} splits)")
