#!/usr/bin/env python3
# Generates assets/environments/*.json. Lengths in inches here, written in metres.
#
# Two parts: the hand-placed environments and their tasks (below, each labelled by what makes it
# hard), then the task library at the thesis's scale (issue #15): every one of LIBRARY_SHAPES gets
# TASKS_PER_SHAPE tasks across the environments, proposed reproducibly (fixed seed) per label and
# kept only when `lcnp tasks FILE --check` finds its start and goal free and connected on the scene's
# C-space grid. Run it from a built tree:
#   python3 assets/environments/generate.py --lcnp build/app/lcnp
import argparse, json, math, os, random, re, subprocess, sys, tempfile
IN = 0.0254
W = 18.0
SH = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "shapes")
OUT = os.path.dirname(os.path.abspath(__file__))
os.makedirs(OUT, exist_ok=True)
def m(v): return round(v * IN, 6)
def pt(p): return [m(p[0]), m(p[1])]

def load_shape(id):
    d = json.load(open(os.path.join(SH, id + ".json")))
    return [[x / IN, y / IN] for x, y in d["polygon"]["outer"]]
def sarea(l): return 0.5 * sum(l[i][0]*l[(i+1)%len(l)][1] - l[(i+1)%len(l)][0]*l[i][1] for i in range(len(l)))
def centroid(l):
    a = 0; cx = cy = 0
    for i in range(len(l)):
        x0, y0 = l[i]; x1, y1 = l[(i+1)%len(l)]
        c = x0*y1 - x1*y0; a += c; cx += (x0+x1)*c; cy += (y0+y1)*c
    a *= 0.5
    return cx/(6*a), cy/(6*a)
def shape_centred(id):
    # holes ignored: only the outer loop matters for clearance
    d = json.load(open(os.path.join(SH, id + ".json")))
    outer = [[x / IN, y / IN] for x, y in d["polygon"]["outer"]]
    holes = [[[x / IN, y / IN] for x, y in h] for h in d["polygon"]["holes"]]
    # area centroid with holes
    A = sarea(outer); cx, cy = centroid(outer); sx, sy = A*cx, A*cy
    for h in holes:
        ah = abs(sarea(h)); hx, hy = centroid(h); A -= ah; sx -= ah*hx; sy -= ah*hy
    c = (sx/A, sy/A)
    return [[x-c[0], y-c[1]] for x, y in outer]
def place(loc, pose):
    x, y, t = pose; c, s = math.cos(math.radians(t)), math.sin(math.radians(t))
    return [[x + c*a - s*b, y + s*a + c*b] for a, b in loc]
def wallrect(f, t, th):
    dx, dy = t[0]-f[0], t[1]-f[1]; L = math.hypot(dx, dy); dx /= L; dy /= L
    nx, ny = -dy*th/2, dx*th/2
    return [[f[0]-nx, f[1]-ny], [t[0]-nx, t[1]-ny], [t[0]+nx, t[1]+ny], [f[0]+nx, f[1]+ny]]
def segdist(p, a, b):
    ab = (b[0]-a[0], b[1]-a[1]); l2 = ab[0]**2 + ab[1]**2
    t = max(0, min(1, ((p[0]-a[0])*ab[0] + (p[1]-a[1])*ab[1]) / l2)) if l2 > 0 else 0
    return math.hypot(p[0]-a[0]-t*ab[0], p[1]-a[1]-t*ab[1])
def inside(l, p):
    w = False
    for i in range(len(l)):
        a, b = l[i], l[(i+1)%len(l)]
        if (a[1] > p[1]) != (b[1] > p[1]) and p[0] < a[0] + (p[1]-a[1])*(b[0]-a[0])/(b[1]-a[1]): w = not w
    return w
def cross_seg(a, b, c, d):
    def o(p, q, r): return (q[0]-p[0])*(r[1]-p[1]) - (q[1]-p[1])*(r[0]-p[0])
    return o(a,b,c)*o(a,b,d) < 0 and o(c,d,a)*o(c,d,b) < 0
def clearance(P, Q):
    for i in range(len(P)):
        for j in range(len(Q)):
            if cross_seg(P[i], P[(i+1)%len(P)], Q[j], Q[(j+1)%len(Q)]): return -1
    if inside(Q, P[0]) or inside(P, Q[0]): return -1
    d = min(segdist(p, Q[j], Q[(j+1)%len(Q)]) for p in P for j in range(len(Q)))
    return min(d, min(segdist(q, P[i], P[(i+1)%len(P)]) for q in Q for i in range(len(P))))

def border():
    t = 0.5; h = t / 2
    return [("border-bottom", "wall", ((0, h), (W, h), t)), ("border-top", "wall", ((0, W-h), (W, W-h), t)),
            ("border-left", "wall", ((h, 0), (h, W), t)), ("border-right", "wall", ((W-h, 0), (W-h, W), t))]
def rectpoly(x0, y0, x1, y1): return [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]

MIN_CLEAR = 0.45  # inches between a task pose and any obstacle
SCENES = {}  # name -> {"doc": scene document, "polys": {obstacle id: polygon, inches}}
def build(name, desc, obstacles, objects, tasks):
    polys = {}
    jobs = []
    for id, kind, g in obstacles:
        if kind == "wall":
            f, t, th = g; polys[id] = wallrect(f, t, th)
            jobs.append({"id": id, "wall": {"from": pt(f), "to": pt(t), "thickness": m(th)}})
        else:
            polys[id] = g
            jobs.append({"id": id, "polygon": {"outer": [pt(p) for p in g], "holes": []}})
    shapes = dict(objects)
    jtasks = []
    for task in tasks:
        tid, label, obj, start, goal = task[:5]
        need = task[5] if len(task) > 5 else MIN_CLEAR
        loc = shape_centred(shapes[obj])
        for which, pose in (("start", start), ("goal", goal)):
            P = place(loc, pose)
            for p in P:
                assert 0 <= p[0] <= W and 0 <= p[1] <= W, (name, tid, which, "outside")
            worst = min((clearance(P, Q), oid) for oid, Q in polys.items())
            assert worst[0] >= need - 1e-9, (name, tid, which, worst)
        def pose(p): return {"x": m(p[0]), "y": m(p[1]), "theta_deg": p[2]}
        jtasks.append({"id": tid, "object": obj, "label": label, "start": pose(start), "goal": pose(goal),
                       "tolerance": {"position": 0.005, "theta_deg": 6}})
    doc = {"format": "lcnp-scene/1", "name": name, "description": desc, "workspace": [0, 0, m(W), m(W)],
           "grid": [128, 128, 60], "obstacles": jobs,
           "objects": [{"id": oid, "shape": s} for oid, s in objects], "tasks": jtasks,
           "errors": {"push_direction_deg": 10, "position": 0.01, "theta_deg": 10}}
    SCENES[name] = {"doc": doc, "polys": polys}
    return len(jtasks)

n = 0
n += build("open-table", "An 18 in table with border walls and nothing else: free-space pushing.", border(),
      [("L", "l-shape"), ("bar", "rect-1x6"), ("tri", "triangle-right"), ("star", "star"), ("sq", "square-2")],
      [("l-translate", "free-space", "L", (4, 4, 0), (13, 12, 0)),
       ("l-rotate", "free-space", "L", (9, 9, 0), (9, 9, 180)),
       ("l-across", "free-space", "L", (4, 14, 90), (14, 4, -90)),
       ("bar-turn", "free-space", "bar", (5, 5, 0), (12, 12, 90)),
       ("star-move", "free-space", "star", (14, 4, 0), (4, 13, 36)),
       ("square-move", "free-space", "sq", (3, 9, 0), (15, 9, 45))])
n += build("wall-slide", "A wall from the left border to 5 in short of the right one, to slide along and go around.",
      border() + [("wall-middle", "wall", ((0.5, 9), (13, 9), 0.5))],
      [("peg", "rect-1x3"), ("L", "l-shape"), ("tri", "triangle-equilateral")],
      [("slide-below", "wall-slide", "peg", (3, 7.5, 0), (11, 7.5, 0)),
       ("around-end", "corner", "L", (3, 5, 0), (3, 13, 0)),
       ("slide-above", "wall-slide", "tri", (11, 11.5, 0), (3, 11.5, 0))])
n += build("gap", "Two blocks across the table leave a 3 in gap in the middle.",
      border() + [("block-left", "poly", rectpoly(0.5, 8.5, 7.5, 9.5)), ("block-right", "poly", rectpoly(10.5, 8.5, 17.5, 9.5))],
      [("L", "l-shape"), ("bar", "rect-1x6"), ("sq", "square-2"), ("tri", "triangle-right")],
      [("l-through-gap", "gap", "L", (5, 4, 0), (13, 14, 0)),
       ("bar-through-gap", "gap", "bar", (9, 4, 0), (9, 14, 0)),
       ("square-through-gap", "gap", "sq", (14, 4, 0), (4, 14, 0)),
       ("tri-through-gap", "gap", "tri", (4, 14, 0), (14, 4, 90))])
n += build("peg-in-hole", "Planar peg-in-hole: a 1.5 in wide, 4 in deep slot for the 1 x 3 in peg in the top blocks.",
      border() + [("block-left", "poly", rectpoly(0.5, 13.5, 8.25, 17.5)), ("block-right", "poly", rectpoly(9.75, 13.5, 17.5, 17.5)),
                  ("block-middle", "poly", rectpoly(11, 6, 13, 9))],
      [("peg", "rect-1x3"), ("L", "l-shape")],
      [("insert", "peg-in-hole", "peg", (4, 4, 0), (9, 15.5, 90), 0.25),
       ("insert-from-right", "peg-in-hole", "peg", (15, 4, 45), (9, 15.5, 90), 0.25),
       ("extract", "peg-in-hole", "peg", (9, 15.5, 90), (5, 9, 0), 0.25),
       ("l-park", "corner", "L", (15, 4, 0), (4, 10, 90))])
n += build("wall-sequence", "Three similar walls in a row (thesis Fig. 4-31): three tasks in succession, each past one wall.",
      border() + [("wall-a", "wall", ((4.5, 0.5), (4.5, 12.5), 0.5)), ("wall-b", "wall", ((9, 17.5), (9, 5.5), 0.5)),
                  ("wall-c", "wall", ((13.5, 0.5), (13.5, 12.5), 0.5))],
      [("L", "l-shape"), ("peg", "rect-1x3")],
      [("wall-1", "corner", "L", (2.5, 3.5, 90), (6.75, 9, 90)),
       ("wall-2", "corner", "L", (6.75, 9, 90), (11.25, 9, 90)),
       ("wall-3", "corner", "L", (11.25, 9, 90), (15.5, 3.5, 90)),
       ("slalom", "corner", "peg", (2.5, 3, 90), (15.5, 3, 90))])
n += build("clutter", "Ten obstacles of several shapes with passages 1.5 to 3 in wide.",
      border() + [("block-a", "poly", rectpoly(3, 3, 6, 5)), ("block-b", "poly", rectpoly(9, 2, 11, 6)),
                  ("tri-c", "poly", [[13.5, 2.5], [16.5, 2.5], [15, 6]]), ("wall-d", "wall", ((2, 8.5), (7, 8.5), 0.5)),
                  ("pent-e", "poly", [[10 + 1.5*math.cos(math.pi/2 + 2*math.pi*i/5), 9.5 + 1.5*math.sin(math.pi/2 + 2*math.pi*i/5)] for i in range(5)]),
                  ("block-f", "poly", rectpoly(13, 8, 16, 10)),
                  ("ell-g", "poly", [[2, 12], [5, 12], [5, 13], [3, 13], [3, 15.5], [2, 15.5]]),
                  ("diamond-h", "poly", [[8.5, 12.5], [10, 14], [8.5, 15.5], [7, 14]]),
                  ("wall-i", "wall", ((12, 12), (12, 16), 0.5)), ("block-j", "poly", rectpoly(14, 13, 16.5, 15))],
      [("sq", "square-1"), ("blk", "rect-1x2"), ("Ls", "l-small"), ("L", "l-shape"), ("tri", "triangle-small")],
      [("c-square", "clutter", "sq", (1.5, 1.5, 0), (16.5, 16.5, 0)),
       ("c-block", "clutter", "blk", (7.5, 3, 90), (14, 11.25, 0)),
       ("c-l-small", "clutter", "Ls", (1.75, 10.2, 0), (15.25, 11.22, 0)),
       ("c-l", "clutter", "L", (4, 10.125, 0), (4.75, 15.25, 0)),
       ("c-tri", "clutter", "tri", (12.25, 4, 0), (5.5, 14.5, 45))])
n += build("detour", "Two walls across the table, each with a 2.4 in gap near the bottom: the short route threads both "
      "gaps, a completely different, longer one goes over the walls' open top ends.",
      border() + [("wall-a-low", "poly", rectpoly(6, 0.5, 7, 2.8)), ("wall-a-high", "poly", rectpoly(6, 5.2, 7, 10)),
                  ("wall-b-low", "poly", rectpoly(11, 0.5, 12, 2.8)), ("wall-b-high", "poly", rectpoly(11, 5.2, 12, 10))],
      [("sq", "square-2")],
      [("gap-or-round", "gap", "sq", (3, 7, 0), (15, 7, 0))])

# ---- The task library at the thesis's scale (issue #15) ----
LIBRARY_SHAPES = ["l-shape", "l-small", "l-long", "l-thin", "rect-1x2", "rect-1x3", "rect-1x4", "rect-1x6",
                  "rect-2x3", "rect-1p5x4", "square-1", "square-2", "triangle-equilateral", "triangle-right",
                  "triangle-isosceles", "triangle-obtuse", "triangle-small", "quad-trapezoid", "quad-parallelogram",
                  "quad-kite", "hexagon", "pentagon", "octagon", "star", "t-shape", "u-shape", "z-shape", "cross",
                  "arrow", "chevron"]
TASKS_PER_SHAPE = 20
# Tasks per label and shape, and the environment each label's tasks are proposed in.
QUOTA = [("free-space", 4), ("wall-slide", 3), ("gap", 3), ("corner", 3), ("peg-in-hole", 2), ("clutter", 5)]
LABEL_SCENES = {"free-space": ["open-table"], "wall-slide": ["wall-slide"], "gap": ["gap"],
                "corner": ["open-table", "wall-slide"], "peg-in-hole": ["peg-in-hole"], "clutter": ["clutter"]}
SEED = 15
LIB_CLEAR = 0.3    # inches between a proposed pose and any obstacle (the grid's cell is 0.14 in)
SLOT_CLEAR = 0.2   # inside the peg-in-hole slot (a pose anywhere in its 0.14 in cell must stay clear)

def extent(loc, t):
    P = place(loc, (0, 0, t))
    return min(p[0] for p in P), max(p[0] for p in P), min(p[1] for p in P), max(p[1] for p in P)

def propose(rng, label, scene, loc):
    """One (start, goal) proposal of `label` in `scene` for the centred outline `loc` (inches, degrees)."""
    th = lambda: 6 * rng.randrange(60)
    def anywhere(lo, hi):
        return (rng.uniform(lo, hi), rng.uniform(lo, hi), th())
    def along(t, x0, x1, edge, side, gap):
        # the outline's edge nearest `edge` (a y value) `gap` away on `side` (+1 above, -1 below)
        a, b, c, d = extent(loc, t)
        y = edge + gap - c if side > 0 else edge - gap - d
        return (rng.uniform(x0, x1), y, t)
    if label == "free-space":
        while True:
            a, b = anywhere(4, 14), anywhere(4, 14)
            if math.hypot(a[0] - b[0], a[1] - b[1]) >= 4: return a, b
    if label == "clutter":
        while True:
            a, b = anywhere(1.5, 16.5), anywhere(1.5, 16.5)
            if math.hypot(a[0] - b[0], a[1] - b[1]) >= 6: return a, b
    if label == "wall-slide":  # along the middle wall (y 8.75 to 9.25, x up to 13), both on one side
        side = rng.choice([-1, 1]); t = th(); gap = rng.uniform(0.3, 0.6)
        edge = 9.25 if side > 0 else 8.75
        while True:
            a, b = along(t, 2.5, 11.5, edge, side, gap), along(rng.choice([t, th()]), 2.5, 11.5, edge, side, gap)
            if abs(a[0] - b[0]) >= 5: return (a, b) if rng.random() < 0.5 else (b, a)
    if label == "corner":  # the goal tucked into a corner: the table's, or where the middle wall meets the left border
        t = th(); x0, x1, y0, y1 = extent(loc, t); g = rng.uniform(0.3, 0.55)
        if scene == "open-table":
            cx, cy = rng.choice([(0, 0), (1, 0), (0, 1), (1, 1)])
            x = 0.5 + g - x0 if cx == 0 else W - 0.5 - g - x1
            y = 0.5 + g - y0 if cy == 0 else W - 0.5 - g - y1
            goal = (x, y, t)
            start = anywhere(5, 13)
        else:
            side = rng.choice([-1, 1])
            x = 0.5 + g - x0
            y = 9.25 + g - y0 if side > 0 else 8.75 - g - y1
            goal = (x, y, t)
            start = (rng.uniform(5, 13), rng.uniform(11.5, 15.5) if side > 0 else rng.uniform(2.5, 6.5), th())
        return (start, goal) if rng.random() < 0.75 else (goal, start)
    if label == "gap":  # from one side of the blocks (y 8.5 to 9.5) to the other
        a = (rng.uniform(3, 15), rng.uniform(2.5, 6.5), th())
        b = (rng.uniform(3, 15), rng.uniform(11.5, 15.5), th())
        return (a, b) if rng.random() < 0.5 else (b, a)
    if label == "peg-in-hole":  # into (or out of) the slot x 8.25 to 9.75, y 13.5 to 17.5
        fits = [t for t in range(0, 360, 6) if extent(loc, t)[1] - extent(loc, t)[0] <= 1.5 - 2 * SLOT_CLEAR]
        if not fits: return None
        t = rng.choice(fits); x0, x1, y0, y1 = extent(loc, t)
        inside = (9 - (x0 + x1) / 2, 17.5 - SLOT_CLEAR - 0.05 - rng.uniform(0, 0.6) - y1, t)
        outside = (rng.uniform(2.5, 15.5), rng.uniform(2.5, 5.5), th())
        return (outside, inside) if rng.random() < 0.6 else (inside, outside)
    raise ValueError(label)

def fits_scene(scene, loc, pose, need):
    P = place(loc, pose)
    if any(not (0 <= p[0] <= W and 0 <= p[1] <= W) for p in P): return False
    return min(clearance(P, Q) for Q in SCENES[scene]["polys"].values()) >= need - 1e-9

def object_id(scene, shape):
    for o in SCENES[scene]["doc"]["objects"]:
        if o["shape"] == shape: return o["id"]
    SCENES[scene]["doc"]["objects"].append({"id": shape, "shape": shape})
    return shape

def task_json(tid, label, obj, start, goal):
    def pose(p): return {"x": m(p[0]), "y": m(p[1]), "theta_deg": p[2] % 360 if p[2] % 360 <= 180 else p[2] % 360 - 360}
    return {"id": tid, "object": obj, "label": label, "start": pose(start), "goal": pose(goal),
            "tolerance": {"position": 0.005, "theta_deg": 6}}

def write_scenes(folder):
    for name, sc in SCENES.items():
        with open(os.path.join(folder, name + ".json"), "w") as f:
            json.dump(sc["doc"], f, indent=2)
            f.write("\n")

def check(lcnp, folder):
    """{(scene, task id): verdict} from `lcnp tasks FILE --check --json` over the scenes in `folder`."""
    out = {}
    for name in SCENES:
        r = subprocess.run([lcnp, "tasks", os.path.join(folder, name + ".json"), "--check", "--json"],
                           capture_output=True, text=True)
        if r.returncode not in (0, 2): sys.exit("lcnp tasks failed on %s: %s" % (name, r.stderr))
        for t in json.loads(r.stdout)["tasks"]: out[(name, t["id"])] = t["check"]["verdict"]
    return out

def counts(shape):
    c = {}
    for name, sc in SCENES.items():
        ids = {o["id"]: o["shape"] for o in sc["doc"]["objects"]}
        for t in sc["doc"]["tasks"]:
            if ids[t["object"]] == shape: c[t["label"]] = c.get(t["label"], 0) + 1
    return c

def plan_quota(shape, loc):
    """Tasks still to make per label: the quota less the hand-placed tasks, the labels a shape cannot
    have (peg-in-hole for an outline wider than the slot) handed on to the others in QUOTA order."""
    have = counts(shape)
    want = {l: max(0, q - have.get(l, 0)) for l, q in QUOTA}
    if not any(extent(loc, t)[1] - extent(loc, t)[0] <= 1.5 - 2 * SLOT_CLEAR for t in range(0, 360, 6)):
        want["peg-in-hole"] = 0
    total = sum(have.values())
    order = [l for l, _ in QUOTA if l != "peg-in-hole"]
    i = 0
    while total + sum(want.values()) > TASKS_PER_SHAPE:  # hand-placed tasks beyond a label's quota
        l = order[-1 - i % len(order)]
        if want[l] > 0: want[l] -= 1
        i += 1
    while total + sum(want.values()) < TASKS_PER_SHAPE:
        want[order[i % len(order)]] += 1
        i += 1
    return want

def library(lcnp):
    rng = random.Random(SEED)
    pending = {}  # (scene, task id) -> (shape, label)
    need = {}
    for shape in LIBRARY_SHAPES:
        need[shape] = plan_quota(shape, shape_centred(shape))
    passed = {}
    for rnd in range(10):  # rounds of proposals: each proposes twice what is missing, the check keeps the good ones
        proposed = 0
        for shape in LIBRARY_SHAPES:
            loc = shape_centred(shape)
            for label, _ in QUOTA:
                for k in range(4 * need[shape][label]):
                    scene = rng.choice(LABEL_SCENES[label])
                    for attempt in range(200):
                        p = propose(rng, label, scene, loc)
                        if p is None: break
                        c = SLOT_CLEAR if label == "peg-in-hole" else LIB_CLEAR
                        if all(fits_scene(scene, loc, q, c) for q in p): break
                    else:
                        p = None
                    if p is None: continue
                    obj = object_id(scene, shape)
                    tid = "%s-%s-r%d-%d" % (label, shape, rnd, k)
                    SCENES[scene]["doc"]["tasks"].append(task_json(tid, label, obj, *p))
                    pending[(scene, tid)] = (shape, label)
                    proposed += 1
        if not proposed: break
        with tempfile.TemporaryDirectory() as tmp:
            write_scenes(tmp)
            verdict = check(lcnp, tmp)
        for (scene, tid), (shape, label) in list(pending.items()):
            keep = verdict[(scene, tid)] == "free, connected" and need[shape][label] > 0
            if keep:
                need[shape][label] -= 1
                passed[(shape, label)] = passed.get((shape, label), 0) + 1
            else:
                SCENES[scene]["doc"]["tasks"] = [t for t in SCENES[scene]["doc"]["tasks"] if t["id"] != tid]
            del pending[(scene, tid)]
        # A label a shape did not pass in a round after the first (a wide outline in clutter's passages or
        # the gap) hands what it still lacks on to the labels that pass (free-space, corner, wall-slide).
        if rnd >= 1:
            for shape in LIBRARY_SHAPES:
                for hard in ("clutter", "gap", "peg-in-hole"):
                    if need[shape][hard] > 0 and passed.get((shape, hard), 0) == 0:
                        for i in range(need[shape][hard]):
                            need[shape][("free-space", "corner", "wall-slide")[i % 3]] += 1
                        need[shape][hard] = 0
        passed = {}
        missing = sum(sum(v.values()) for v in need.values())
        print("round %d: %d proposed, %d still missing" % (rnd, proposed, missing))
        if not missing: break
    # Generated tasks after the hand-placed ones, grouped by shape then label (one C-space per run of
    # a shape), renamed <label>-<shape>-<n>; objects no task uses dropped.
    made = re.compile(r"^(.*)-r\d+-\d+$")
    lorder = [l for l, _ in QUOTA]
    for name, sc in SCENES.items():
        hand = [t for t in sc["doc"]["tasks"] if not made.match(t["id"])]
        gen = [t for t in sc["doc"]["tasks"] if made.match(t["id"])]
        shape_of = {o["id"]: o["shape"] for o in sc["doc"]["objects"]}
        gen.sort(key=lambda t: (LIBRARY_SHAPES.index(shape_of[t["object"]]), lorder.index(t["label"])))
        seen = {}
        for t in gen:
            base = made.match(t["id"]).group(1)
            seen[base] = seen.get(base, 0) + 1
            t["id"] = "%s-%d" % (base, seen[base])
        sc["doc"]["tasks"] = hand + gen
        used = {t["object"] for t in sc["doc"]["tasks"]}
        sc["doc"]["objects"] = [o for o in sc["doc"]["objects"] if o["id"] in used]
    for shape in LIBRARY_SHAPES:
        c = counts(shape)
        if sum(c.values()) != TASKS_PER_SHAPE: sys.exit("%s: %d tasks (%s), expected %d" % (shape, sum(c.values()), c, TASKS_PER_SHAPE))

ap = argparse.ArgumentParser(description=__doc__)
ap.add_argument("--lcnp", default=os.path.join(OUT, "..", "..", "build", "app", "lcnp"), help="the lcnp binary that checks the tasks")
args = ap.parse_args()
library(args.lcnp)
write_scenes(OUT)
final = check(args.lcnp, OUT)
bad = {k: v for k, v in final.items() if v != "free, connected"}
if bad: sys.exit("tasks failing the check after writing: %s" % bad)
print(sum(len(sc["doc"]["tasks"]) for sc in SCENES.values()), "tasks,", len(LIBRARY_SHAPES), "library shapes")
