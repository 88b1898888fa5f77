"""Sweep a parameter over the whole task library and plot the success rate of LCNP and of the
free-space controller (default: the sensing error's radius, 0 to 4 cm).
  PYTHONPATH=build/python /usr/bin/python3 docs/examples/sweep.py [OUT.png] [SEEDS] [PARAM] [V1,V2,...]"""
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

import lcnp

out = sys.argv[1] if len(sys.argv) > 1 else "sweep.png"
seeds = int(sys.argv[2]) if len(sys.argv) > 2 else 2
param = sys.argv[3] if len(sys.argv) > 3 else "position_error"
values = [float(v) for v in sys.argv[4].split(",")] if len(sys.argv) > 4 else [0.0, 0.01, 0.02, 0.04]
spec = next(p for p in lcnp.Session.param_specs() if p["name"] == param)
rate = {"lcnp": [], "free_space": []}
for v in values:
    rows = lcnp.bench_tasks(seeds=seeds, params={param: v})
    for m in rate:
        mine = [r for r in rows if r["method"] == m]
        rate[m].append(sum(r["success"] for r in mine) / len(mine))
    print(f"{param} = {v:g}: " + ", ".join(f"{m} {100 * rate[m][-1]:.0f} % of {len(rows) // 2}" for m in rate))

fig, ax = plt.subplots(figsize=(6, 4))
for m, label in (("lcnp", "LCNP (context controllers)"), ("free_space", "free-space controller only")):
    ax.plot(values, [100 * r for r in rate[m]], "o-", label=label)
ax.set_xlabel(f"{spec['label']} ({param}{', ' + spec['unit'] if spec['unit'] else ''})")
ax.set_ylabel("success (% of runs)")
ax.set_ylim(0, 105)
ax.set_title(f"task library, {seeds} seeds per task")
ax.grid(alpha=0.3)
ax.legend()
fig.tight_layout()
fig.savefig(out, dpi=110)
