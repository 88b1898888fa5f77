"""Sweep a parameter over the whole task library and plot the success rate of LCNP and of the
free-space controller: the push direction error of the simulated world, 0° to 30°.
  PYTHONPATH=build/python /usr/bin/python3 docs/examples/sweep.py [OUT.png] [SEEDS]"""
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

import lcnp

seeds = int(sys.argv[2]) if len(sys.argv) > 2 else 3
errors = [0, 10, 20, 30]
rate = {"lcnp": [], "free_space": []}
for e in errors:
    rows = lcnp.bench_tasks(seeds=seeds, params={"push_direction_error_deg": e})
    for m in rate:
        mine = [r for r in rows if r["method"] == m]
        rate[m].append(sum(r["success"] for r in mine) / len(mine))
    print(f"push direction error {e:2d} deg: " +
          ", ".join(f"{m} {100 * rate[m][-1]:.0f} % of {len(rows) // 2}" for m in rate))

fig, ax = plt.subplots(figsize=(6, 4))
for m, label in (("lcnp", "LCNP (context controllers)"), ("free_space", "free-space controller only")):
    ax.plot(errors, [100 * r for r in rate[m]], "o-", label=label)
ax.set_xlabel("push direction error (± deg)")
ax.set_ylabel("success (% of runs)")
ax.set_ylim(0, 105)
ax.set_title(f"task library, {seeds} seeds per task")
ax.grid(alpha=0.3)
ax.legend()
fig.tight_layout()
fig.savefig(sys.argv[1] if len(sys.argv) > 1 else "sweep.png", dpi=110)
