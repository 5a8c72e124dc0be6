# %% [markdown]
# # h2hev from Python
#
# The module `h2hev` (built and installed into `.venv` by
# `scripts/setup.sh`) runs the library on cycles read from files or built
# from arrays. Results are dicts, lists and numpy arrays: a dict of columns
# or a list of dicts goes straight into `pandas.DataFrame`.
#
#     .venv/bin/python examples/python_quickstart.py
#
# Cells are marked `# %%` (Jupyter, VS Code and jupytext read them).

# %%
import tempfile
from pathlib import Path

import numpy as np

import h2hev

REPO = Path(__file__).resolve().parents[1]
wltc = h2hev.read_cycle(REPO / "cycles" / "wltc_class3b.csv")
print(wltc)

# %% [markdown]
# ## The base H2 vehicle
# The numbers of `h2hev simulate`; `trace` holds the per-second columns.

# %%
base = h2hev.simulate(wltc)
print(f"base: H2 {base['h2_g']:.2f} g ({base['h2_kg_per_100km']:.3f} kg/100 km), "
      f"NOx {base['nox_g']:.4f} g ({base['nox_mg_per_km']:.2f} mg/km)")
trace = base["trace"]
firing = trace["gear"] > 0
print(f"engine firing {firing.mean():.1%} of the time, "
      f"mean λ while firing {trace['lambda'][firing].mean():.2f}")

# %% [markdown]
# ## H2–NOx fronts of the hybrids
# One dict per hybrid with the KPIs of Table 5 and the front's points.

# %%
fronts = h2hev.front(wltc, "all")
print(f"{'arch':<9}{'points':>7}{'H2★ g':>9}{'ΔH2_add':>9}{'ΔH2':>7}{'f_x':>7}")
for f in fronts:
    print(f"{f['arch']:<9}{len(f['points']['weight']):>7}{f['h2_star_g']:>9.2f}"
          f"{f['dh2_add']:>9.1%}{f['dh2']:>7.1%}{f['f_x']:>7.1%}")
mixed = fronts[2]["points"]
least_nox = np.argmin(mixed["nox_g"])
print(f"mixed, least NOx: {mixed['nox_norm'][least_nox]:.3f}·NOx₀ "
      f"for {mixed['h2_norm'][least_nox]:.3f}·H2₀")

# %% [markdown]
# ## A cycle from arrays
# 10 minutes at 60 km/h up a 5 % grade (time in s, speed in m/s).

# %%
t = np.arange(0.0, 601.0)
v = np.minimum(t / 10.0, 1.0) * 60 / 3.6
climb = h2hev.Cycle.from_arrays(t, v, grade_pct=np.full_like(t, 5.0), name="climb_5pct")
up = h2hev.simulate(climb)
print(f"{climb.name}: {climb.distance_m / 1e3:.2f} km, H2 {up['h2_g']:.1f} g, "
      f"NOx {up['nox_g']:.3f} g")

# %% [markdown]
# ## A study
# Missions of a folder, an index.csv or a list of files; `rows` are the
# columns of the study's missions.csv.

# %%
missions = sorted((REPO / "cycles" / "monaco_urban").glob("monaco-*.csv"))[:3]
with tempfile.TemporaryDirectory() as out:
    study = h2hev.study(missions, Path(out) / "study", arch="parallel")
rows = study["rows"]
print(f"study: {study['evaluated']} missions evaluated, {len(study['failures'])} failed")
for m, km, dh2, fx in zip(rows["mission_id"], rows["distance_m"] / 1e3, rows["dh2"], rows["f_x"]):
    print(f"  {m}  {km:5.2f} km  ΔH2 {dh2:6.1%}  f_x {fx:6.1%}")
