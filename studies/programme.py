"""``qp study NAME``: run one study of the programme, write its table, print its summary.

Every study module has ``run(grid=None, *, quick, executor, cache_dir, workers, scheduler)``
returning a tidy table, ``summarize(table) -> str``, ``claims(table)`` (the claims it
answers, :mod:`studies.claims`) and ``CONVENTION`` (its unit convention). The table and its
claims table (``NAME_claims``) are written side by side. The points are cached under
``--out``/cache, so an interrupted study started again resumes where it stopped.
"""

from __future__ import annotations

import argparse
import importlib
import time
from pathlib import Path

from studies.claims import summarize_claims
from studies.tables import write_table

#: Study name -> module.
STUDIES = {"interface": "studies.interface", "impurity": "studies.impurity",
           "monodisperse": "studies.monodisperse", "dimer": "studies.dimer",
           "disorder": "studies.disorder", "amplitude": "studies.amplitude",
           "combined": "studies.combined", "perturbation": "studies.perturbation",
           "mass": "studies.mass", "lammps_check": "studies.lammps_check"}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="qp study", description=__doc__.splitlines()[0])
    parser.add_argument("name", choices=sorted(STUDIES))
    parser.add_argument("--quick", action="store_true", help="the small grid (under a minute)")
    parser.add_argument("--out", default="studies_out", help="folder for the table and cache")
    parser.add_argument("--workers", type=int, default=None,
                        help="processes of the local pool (default: all cores)")
    parser.add_argument("--scheduler", default=None,
                        help="address of a Dask scheduler to run the points on")
    args = parser.parse_args(argv)
    module = importlib.import_module(STUDIES[args.name])
    out = Path(args.out)
    started = time.perf_counter()
    table = module.run(quick=args.quick, cache_dir=out / "cache", workers=args.workers,
                       scheduler=args.scheduler)
    elapsed = time.perf_counter() - started
    name = f"{args.name}_quick" if args.quick else args.name
    paths = write_table(table, out, name, convention=module.CONVENTION,
                        parameters={"quick": args.quick, "workers": args.workers,
                                    "scheduler": args.scheduler})
    print(module.summarize(table))
    claims = module.claims(table)
    claim_paths = write_table(claims, out, f"{name}_claims", convention=module.CONVENTION)
    print(summarize_claims(claims))
    counts = table.attrs.get("counts", {})
    print(f"{len(table)} points ({counts.get('run', 0)} run, {counts.get('cached', 0)} cached, "
          f"{counts.get('failed', 0)} failed) in {elapsed:.1f} s; wrote {paths['parquet']}, "
          f"{paths['csv']} and {paths['meta']}, and the claims to {claim_paths['parquet']}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
