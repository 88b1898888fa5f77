#!/usr/bin/env python3
"""What each of the default profile's improvements over the thesis buys: `lcnp bench tasks` over the
whole library with LCNP under `default`, then with one improvement switched back to the thesis's way
at a time, and under `thesis`. Prints a markdown table (pasted whole into docs/thesis-results.md).

  scripts/default_ablation.py [--lcnp build/app/lcnp] [--seeds 2] [--jobs 1]
"""
import argparse
import json
import os
import subprocess
import tempfile

# (what is switched off, the parameters that switch it off on top of `default`)
ABLATIONS = [
    ("nothing (the default profile)", {}),
    ("goal averaging and margin (16 readings, 0.6 of the tolerance)", {"goal_samples": 1, "goal_margin": 1.0}),
    ("the thesis's goal test (one reading within eps_g is success)", {"goal_rule": "thesis", "goal_samples": 1, "goal_margin": 1.0}),
    ("three push lengths (push_levels 1: 120 actions for the L)", {"push_levels": 1}),
    ("gray cells on a failed segment", {"gray_on_failure": False}),
    ("limit-cycle replanning", {"limit_cycle_replan": False}),
    ("entry statistics", {"stats_min_uses": 0}),
    ("refused-push filter", {"skip_refused": False}),
    ("sequential response (penalty with support friction instead)", {"response": "penalty"}),
]


def bench(lcnp, profile, params, seeds, jobs):
    with tempfile.TemporaryDirectory() as d:
        cmd = [lcnp, "bench", "tasks", "--methods", "lcnp", "--seeds", str(seeds), "--jobs", str(jobs),
               "--profile", profile, "--quiet", "--out", d]
        if params:
            cmd += ["--params", json.dumps(params)]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        with open(os.path.join(d, "summary.json")) as f:
            s = json.load(f)
    m = s["methods"]["lcnp"]
    return m, s["wall_seconds"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--lcnp", default="build/app/lcnp")
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--jobs", type=int, default=1)
    a = ap.parse_args()
    rows = [(label, "default", p) for label, p in ABLATIONS] + [("all of them (the thesis profile)", "thesis", {})]
    print(f"`scripts/default_ablation.py --seeds {a.seeds} --jobs {a.jobs}`: LCNP over the whole library, "
          f"{a.seeds} seeds per task; success on the true pose within the task tolerance unless the goal "
          "test is the thesis's.\n")
    print("| switched off | profile + params | success | pushes mean | idle pushes | limit cycles | replans mean |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for label, profile, params in rows:
        m, _ = bench(a.lcnp, profile, params, a.seeds, a.jobs)
        print(f"| {label} | `{profile}` {('+ `' + json.dumps(params) + '`') if params else ''} | "
              f"{m['successes']}/{m['runs']} | {m['pushes']['mean']:.1f} | {m['idle_pushes']} | "
              f"{m['limit_cycles']} | {m['replans']['mean']:.2f} |")


if __name__ == "__main__":
    main()
