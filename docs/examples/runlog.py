"""Read a run log (JSON Lines, as `lcnp run --log run.jsonl` writes it): count the outcomes and plot
the sensed and true distance to the goal per cycle.
  build/app/lcnp run peg-in-hole --seed 2 --log run.jsonl
  PYTHONPATH=build/python /usr/bin/python3 docs/examples/runlog.py run.jsonl [OUT.png]"""
import collections
import math
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

import lcnp

log = lcnp.read_run_log(sys.argv[1])
print(f"{len(log)} cycles; outcomes:", dict(collections.Counter(r["outcome"] for r in log)))
print("contexts met:", sorted({r["context"] for r in log}))
goal = log[-1]["target"]


def dist(p):
    return math.hypot(p["x"] - goal["x"], p["y"] - goal["y"])


fig, ax = plt.subplots(figsize=(6, 3.5))
ax.plot([r["cycle"] for r in log], [dist(r["sensed"]) for r in log], ".", ms=3, label="sensed", color="0.6")
truth = [r for r in log if r.get("true") is not None]
ax.plot([r["cycle"] for r in truth], [dist(r["true"]) for r in truth], "-", label="true", color="tab:blue")
for r in log:
    if r["outcome"].startswith("segment"):
        ax.axvline(r["cycle"], color="tab:orange", lw=0.6, alpha=0.6)
ax.set_xlabel("cycle")
ax.set_ylabel("distance to the goal (m)")
ax.set_title("run log: orange lines = a segment done")
ax.legend()
fig.tight_layout()
fig.savefig(sys.argv[2] if len(sys.argv) > 2 else "runlog.png", dpi=110)
