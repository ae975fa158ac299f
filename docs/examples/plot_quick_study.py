"""
A quick study and its claims table
==================================

Each study of the programme (:mod:`studies`) measures one thing over a grid of points and
answers the dissertation's claims about it. Its contract is one value, the module's
``STUDY`` (:class:`studies.study.Study`): its points, the row each point gives, its summary
and its claims. ``STUDY.run`` sweeps the points and returns the table; ``STUDY.claims`` reads
the claims table from it, one row per claim with the quantity measured, its value and
interval, what the claim expects and a verdict (``reproduced``, ``differs``, ``refuted`` or
``not measured``, :mod:`studies.claims`). ``qp study NAME --quick`` does the same from the
command line and writes both tables.

Here, the monodisperse study (docs/model.md §7, study 1; how each claim is measured is in
docs/model.md §9): the solitary wave of uniform chains of steel beads (SI units) against
the continuum theory (docs/model.md §6), and the dissertation's solver's energy error
against its tolerances. Its quick grid holds three exponents, one 2000-bead chain and eight
tolerances; the long chain is left out here to keep the example short.
"""

import matplotlib.pyplot as plt
import pandas as pd

import studies.monodisperse as monodisperse

study = monodisperse.STUDY
print(f"study {study.name!r}, units: {study.convention}; {len(study.columns)} columns")
grid = [point for point in study.default_grid(quick=True) if point.get("kind") != "long"]
for point in grid:
    print("  ", point)

# %%
# The sweep runs in this process (``workers=1``); with more workers the points go to a
# local pool of processes, or to a Dask cluster. One row per point:
table = study.run(grid, workers=1)
pd.set_option("display.width", 130)
formed = table[table["kind"] == "formed"]
print(formed[["n", "n_beads", "V_fit", "V_continuum", "V_rel_error", "L_fit", "L_continuum",
              "rebounding", "status"]].to_string(index=False, float_format=lambda x: f"{x:.4g}"))

# %%
# The study's own summary of its table:
print(study.summarize(table))

# %%
# The claims table
# ----------------
# One row per claim the study answers. A quick grid cannot decide every claim: the trends
# over the exponent need more of them, and the wave's permanence needs the long chain. Each
# such row says "not measured", and its note says why.
claims = study.claims(table)
pd.set_option("display.max_colwidth", 70)
print(claims[["claim", "section", "quantity", "value", "verdict"]]
      .to_string(index=False, float_format=lambda x: f"{x:.3g}"))
print()
for row in claims.itertuples():
    print(f"{row.claim} ({row.verdict}): {row.note}")

# %%
# Two of its answers drawn: the wave's speed and wavelength from the shape fit against the
# continuum's at the same peak velocity (claim C5.4 reads the speed's error against the
# wavelength's departure, which grows with n as the wave narrows to a few beads), and the
# dissertation's solver's energy error falling with its tolerance down to near machine
# precision (claim C5.6).
tolerance = table[table["kind"] == "tolerance"]
by_rtol = tolerance[tolerance["rtol"] > 0]
by_atol = tolerance[tolerance["rtol"] == 0]
fig, (left, right) = plt.subplots(1, 2, figsize=(9, 3.8), constrained_layout=True)
left.plot(formed["n"], formed["V_fit"] / formed["V_continuum"] - 1, "o-", label="wave speed")
left.plot(formed["n"], formed["L_fit"] / formed["L_continuum"] - 1, "s--", label="wavelength")
left.axhline(0.0, color="0.6", lw=0.8)
left.set(xlabel="contact exponent n", ylabel="measured / continuum − 1",
         title="the formed wave against the continuum")
left.legend(frameon=False)
right.loglog(by_rtol["rtol"], by_rtol["energy_error"], "o-", label="rtol (atol 1e-20)")
right.loglog(by_atol["atol"], by_atol["energy_error"], "s--", label="atol (rtol 0)")
right.set(xlabel="tolerance", ylabel="relative kinetic-energy change",
          title="the dissertation's solver on 30 beads")
right.legend(frameon=False)
plt.show()
