"""``qp demo``, ``qp wave``, ``qp events``, ``qp cost`` and ``qp compare``: commands that run
one scene (or one scene per method) and print what it shows."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

import sim
from qp_cli.arguments import nonnegative_int, output_file, output_folder, positive_int, tolerance
from quasiparticle.theory import nesterenko_speed
from quasiparticle.waves import peak, wave_speed
from studies import detector_cost, method_comparison


def run_rows(run) -> list[tuple[str, str]]:
    """How ``run`` went, as (quantity, value) rows: the method, why and when it stopped, the
    work, the wall time and the energy error."""
    axis = sim.time_axis(run.chain.units, run.t_end)
    setting = f"rtol {run.rtol:g}" if run.rtol is not None else f"dt {run.dt:g}"
    rejected = f" ({run.stats.n_rejected})" if run.stats.n_rejected is not None else ""
    return [("method", f"{run.method}, {setting}"),
            ("stopped", f"{run.message} at t = {float(axis(run.t_end)):.4f} {axis.unit}".rstrip()),
            ("steps (rejected) / force evaluations",
             f"{run.stats.n_steps}{rejected} / {run.stats.n_fev}"),
            ("wall time", f"{run.stats.wall_time:.2f} s"),
            ("energy error (end / worst)", f"{run.energy_error:.2e} / {run.energy_error_max:.2e}")]


def print_table(rows):
    """Print (quantity, value) rows as two aligned columns."""
    width = max(len(q) for q, _ in rows)
    for quantity, value in rows:
        print(f"  {quantity:<{width}}  {value}")


def cmd_demo(args):
    """Strike a 3.0 -> 2.5 exponent interface with the detectors live; print a summary and
    the events at the interface; draw the space-time diagram with the events."""
    from quasiparticle.analysis import Analysis
    from quasiparticle.plots import plot_demo
    from quasiparticle.timeline import select

    if args.beads <= args.at + 15:
        raise ValueError(f"--beads must exceed --at + 15 = {args.at + 15} (the run stops when the "
                         f"pulse reaches bead BEADS - 15, past the interface); got --beads "
                         f"{args.beads}: give more beads or a smaller --at")
    conv = sim.DISSERTATION_SI
    chain, state = conv.scene("interface", n1=3.0, n2=2.5, at=args.at, n_beads=args.beads)
    analysis = Analysis()
    run = sim.simulate(chain, state, method=args.method, rtol=args.rtol,
                       stop=sim.PulseReaches(args.beads - 15), observers=[analysis])
    v_end = run.final_state.v
    kinetic = 0.5 * chain.masses * v_end**2
    potential = run.potential_energy(run.t_end)
    # the reflected pulse, away from the slowly rebounding beads at the struck end
    first = args.at // 5
    left = slice(first, args.at + 1)
    e_in = 0.5 * chain.masses[0] * conv.striker_velocity**2
    e_left = kinetic[left].sum() + potential[first:args.at].sum()
    e_right = kinetic[args.at + 1:].sum() + potential[args.at + 1:].sum()
    rows = [
        ("chain", f"{args.beads} steel beads, n = 3.0 | 2.5 at bead {args.at} ({chain.units})"),
        *run_rows(run),
        (f"reflected energy (beads {first}..{args.at}) / input", f"{e_left / e_in:.4f}"),
        (f"transmitted energy (beads {args.at + 1}..) / input", f"{e_right / e_in:.4f}"),
        ("fastest reflected bead / striker", f"{-v_end[left].min() / conv.striker_velocity:.4f}"),
        ("fastest bead right of the interface / striker",
         f"{v_end[args.at + 1:].max() / conv.striker_velocity:.4f}"),
    ]
    print_table(rows)
    timeline = analysis.timeline
    near = select(timeline, kind=("gap_open", "gap_close", "cluster_birth", "cluster_merge",
                                  "cluster_split", "cluster_death"),
                  beads=(args.at - 2, args.at + 3))
    near = near[near["source"].isin(["gaps", "collective_clusters"])]
    print(f"\n{len(timeline)} events in all; at the interface (beads {args.at - 2}..{args.at + 3}; "
          f"gaps and collectively moving clusters):")
    shown = near.assign(t_ms=near["t"] * 1e3, mass_over_m=near["mass"] / chain.masses[0])
    print(shown[["t_ms", "kind", "contact", "cluster", "first", "last", "mass_over_m"]].to_string(
        index=False, float_format=lambda x: f"{x:.4f}", na_rep="-"))
    plot_demo(run, timeline, at=args.at, path=args.out)
    print(f"wrote {args.out}")
    return 0


def cmd_wave(args):
    """The formed wave of a steel Hertz chain: peak velocity ratio and wave speed."""
    if not args.first < args.last < args.beads:
        raise ValueError(f"the wave is timed from bead --first to bead --last of the --beads: need "
                         f"--first < --last < --beads; got {args.first}, {args.last}, {args.beads}")
    chain, state = sim.DISSERTATION_SI.scene("uniform", n_beads=args.beads, exponent=2.5)
    run = sim.simulate(chain, state, method=args.method, rtol=args.rtol,
                       stop=sim.PulseReaches(min(args.last + 20, args.beads - 1)))
    w = wave_speed(run, args.first, args.last)
    v0 = sim.DISSERTATION_SI.striker_velocity
    _, v_peak = peak(run, args.last)
    theory = nesterenko_speed(2.5, chain.prefactors[0], chain.masses[0], chain.diameters[0],
                              v_peak)
    print(f"steel Hertz chain, N = {args.beads}, struck at {v0} m/s (the SI convention)")
    print_table([*run_rows(run),
                 (f"peak velocity at bead {args.last} / striker speed", f"{v_peak / v0:.6f}"),
                 (f"wave speed, beads {args.first} -> {args.last}", f"{w['speed']:.3f} m/s"),
                 ("continuum (Nesterenko) speed at that peak", f"{theory:.3f} m/s")])
    return 0


def cmd_compare(args):
    """Every method on the steel Hertz chain at one tolerance (:mod:`studies.method_comparison`)."""
    table = method_comparison.compare(args.beads, args.rtol, args.methods)
    bead = method_comparison.stop_bead(args.beads)
    print(f"steel Hertz chain, N = {args.beads}, striker 0.11 m/s, rtol = {args.rtol:g}, "
          f"until the pulse reaches bead {bead}")
    table = table.rename(columns={"arrival_ms": f"arrival_at_{bead}_ms"})
    with pd.option_context("display.width", 200, "display.max_columns", 20):
        formats = {"wall_time_s": "{:.3f}".format, "energy_error": "{:.2e}".format,
                   "energy_error_max": "{:.2e}".format, f"arrival_at_{bead}_ms": "{:.8f}".format}
        print(table.to_string(index=False, formatters=formats))
    print("arrival: when the pulse first moves that bead at half the chain's peak speed; "
          "rejected: n/a where the solver does not expose it")
    return 0


def cmd_events(args):
    """Simulate a named scene with the detectors live and print its event timeline."""
    from quasiparticle import Analysis, reflection_mass, select

    try:
        scene = sim.scene(args.scene, n_beads=args.beads)
    except ValueError as err:   # the scene's own name for what --beads set
        raise ValueError(f"--beads {args.beads} does not fit the scene {args.scene}: {err}") from err
    chain = scene.chain
    if args.contacts is not None and not 0 <= args.contacts[0] <= args.contacts[1] < chain.n_contacts:
        raise ValueError(f"--contacts FIRST LAST must satisfy 0 <= FIRST <= LAST < "
                         f"{chain.n_contacts} (the chain's contacts); got {args.contacts[0]} "
                         f"{args.contacts[1]}")
    analysis = Analysis()
    run = sim.simulate(chain, scene.state, method=args.method, rtol=args.rtol,
                       stop=scene.stop, observers=[analysis])
    timeline = analysis.timeline
    at = scene.interface
    if args.contacts is not None:
        lo, hi = args.contacts
    elif at is not None:
        lo, hi = at - 2, at
    else:
        lo, hi = 0, chain.n_contacts - 1
    axis = sim.time_axis(chain.units, run.t_end)
    unit = axis.unit
    print(f"{scene.description}; {chain.units}; {run.method}, rtol = {run.rtol:g}")
    print(f"stopped: {run.message} at t = {float(axis(run.t_end)):.5f} {unit}; "
          f"{run.stats.n_steps} steps; energy error {run.energy_error:.2e}; "
          f"{len(timeline)} events")
    gaps = select(timeline, kind=("gap_open", "gap_close"), beads=(lo, hi + 1))
    gaps = gaps[(gaps["contact"] >= lo) & (gaps["contact"] <= hi)]
    print(f"\ngap events on contacts {lo}..{hi} (contact i joins beads i and i+1):")
    shown = gaps.assign(t=axis(gaps["t"]), velocity=gaps["velocity"] / scene.state.v.max())
    print(shown[["t", "kind", "contact", "first", "last", "velocity"]].rename(
        columns={"t": f"t_{unit}" if unit else "t", "velocity": "closing_speed/v0"}).to_string(
        index=False, float_format=lambda x: f"{x:.6f}"))
    if args.all:
        print(f"\nthe whole timeline ({len(timeline)} events):")
        with pd.option_context("display.max_rows", None, "display.width", 200):
            print(timeline.to_string(index=False))
    if at is not None:
        clusters = analysis["collective_clusters"].clusters
        right = clusters[clusters["first"] >= at].sort_values("t_birth")
        print(f"\ncollectively moving clusters from bead {at} on:")
        if right.empty:
            print("  none found")
        else:
            cols = ["cluster", "first", "last", "n_beads", "mass", "t_birth", "t_death"]
            table = right[cols].assign(mass_over_m=right["mass"] / chain.masses[at],
                                       t_birth=axis(right["t_birth"]),
                                       t_death=axis(right["t_death"]))
            print(table.to_string(index=False, float_format=lambda x: f"{x:.5g}"))
            first = right.iloc[0]
            probe = at - 5
            print(f"\neffective mass from the reflection at bead {probe} against cluster "
                  f"{first['cluster']} (beads {first['first']}..{first['last']}), masses in "
                  f"units of the bead mass:")
            table = reflection_mass(run, probe, cluster_mass=first["mass"])
            table[["effective_mass", "cluster_mass"]] /= chain.masses[probe]
            print(table.to_string(index=False, float_format=lambda x: f"{x:.5f}"))
    if args.out:
        if args.out.endswith(".parquet"):
            try:
                timeline.to_parquet(args.out)
            except ImportError as err:
                raise SystemExit(f"writing parquet needs pyarrow (pip install pyarrow): {err}") from err
        else:
            timeline.to_csv(args.out, index=False)
        print(f"\nwrote the timeline ({len(timeline)} events) to {args.out}")
    if args.save:
        folder = Path(args.save)
        folder.mkdir(parents=True, exist_ok=True)
        run_path = run.save(folder / "run.npz")
        analysis.save(folder / "analysis")
        print(f"\nkept the run in {run_path} and its analysis in {folder / 'analysis'}")
    if args.plot:
        from quasiparticle.plots import plot_events

        plot_events(run, timeline, args.plot, title=scene.description)
        print(f"wrote {args.plot}")
    return 0


def cmd_cost(args):
    """What the default detectors add to a run (:mod:`studies.detector_cost`)."""
    r = detector_cost.measure(args.beads, args.rtol, args.repeat)
    print(f"steel Hertz chain, N = {args.beads}, DOP853 rtol = {args.rtol:g}, "
          f"{r['steps']} steps, {r['events']} events, {args.repeat} runs each")
    print_table([("run alone (median)", f"{r['alone_s']:.2f} s"),
                 ("run with the default detectors (median)", f"{r['with_detectors_s']:.2f} s"),
                 ("ratio", f"{r['ratio']:.2f}")])
    return 0


def register(sub):
    """Add the commands of this module to the ``qp`` sub-command parsers ``sub``."""
    methods = sorted(sim.ADAPTIVE_METHODS)

    demo = sub.add_parser("demo", help="strike a chain with an exponent interface")
    demo.add_argument("--beads", type=positive_int, default=150, help="chain length (> AT + 15)")
    demo.add_argument("--at", type=positive_int, default=50, help="interface bead")
    demo.add_argument("--method", default="DOP853", choices=methods)
    demo.add_argument("--rtol", type=tolerance, default=1e-9)
    demo.add_argument("--out", type=output_file, default="demo.png", help="PNG to write")
    demo.set_defaults(func=cmd_demo)

    wave = sub.add_parser("wave", help="peak velocity and wave speed of a steel Hertz chain")
    wave.add_argument("--beads", type=positive_int, default=200)
    wave.add_argument("--first", type=nonnegative_int, default=50)
    wave.add_argument("--last", type=positive_int, default=120)
    wave.add_argument("--method", default="DOP853", choices=methods)
    wave.add_argument("--rtol", type=tolerance, default=1e-10)
    wave.set_defaults(func=cmd_wave)

    events = sub.add_parser("events", help="the event timeline of a named scene")
    events.add_argument("scene", choices=sorted(sim.SCENES))
    events.add_argument("--beads", type=positive_int, default=None,
                        help="chain length (default: scene's)")
    events.add_argument("--contacts", type=nonnegative_int, nargs=2, metavar=("FIRST", "LAST"),
                        help="contacts whose gap events to print (default: the interface)")
    events.add_argument("--method", default="DOP853", choices=methods)
    events.add_argument("--rtol", type=tolerance, default=1e-10)
    events.add_argument("--all", action="store_true", help="also print the whole timeline")
    events.add_argument("--out", type=output_file,
                        help="write the whole timeline (.csv, or .parquet with pyarrow)")
    events.add_argument("--plot", type=output_file, help="write a space-time PNG with the events")
    events.add_argument("--save", type=output_folder, metavar="DIR",
                        help="keep the run (DIR/run.npz, read with sim.load_run) and its analysis "
                             "(DIR/analysis, read with quasiparticle.load_analysis)")
    events.set_defaults(func=cmd_events)

    cost = sub.add_parser("cost", help="the detectors' cost on a long chain (a benchmark)")
    cost.add_argument("--beads", type=positive_int, default=1000)
    cost.add_argument("--rtol", type=tolerance, default=1e-10)
    cost.add_argument("--repeat", type=positive_int, default=3)
    cost.set_defaults(func=cmd_cost)

    compare = sub.add_parser("compare", help="every method on the steel Hertz chain")
    compare.add_argument("--beads", type=positive_int, default=200)
    compare.add_argument("--rtol", type=tolerance, default=1e-8)
    compare.add_argument("--methods", nargs="+", default=list(sim.ADAPTIVE_METHODS), choices=methods)
    compare.set_defaults(func=cmd_compare)
