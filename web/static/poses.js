// A start or goal inside an obstacle, found before anything runs: the object placed there overlaps
// an obstacle (touching counts, as core/scene collidingObstacles). The snapped pose is the one the planner would use instead — the nearest free cell by the
// same breadth-first search over the 6-neighbourhood as core/cspace OccupancyGrid::nearestFree (+x −x
// +y −y +θ −θ, θ wrapping), on the occupancy of GET …/slice?format=json, fetched per slice as needed.

import { inside, placed } from './draw.js';

function segmentsMeet(a, b, c, d) {
  const o = (p, q, r) => Math.sign((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]));
  const on = (p, q, r) => Math.min(p[0], q[0]) <= r[0] && r[0] <= Math.max(p[0], q[0]) && Math.min(p[1], q[1]) <= r[1] && r[1] <= Math.max(p[1], q[1]);
  const o1 = o(a, b, c), o2 = o(a, b, d), o3 = o(c, d, a), o4 = o(c, d, b);
  if (o1 !== o2 && o3 !== o4) return true;
  return (o1 === 0 && on(a, b, c)) || (o2 === 0 && on(a, b, d)) || (o3 === 0 && on(c, d, a)) || (o4 === 0 && on(c, d, b));
}

const inShape = (sh, p) => inside(sh.outer, p) && !(sh.holes || []).some((h) => inside(h, p));

/** Do two shapes ({outer, holes}) overlap? An edge meeting an edge, or a vertex of one inside the other. */
export function shapesOverlap(a, b) {
  const loops = (s) => [s.outer, ...(s.holes || [])];
  for (const la of loops(a)) for (const lb of loops(b))
    for (let i = 0; i < la.length; ++i) for (let j = 0; j < lb.length; ++j)
      if (segmentsMeet(la[i], la[(i + 1) % la.length], lb[j], lb[(j + 1) % lb.length])) return true;
  return inShape(b, a.outer[0]) || inShape(a, b.outer[0]);
}

/** The obstacles (GET /scene's shapes) that `object` ({outer, holes}, object frame) overlaps at `pose`. */
export function collidingObstacles(shapes, object, pose) {
  const at = { outer: placed(object.outer, pose), holes: (object.holes || []).map((h) => placed(h, pose)) };
  return shapes.filter((sh) => sh.role === 'obstacle' && shapesOverlap(at, sh)).map((sh) => sh.id);
}

/**
 * The first of the task's start and goal where the object overlaps an obstacle, as {which, pose,
 * obstacles, snapped} (snapped: the planner's pose when the cell is occupied, else null), or null.
 * getSlice(k, theta_deg) → the slice JSON.
 */
export async function blockedPose(task, grid, getSlice, shapes, object) {
  const [nx, ny, nt] = grid || [0, 0, 0];  // no grid yet: the overlap is said, the snap waits for the C-space
  const slices = new Map();
  const sliceAt = async (k) => {
    if (!slices.has(k)) slices.set(k, await getSlice(k, (k * 360) / nt));
    return slices.get(k);
  };
  const occupied = async (c) => (await sliceAt(c[2])).rows[c[1]][c[0]] === '1';
  for (const which of ['start', 'goal']) {
    const p = task[which];
    const hit = collidingObstacles(shapes, object, p);
    if (!hit.length) continue;
    if (!grid) return { which, pose: p, obstacles: hit, snapped: null, noGrid: true };
    const k0 = Math.round((((p.theta_deg % 360) + 360) % 360) / (360 / nt)) % nt;
    const s0 = await sliceAt(k0);
    const [x0, y0, x1, y1] = s0.workspace;
    const fi = (p.x - x0) / ((x1 - x0) / nx), fj = (p.y - y0) / ((y1 - y0) / ny);
    if (!(fi >= 0 && fj >= 0 && fi < nx && fj < ny)) return { which, pose: p, obstacles: hit, snapped: null };
    const start = [Math.floor(fi), Math.floor(fj), k0];
    if (!(await occupied(start))) return { which, pose: p, obstacles: hit, snapped: null };
    const seen = new Set([start.join()]);
    const queue = [start];
    let found = null;
    for (let head = 0; head < queue.length && !found && head < 200000; ++head) {
      const [i, j, k] = queue[head];
      for (const n of [[i + 1, j, k], [i - 1, j, k], [i, j + 1, k], [i, j - 1, k], [i, j, (k + 1) % nt], [i, j, (k + nt - 1) % nt]]) {
        if (n[0] < 0 || n[1] < 0 || n[0] >= nx || n[1] >= ny || seen.has(n.join())) continue;
        if (!(await occupied(n))) { found = n; break; }
        seen.add(n.join());
        queue.push(n);
      }
    }
    const snapped = found && {
      x: x0 + (found[0] + 0.5) * (x1 - x0) / nx, y: y0 + (found[1] + 0.5) * (y1 - y0) / ny,
      theta_deg: (found[2] * 360) / nt,
    };
    return { which, pose: p, obstacles: hit, snapped };
  }
  return null;
}
