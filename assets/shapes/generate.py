#!/usr/bin/env python3
# Generates assets/shapes/*.json (lengths in inches here, written in metres).
import json, math, os
IN = 0.0254
out = os.path.dirname(os.path.abspath(__file__))
os.makedirs(out, exist_ok=True)

def r(v): return round(v * IN, 6)
def area(l): return 0.5 * sum(l[i][0]*l[(i+1)%len(l)][1] - l[(i+1)%len(l)][0]*l[i][1] for i in range(len(l)))
def convex(l):
    s = 0
    n = len(l)
    for i in range(n):
        a, b, c = l[i], l[(i+1)%n], l[(i+2)%n]
        cr = (b[0]-a[0])*(c[1]-b[1]) - (b[1]-a[1])*(c[0]-b[0])
        if abs(cr) < 1e-12: continue
        if s == 0: s = 1 if cr > 0 else -1
        elif (cr > 0) != (s > 0): return False
    return True

def rect(w, h): return [[0,0],[w,0],[w,h],[0,h]]
def regular(n, rad, rot=0.0):
    return [[rad*math.cos(rot + 2*math.pi*i/n), rad*math.sin(rot + 2*math.pi*i/n)] for i in range(n)]
def star(n, ro, ri):
    pts = []
    for i in range(2*n):
        rr = ro if i % 2 == 0 else ri
        a = math.pi/2 + math.pi*i/n
        pts.append([rr*math.cos(a), rr*math.sin(a)])
    return pts

shapes = []
def add(id, desc, tags, outer, holes=()):
    shapes.append((id, desc, list(tags), outer, list(holes)))

# L-shapes: the thesis's L (Fig. 4-7, 4-14, 4-22) and variants.
add("l-shape", "The thesis's L: legs 3 in and 2 in, 1 in wide", ["l-shape"], [[0,0],[3,0],[3,1],[1,1],[1,2],[0,2]])
add("l-small", "Small L: 2 x 2 in, 0.75 in wide", ["l-shape"], [[0,0],[2,0],[2,0.75],[0.75,0.75],[0.75,2],[0,2]])
add("l-long", "Long L: 4 x 2 in, 1 in wide", ["l-shape"], [[0,0],[4,0],[4,1],[1,1],[1,2],[0,2]])
add("l-thin", "Thin L: 3 x 3 in, 0.5 in wide", ["l-shape"], [[0,0],[3,0],[3,0.5],[0.5,0.5],[0.5,3],[0,3]])
# rectangles and squares
add("rect-1x6", "The 1 x 6 in bar of Appendix A", ["rectangle"], rect(6,1))
add("rect-1x3", "1 x 3 in peg", ["rectangle"], rect(3,1))
add("rect-1x2", "1 x 2 in block", ["rectangle"], rect(2,1))
add("rect-1x4", "1 x 4 in bar", ["rectangle"], rect(4,1))
add("rect-2x3", "2 x 3 in plate", ["rectangle"], rect(3,2))
add("rect-1p5x4", "1.5 x 4 in plate", ["rectangle"], rect(4,1.5))
add("square-1", "1 in square", ["square", "rectangle"], rect(1,1))
add("square-2", "2 in square", ["square", "rectangle"], rect(2,2))
add("square-3", "3 in square", ["square", "rectangle"], rect(3,3))
# triangles
add("triangle-equilateral", "Equilateral triangle, 3 in sides", ["triangle"], [[0,0],[3,0],[1.5,1.5*math.sqrt(3)]])
add("triangle-right", "Right triangle, legs 2 and 3 in", ["triangle"], [[0,0],[3,0],[0,2]])
add("triangle-isosceles", "Isosceles triangle, base 2 in, height 4 in", ["triangle"], [[0,0],[2,0],[1,4]])
add("triangle-obtuse", "Obtuse triangle, base 4 in", ["triangle"], [[0,0],[4,0],[3,1.5]])
add("triangle-small", "Right isosceles triangle, 1.5 in legs", ["triangle"], [[0,0],[1.5,0],[0,1.5]])
# quadrilaterals
add("quad-trapezoid", "Trapezoid, bases 4 and 2 in, height 1.5 in", ["quadrilateral"], [[0,0],[4,0],[3,1.5],[1,1.5]])
add("quad-parallelogram", "Parallelogram, 3 in base, 1.5 in high, 1 in shear", ["quadrilateral"], [[0,0],[3,0],[4,1.5],[1,1.5]])
add("quad-kite", "Kite, 2 x 3.5 in", ["quadrilateral"], [[0,-1],[1,0],[0,2.5],[-1,0]])
add("quad-irregular", "Irregular convex quadrilateral", ["quadrilateral"], [[0,0],[3.5,0.4],[2.8,2.2],[0.3,1.6]])
add("quad-dart", "Dart (non-convex quadrilateral), 3 x 3 in", ["quadrilateral", "non-convex"], [[0,0],[1.5,1],[3,0],[1.5,3]])
# T, U, cross, others
add("t-shape", "T: 3 in bar on a 1 x 2 in stem", ["t-shape"], [[1,0],[2,0],[2,2],[3,2],[3,3],[0,3],[0,2],[1,2]])
add("t-wide", "Wide T: 4 in bar, 0.75 in thick, 2.25 in stem", ["t-shape"], [[1.5,0],[2.5,0],[2.5,2.25],[4,2.25],[4,3],[0,3],[0,2.25],[1.5,2.25]])
add("u-shape", "U: 3 x 2.5 in, 0.75 in walls", ["u-shape"], [[0,0],[3,0],[3,2.5],[2.25,2.5],[2.25,0.75],[0.75,0.75],[0.75,2.5],[0,2.5]])
add("u-deep", "Deep U: 2.5 x 3.5 in, 0.6 in walls", ["u-shape"], [[0,0],[2.5,0],[2.5,3.5],[1.9,3.5],[1.9,0.6],[0.6,0.6],[0.6,3.5],[0,3.5]])
add("c-shape", "C: 2.5 x 3 in, 0.75 in thick", ["u-shape"], [[0,0],[2.5,0],[2.5,0.75],[0.75,0.75],[0.75,2.25],[2.5,2.25],[2.5,3],[0,3]])
add("cross", "Plus sign, 3 in, 1 in arms", ["cross"], [[1,0],[2,0],[2,1],[3,1],[3,2],[2,2],[2,3],[1,3],[1,2],[0,2],[0,1],[1,1]])
add("z-shape", "Z: 3 x 2.5 in", [], [[0,0],[2,0],[2,0.75],[1.5,0.75],[1.5,1.75],[3,1.75],[3,2.5],[1,2.5],[1,1.75],[0.75,1.75],[0.75,0.75],[0,0.75]])
add("step", "Three-step staircase, 3 x 3 in", [], [[0,0],[3,0],[3,1],[2,1],[2,2],[1,2],[1,3],[0,3]])
add("arrow", "Arrow, 4 in long", [], [[0,0.5],[2.5,0.5],[2.5,0],[4,1],[2.5,2],[2.5,1.5],[0,1.5]])
add("chevron", "Chevron (V), 3 in wide", [], [[0,0],[1.5,1.2],[3,0],[3,1],[1.5,2.2],[0,1]])
add("e-shape", "E comb, 2 x 3 in", [], [[0,0],[2,0],[2,0.6],[0.6,0.6],[0.6,1.2],[1.6,1.2],[1.6,1.8],[0.6,1.8],[0.6,2.4],[2,2.4],[2,3],[0,3]])
add("star", "Five-pointed star, 3 in across", ["star"], star(5, 1.5, 0.6))
add("star-4", "Four-pointed star, 3 in across", ["star"], star(4, 1.5, 0.55))
add("pentagon", "Regular pentagon, 1.25 in radius", [], regular(5, 1.25, math.pi/2))
add("hexagon", "Regular hexagon, 1.25 in radius", [], regular(6, 1.25))
add("octagon", "Regular octagon, 1 in radius", [], regular(8, 1.0, math.pi/8))
# with holes
add("frame-square", "Square frame, 3 in with a 1.5 in square hole", ["hole", "square"], rect(3,3), [[[0.75,0.75],[0.75,2.25],[2.25,2.25],[2.25,0.75]]])
add("ring-hexagon", "Hexagonal nut, 1.5 in radius with a 0.6 in hexagonal hole", ["hole"], regular(6, 1.5), [list(reversed(regular(6, 0.6)))])
add("plate-two-holes", "2 x 4 in plate with two 0.6 in square holes", ["hole", "rectangle"], rect(4,2), [[[0.6,0.7],[0.6,1.3],[1.2,1.3],[1.2,0.7]], [[2.8,0.7],[2.8,1.3],[3.4,1.3],[3.4,0.7]]])

ids = set()
for id, desc, tags, outer, holes in shapes:
    assert id not in ids; ids.add(id)
    xs = [p[0] for p in outer]; ys = [p[1] for p in outer]
    size = max(max(xs)-min(xs), max(ys)-min(ys))
    assert 1 - 1e-9 <= size <= 6 + 1e-9, (id, size)
    tags = list(tags)
    if holes or not convex(outer):
        if "non-convex" not in tags: tags.append("non-convex")
    else:
        tags.append("convex")
    if area(outer) < 0: outer = list(reversed(outer))
    doc = {"id": id, "description": desc, "tags": tags,
           "polygon": {"outer": [[r(x), r(y)] for x, y in outer],
                       "holes": [[[r(x), r(y)] for x, y in h] for h in holes]}}
    with open(os.path.join(out, id + ".json"), "w") as f:
        f.write(json.dumps(doc, indent=None, separators=(", ", ": ")) + "\n")
print(len(shapes), "shapes")
