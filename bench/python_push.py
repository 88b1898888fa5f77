#!/usr/bin/python3
"""bench/python_push.py: the cost of a Python loop of 10,000 lcnp.simulate_push calls against the same
10,000 calls from C++ (`bench_push --loop 10000`): the L-shape, hull support, point pusher, the 120
free-space actions of bench/push.cpp cycled in order. CPU time of this process (the machine may be
shared); the median of several runs each. Prints our figure (Python), the peer's (C++), their ratio and
a JSON line; with --check, exits 1 when the ratio is above --limit (default 1.5).

  PYTHONPATH=build/python /usr/bin/python3 bench/python_push.py build/bench/bench_push [--runs 7] [--check]
"""
import argparse
import json
import math
import statistics
import subprocess
import sys
import time

import lcnp

INCH = 0.0254


def l_shape():
    return [[0, 0], [3 * INCH, 0], [3 * INCH, INCH], [INCH, INCH], [INCH, 3 * INCH], [0, 3 * INCH]]


def table_actions(outline, pose, k, l, d):
    """bench/push.cpp's tableActions: k points per edge, l directions over ±60° about the inward normal."""
    acts = []
    for e in range(len(outline)):
        ax, ay = outline[e]
        bx, by = outline[(e + 1) % len(outline)]
        n = math.hypot(bx - ax, by - ay)
        nx, ny = -(by - ay) / n, (bx - ax) / n  # perpLeft(normalized(b - a))
        for i in range(k):
            qx, qy = ax + (i + 0.5) / k * (bx - ax), ay + (i + 0.5) / k * (by - ay)
            for j in range(l):
                ang = math.radians(-60.0 + 120.0 * j / (l - 1))
                dx, dy = nx * math.cos(ang) - ny * math.sin(ang), nx * math.sin(ang) + ny * math.cos(ang)
                sx, sy = qx - 0.001 * dx, qy - 0.001 * dy
                c, s = math.cos(pose.theta), math.sin(pose.theta)
                acts.append(lcnp.PushAction(pose.x + c * sx - s * sy, pose.y + s * sx + c * sy,
                                            (d + 0.001) * (c * dx - s * dy), (d + 0.001) * (s * dx + c * dy)))
    return acts


def python_loop(env, pose, acts, params, n):
    """Seconds of CPU for n calls, and how many touched."""
    simulate = lcnp.simulate_push
    m = len(acts)
    contacts = 0
    t0 = time.process_time()
    for i in range(n):
        contacts += simulate(env, pose, acts[i % m], params).contact
    return time.process_time() - t0, contacts


def cpp_loop(bench, n, runs):
    out = subprocess.run([bench, "--loop", str(n), "--repeat", str(runs)], capture_output=True, text=True,
                         check=True, timeout=600).stdout
    return json.loads(out.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("bench_push", help="the built bench_push executable")
    ap.add_argument("--calls", type=int, default=10000)
    ap.add_argument("--runs", type=int, default=7)
    ap.add_argument("--limit", type=float, default=1.5)
    ap.add_argument("--check", action="store_true", help="exit 1 when the ratio is above --limit")
    a = ap.parse_args()

    env = lcnp.PushEnvironment(l_shape())  # centred on its area centroid, as bench/push.cpp's lShape()
    pose = lcnp.Pose(0.2, 0.2, 0.0)
    acts = table_actions(env.object["outer"], pose, 4, 5, 0.02)
    params = lcnp.PushParams()
    python_loop(env, pose, acts, params, min(a.calls, 1000))  # warm caches once
    py = [python_loop(env, pose, acts, params, a.calls) for _ in range(a.runs)]
    ours = statistics.median(s for s, _ in py)
    cpp = cpp_loop(a.bench_push, a.calls, a.runs)
    peer = cpp["seconds"]
    if py[0][1] != cpp["contacts"]:
        print(f"python_push: the calls differ: {py[0][1]} touch from Python, {cpp['contacts']} from C++")
        return 1
    ratio = ours / peer
    print(f"python_push: {a.calls} simulate_push calls (L-shape, {len(acts)} free-space actions cycled, "
          f"{py[0][1]} touch), CPU time, median of {a.runs} runs")
    print(f"  Python loop (lcnp module): {ours:.4f} s  ({a.calls / ours:.0f} pushes/s)")
    print(f"  C++ loop (bench_push):     {peer:.4f} s  ({a.calls / peer:.0f} pushes/s)")
    print(f"  ratio Python / C++ cost:   {ratio:.3f}  (limit {a.limit})")
    print(json.dumps({"bench": "python_push", "unit": "s per %d calls" % a.calls, "ours": round(ours, 6),
                      "peer": round(peer, 6), "ratio": round(ratio, 4), "runs": a.runs}))
    return 1 if a.check and ratio > a.limit else 0


if __name__ == "__main__":
    sys.exit(main())
