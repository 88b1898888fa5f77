"""Run a task and plot its trail: the object's true poses over the scene, with the nominal path.
  PYTHONPATH=build/python /usr/bin/python3 docs/examples/trail.py [OUT.png]"""
import math
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.patches import Polygon as Patch

import lcnp

s = lcnp.Session("peg-in-hole")
s.set_param("seed", 1)
path = s.plan()
metrics = s.run()
snap = s.snapshot()
print(f"{snap['task_id']}: {'success' if metrics['success'] else 'failed: ' + metrics['failure']} "
      f"after {metrics['steps']} pushes, {metrics['pusher_distance']:.2f} m of pusher travel")



def wall_outline(w):
    """The rectangle of a wall {from, to, thickness}."""
    (x0, y0), (x1, y1), t = w["from"], w["to"], w.get("thickness", 0.0254)
    n = math.hypot(x1 - x0, y1 - y0)
    nx, ny = -(y1 - y0) / n * t / 2, (x1 - x0) / n * t / 2
    return [[x0 - nx, y0 - ny], [x1 - nx, y1 - ny], [x1 + nx, y1 + ny], [x0 + nx, y0 + ny]]


def placed(outline, pose):
    """The object's outline (object frame) at a pose {x, y, theta_deg}."""
    c, s = math.cos(math.radians(pose["theta_deg"])), math.sin(math.radians(pose["theta_deg"]))
    return [[pose["x"] + c * x - s * y, pose["y"] + s * x + c * y] for x, y in outline]


fig, ax = plt.subplots(figsize=(6, 6))
for o in snap["scene"]["obstacles"]:
    outer = o["polygon"]["outer"] if "polygon" in o else wall_outline(o["wall"])
    ax.add_patch(Patch(outer, closed=True, color="0.55"))
outline = snap["object"]["outer"]
ax.add_patch(Patch(placed(outline, snap["task"]["start"]), closed=True, fill=False, ec="tab:green", lw=1.5))
ax.add_patch(Patch(placed(outline, snap["task"]["goal"]), closed=True, fill=False, ec="tab:red", lw=1.5))
trail = s.trail()
ax.plot([p.x for p in trail], [p.y for p in trail], "-", color="tab:blue", lw=1.2, label="trail (true poses)")
wx = [w["x"] for w in path["waypoints"]]
wy = [w["y"] for w in path["waypoints"]]
ax.plot(wx, wy, "o--", color="tab:orange", ms=4, lw=1, label="nominal path")
ax.plot(trail[0].x, trail[0].y, "s", color="tab:green", label="start")
goal = snap["task"]["goal"]
ax.plot(goal["x"], goal["y"], "*", color="tab:red", ms=12, label="goal")
ws = snap["scene"]["workspace"]
ax.set_xlim(ws[0], ws[2])
ax.set_ylim(ws[1], ws[3])
ax.set_aspect("equal")
ax.set_xlabel("x (m)")
ax.set_ylabel("y (m)")
ax.set_title(f"{snap['scene']['name']} / {snap['task_id']}: {metrics['steps']} pushes")
ax.legend(loc="lower right", fontsize=8)
fig.tight_layout()
fig.savefig(sys.argv[1] if len(sys.argv) > 1 else "trail.png", dpi=110)
