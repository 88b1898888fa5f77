#!/usr/bin/env python3
# Generates assets/environments/*.json. Lengths in inches here, written in metres.
import json, math, os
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
        tid, obj, start, goal = task[:4]
        need = task[4] if len(task) > 4 else MIN_CLEAR
        loc = shape_centred(shapes[obj])
        for which, pose in (("start", start), ("goal", goal)):
            P = place(loc, pose)
            for p in P:
                assert 0 <= p[0] <= W and 0 <= p[1] <= W, (name, tid, which, "outside")
            worst = min((clearance(P, Q), oid) for oid, Q in polys.items())
            assert worst[0] >= need - 1e-9, (name, tid, which, worst)
        def pose(p): return {"x": m(p[0]), "y": m(p[1]), "theta_deg": p[2]}
        jtasks.append({"id": tid, "object": obj, "start": pose(start), "goal": pose(goal),
                       "tolerance": {"position": 0.005, "theta_deg": 6}})
    doc = {"format": "lcnp-scene/1", "name": name, "description": desc, "workspace": [0, 0, m(W), m(W)],
           "grid": [128, 128, 60], "obstacles": jobs,
           "objects": [{"id": oid, "shape": s} for oid, s in objects], "tasks": jtasks,
           "errors": {"push_direction_deg": 10, "position": 0.01, "theta_deg": 10}}
    with open(os.path.join(OUT, name + ".json"), "w") as f:
        json.dump(doc, f, indent=2)
        f.write("\n")
    return len(jtasks)

n = 0
n += build("open-table", "An 18 in table with border walls and nothing else: free-space pushing.", border(),
      [("L", "l-shape"), ("bar", "rect-1x6"), ("tri", "triangle-right"), ("star", "star"), ("sq", "square-2")],
      [("l-translate", "L", (4, 4, 0), (13, 12, 0)),
       ("l-rotate", "L", (9, 9, 0), (9, 9, 180)),
       ("l-across", "L", (4, 14, 90), (14, 4, -90)),
       ("bar-turn", "bar", (5, 5, 0), (12, 12, 90)),
       ("star-move", "star", (14, 4, 0), (4, 13, 36)),
       ("square-move", "sq", (3, 9, 0), (15, 9, 45))])
n += build("wall-slide", "A wall from the left border to 5 in short of the right one, to slide along and go around.",
      border() + [("wall-middle", "wall", ((0.5, 9), (13, 9), 0.5))],
      [("peg", "rect-1x3"), ("L", "l-shape"), ("tri", "triangle-equilateral")],
      [("slide-below", "peg", (3, 7.5, 0), (11, 7.5, 0)),
       ("around-end", "L", (3, 5, 0), (3, 13, 0)),
       ("slide-above", "tri", (11, 11.5, 0), (3, 11.5, 0))])
n += build("gap", "Two blocks across the table leave a 3 in gap in the middle.",
      border() + [("block-left", "poly", rectpoly(0.5, 8.5, 7.5, 9.5)), ("block-right", "poly", rectpoly(10.5, 8.5, 17.5, 9.5))],
      [("L", "l-shape"), ("bar", "rect-1x6"), ("sq", "square-2"), ("tri", "triangle-right")],
      [("l-through-gap", "L", (5, 4, 0), (13, 14, 0)),
       ("bar-through-gap", "bar", (9, 4, 0), (9, 14, 0)),
       ("square-through-gap", "sq", (14, 4, 0), (4, 14, 0)),
       ("tri-through-gap", "tri", (4, 14, 0), (14, 4, 90))])
n += build("peg-in-hole", "Planar peg-in-hole: a 1.5 in wide, 4 in deep slot for the 1 x 3 in peg in the top blocks.",
      border() + [("block-left", "poly", rectpoly(0.5, 13.5, 8.25, 17.5)), ("block-right", "poly", rectpoly(9.75, 13.5, 17.5, 17.5)),
                  ("block-middle", "poly", rectpoly(11, 6, 13, 9))],
      [("peg", "rect-1x3"), ("L", "l-shape")],
      [("insert", "peg", (4, 4, 0), (9, 15.5, 90), 0.25),
       ("insert-from-right", "peg", (15, 4, 45), (9, 15.5, 90), 0.25),
       ("extract", "peg", (9, 15.5, 90), (5, 9, 0), 0.25),
       ("l-park", "L", (15, 4, 0), (4, 10, 90))])
n += build("wall-sequence", "Three similar walls in a row (thesis Fig. 4-31): three tasks in succession, each past one wall.",
      border() + [("wall-a", "wall", ((4.5, 0.5), (4.5, 12.5), 0.5)), ("wall-b", "wall", ((9, 17.5), (9, 5.5), 0.5)),
                  ("wall-c", "wall", ((13.5, 0.5), (13.5, 12.5), 0.5))],
      [("L", "l-shape"), ("peg", "rect-1x3")],
      [("wall-1", "L", (2.5, 3.5, 90), (6.75, 9, 90)),
       ("wall-2", "L", (6.75, 9, 90), (11.25, 9, 90)),
       ("wall-3", "L", (11.25, 9, 90), (15.5, 3.5, 90)),
       ("slalom", "peg", (2.5, 3, 90), (15.5, 3, 90))])
n += build("clutter", "Ten obstacles of several shapes with passages 1.5 to 3 in wide.",
      border() + [("block-a", "poly", rectpoly(3, 3, 6, 5)), ("block-b", "poly", rectpoly(9, 2, 11, 6)),
                  ("tri-c", "poly", [[13.5, 2.5], [16.5, 2.5], [15, 6]]), ("wall-d", "wall", ((2, 8.5), (7, 8.5), 0.5)),
                  ("pent-e", "poly", [[10 + 1.5*math.cos(math.pi/2 + 2*math.pi*i/5), 9.5 + 1.5*math.sin(math.pi/2 + 2*math.pi*i/5)] for i in range(5)]),
                  ("block-f", "poly", rectpoly(13, 8, 16, 10)),
                  ("ell-g", "poly", [[2, 12], [5, 12], [5, 13], [3, 13], [3, 15.5], [2, 15.5]]),
                  ("diamond-h", "poly", [[8.5, 12.5], [10, 14], [8.5, 15.5], [7, 14]]),
                  ("wall-i", "wall", ((12, 12), (12, 16), 0.5)), ("block-j", "poly", rectpoly(14, 13, 16.5, 15))],
      [("sq", "square-1"), ("blk", "rect-1x2"), ("Ls", "l-small"), ("L", "l-shape"), ("tri", "triangle-small")],
      [("c-square", "sq", (1.5, 1.5, 0), (16.5, 16.5, 0)),
       ("c-block", "blk", (7.5, 3, 90), (14, 11.25, 0)),
       ("c-l-small", "Ls", (1.75, 10.2, 0), (15.25, 11.22, 0)),
       ("c-l", "L", (4, 10.125, 0), (4.75, 15.25, 0)),
       ("c-tri", "tri", (12.25, 4, 0), (5.5, 14.5, 45))])
n += build("detour", "Two walls across the table, each with a 2.4 in gap near the bottom: the short route threads both "
      "gaps, a completely different, longer one goes over the walls' open top ends.",
      border() + [("wall-a-low", "poly", rectpoly(6, 0.5, 7, 2.8)), ("wall-a-high", "poly", rectpoly(6, 5.2, 7, 10)),
                  ("wall-b-low", "poly", rectpoly(11, 0.5, 12, 2.8)), ("wall-b-high", "poly", rectpoly(11, 5.2, 12, 10))],
      [("sq", "square-2")],
      [("gap-or-round", "sq", (3, 7, 0), (15, 7, 0))])
print(n, "tasks")
