// The car domain (thesis §4.3, docs/car.md) in the browser: the car scene on the table canvas (the
// workspace, obstacles, the car at its start and goal with the goal tolerance), and after a run the
// backchained path (car outlines along it, forwards and backwards in two colours, reversals marked),
// the tracked run under noise, and on request the holonomic path with the plain controller's run
// (Fig. 4-38). Data: GET /scene in the car domain ({domain, car_scene, drawing, car_drawing}: the
// path split at its reversals and the outlines come drawn from core/view) and the state's "car_run"
// (carRunToJson with paths: the tracked run, the holonomic path). Metres throughout.
import { count, degDelta } from './format.js';

// The colours: core/view's one palette (the studio's), read from palette.json (generated from
// core/view/car_palette.h and palette.h) by loadCarPalette(); these are only until it has loaded.
export const CAR_COLOURS = {
  table: '#3b3d45', border: '#333338', grid: '#ffffff0e', obstacle: '#4d6185', obstacleEdge: '#333338',
  start: '#33a64d', startFill: '#33a64d73', goal: '#8c4dcc', goalFill: '#8c4dcc40', forward: '#409eff',
  backward: '#ff8c1f', reversal: '#f240d9', tracked: '#ffe633', trackedFill: '#ffe63340', replanned: '#33f28c',
  holonomic: '#d9d9e6', plain: '#f24d4d', tolerance: '#f2f2f2', legend: '#eeeeee',
};

const opaque = (hex) => hex.slice(0, 7);

/** Fills CAR_COLOURS from palette.json (the shared palette); resolves when done. */
export async function loadCarPalette(fetchJson) {
  const p = await fetchJson('/palette.json');
  const r = p.roles, c = p.car;
  Object.assign(CAR_COLOURS, {
    table: c.ground, border: r.workspace, grid: c.grid, obstacle: opaque(r.obstacle), obstacleEdge: r.workspace,
    start: opaque(r['start-ghost']), startFill: r['start-ghost'], goal: opaque(r['goal-ghost']), goalFill: opaque(r['goal-ghost']) + '40',
    forward: opaque(c.forward), backward: opaque(c.backward), reversal: opaque(c.reversal), tracked: opaque(c.track),
    trackedFill: c['tracked-car'], replanned: opaque(c.replanned), holonomic: opaque(c.holonomic), plain: opaque(c.plain),
    tolerance: opaque(c.tolerance),
  });
}

const LEGEND_H = 44;  // px strip under the workspace for the legend (two rows)

/** Canvas height that fits the workspace at the canvas' width (plus the legend strip). */
export function carCanvasHeight(width, ws) {
  const [x0, y0, x1, y1] = ws;
  const m = 12;
  const h = Math.round((width - 2 * m) * (y1 - y0) / (x1 - x0)) + 2 * m + LEGEND_H;
  return Math.max(240, Math.min(900, h));
}

/** Metres → canvas pixels (y up) fitting the workspace above the legend strip. */
export function carView(canvas, ws) {
  const [x0, y0, x1, y1] = ws;
  const m = 12;
  const hAvail = canvas.height - 2 * m - LEGEND_H;
  const s = Math.min((canvas.width - 2 * m) / (x1 - x0), hAvail / (y1 - y0));
  const top = m + hAvail - (y1 - y0) * s;  // workspace flush with the legend strip
  return {
    s,
    px: (x, y) => [m + (x - x0) * s, top + (y1 - y) * s],
    toTable: (px, py) => [x0 + (px - m) / s, y1 - (py - top) / s],
    legendY: canvas.height - LEGEND_H + 4,
  };
}

/** A loop of [x, y] in the car frame placed at pose [x, y, theta_deg]. */
export function placeLoop(loop, pose) {
  const t = pose[2] * Math.PI / 180, c = Math.cos(t), s = Math.sin(t);
  return loop.map(([x, y]) => [pose[0] + c * x - s * y, pose[1] + s * x + c * y]);
}

const asArray = (p) => (Array.isArray(p) ? p : [p.x, p.y, p.theta_deg]);

function strokeLoop(ctx, v, loop, stroke, width, fill, dash) {
  ctx.beginPath();
  loop.forEach(([x, y], i) => { const [px, py] = v.px(x, y); if (i) ctx.lineTo(px, py); else ctx.moveTo(px, py); });
  ctx.closePath();
  if (fill) { ctx.fillStyle = fill; ctx.fill('evenodd'); }
  if (stroke) {
    ctx.setLineDash(dash || []);
    ctx.strokeStyle = stroke;
    ctx.lineWidth = width;
    ctx.stroke();
    ctx.setLineDash([]);
  }
}

function polyline(ctx, v, pts, colour, width, dash) {
  if (pts.length < 2) return;
  ctx.beginPath();
  pts.forEach((p, i) => { const [px, py] = v.px(p[0], p[1]); if (i) ctx.lineTo(px, py); else ctx.moveTo(px, py); });
  ctx.setLineDash(dash || []);
  ctx.strokeStyle = colour;
  ctx.lineWidth = width;
  ctx.lineJoin = 'round';
  ctx.stroke();
  ctx.setLineDash([]);
}

// The car body at a pose with a mark at its front (which way it faces): a filled wedge, or for the
// outlines along a path a light outline with a line across the front axle's side.
function drawCarAt(ctx, v, body, pose, stroke, width, fill, dash, light = false) {
  const loop = placeLoop(body, pose);
  const xs = body.map((p) => p[0]), ys = body.map((p) => p[1]);
  const front = Math.max(...xs), w = Math.max(...ys);
  if (light) {
    ctx.globalAlpha = 0.55;
    strokeLoop(ctx, v, loop, stroke, width, null);
    const [a, b] = placeLoop([[front - 0.3 * w, w], [front - 0.3 * w, -w]], pose);
    polyline(ctx, v, [a, b], stroke, width);
    ctx.globalAlpha = 1;
    return;
  }
  strokeLoop(ctx, v, loop, stroke, width, fill, dash);
  const nose = placeLoop([[front - 0.25 * w, 0], [front, 0.6 * w], [front, -0.6 * w]], pose);
  strokeLoop(ctx, v, nose, stroke, width, stroke);
}

function circle(ctx, v, x, y, r_px, stroke, fill, width = 1.5, dash) {
  const [px, py] = v.px(x, y);
  ctx.beginPath();
  ctx.arc(px, py, r_px, 0, 2 * Math.PI);
  if (fill) { ctx.fillStyle = fill; ctx.fill(); }
  ctx.setLineDash(dash || []);
  ctx.strokeStyle = stroke;
  ctx.lineWidth = width;
  ctx.stroke();
  ctx.setLineDash([]);
}

// Every entry shows: a row that is full wraps to the next one (the strip has room for two).
function drawLegend(ctx, canvas, v, items) {
  ctx.font = '12px system-ui, sans-serif';
  ctx.textBaseline = 'middle';
  let x = 12, y = v.legendY + 8;
  const placed = [];
  ctx.fillStyle = CAR_COLOURS.table;  // the strip in the ground's colour: the light entries show
  ctx.fillRect(0, v.legendY - 4, canvas.width, canvas.height - v.legendY + 4);
  for (const [label, colour, kind] of items) {
    const w = 26 + ctx.measureText(label).width;
    if (x + w > canvas.width - 4 && x > 12) { x = 12; y += 18; }
    if (kind === 'dot') {
      ctx.beginPath(); ctx.arc(x + 7, y, 5, 0, 2 * Math.PI);
      ctx.fillStyle = colour; ctx.fill(); ctx.strokeStyle = '#000'; ctx.lineWidth = 1; ctx.stroke();
    } else if (kind === 'fill') {
      ctx.fillStyle = colour; ctx.fillRect(x, y - 5, 16, 10);
    } else {
      ctx.setLineDash(kind === 'dash' ? [5, 3] : []);
      ctx.strokeStyle = colour; ctx.lineWidth = 3;
      ctx.beginPath(); ctx.moveTo(x, y); ctx.lineTo(x + 16, y); ctx.stroke();
      ctx.setLineDash([]);
    }
    ctx.fillStyle = CAR_COLOURS.legend;
    ctx.fillText(label, x + 20, y);
    placed.push({ label, x, y, w });
    x += w + 10;
  }
  ctx.textBaseline = 'alphabetic';
  return placed;
}

/**
 * Draws the car scene: scene = GET /scene (car domain), run = state.car_run (or null);
 * opts.holonomic shows the holonomic path and the plain controller's run; opts.at (an index into
 * run.tracked, or null for the end) places the car along the tracked run.
 */
export function drawCarScene(canvas, scene, run, opts = {}) {
  const ctx = canvas.getContext('2d');
  const d = scene.drawing, cs = scene.car_scene, C = CAR_COLOURS;
  const v = carView(canvas, d.workspace);
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  const [x0, y0, x1, y1] = d.workspace;
  strokeLoop(ctx, v, [[x0, y0], [x1, y0], [x1, y1], [x0, y1]], C.border, 1, C.table);
  // a 1 m grid
  ctx.strokeStyle = C.grid;
  ctx.lineWidth = 0.5;
  for (let x = Math.ceil(x0); x < x1; ++x) { const [a, b] = v.px(x, y0), [c, e] = v.px(x, y1); ctx.beginPath(); ctx.moveTo(a, b); ctx.lineTo(c, e); ctx.stroke(); }
  for (let y = Math.ceil(y0); y < y1; ++y) { const [a, b] = v.px(x0, y), [c, e] = v.px(x1, y); ctx.beginPath(); ctx.moveTo(a, b); ctx.lineTo(c, e); ctx.stroke(); }
  for (const o of d.obstacles) {
    ctx.beginPath();
    for (const loop of [o.outer, ...(o.holes || [])])
      loop.forEach(([x, y], i) => { const [px, py] = v.px(x, y); if (i) ctx.lineTo(px, py); else ctx.moveTo(px, py); });
    ctx.fillStyle = C.obstacle;
    ctx.fill('evenodd');
    ctx.strokeStyle = C.obstacleEdge;
    ctx.lineWidth = 1;
    ctx.stroke();
  }
  const body = d.car.outer;
  const start = asArray(cs.start), goal = asArray(cs.goal);
  // the goal set: the car at the goal (dashed) and the position tolerance round its reference point
  const tol = cs.tolerance ? cs.tolerance.position : 0.3;
  circle(ctx, v, goal[0], goal[1], Math.max(3, tol * v.s), C.tolerance, 'rgba(242,242,242,0.15)', 1.5, [4, 3]);
  drawCarAt(ctx, v, body, goal, C.goal, 2, C.goalFill, [6, 4]);
  drawCarAt(ctx, v, body, start, C.start, 2, C.startFill);

  const legend = [['obstacle', C.obstacle, 'fill'], ['start', C.start], ['goal', C.goal, 'dash'], ['goal set', C.tolerance, 'dash']];
  if (run) {
    if (opts.holonomic && run.holonomic) {
      polyline(ctx, v, run.holonomic.waypoints || [], C.holonomic, 2, [6, 4]);
      polyline(ctx, v, run.holonomic.plain_tracked || [], C.plain, 2);
      legend.push(['holonomic path', C.holonomic, 'dash'], ['plain controller', C.plain]);
    }
    // the backchained path as core/view drew it (the drawing command's car_drawing): stretches split
    // at the reversals, car outlines along it, in the colour of the direction driven
    const cd = scene.car_drawing || { path: [], outlines: [], reversals: [] };
    for (const o of cd.outlines) drawCarAt(ctx, v, body, asArray(o.pose), o.forward ? C.forward : C.backward, 1, null, null, true);
    for (const st of cd.path) polyline(ctx, v, st.points, st.forward ? C.forward : C.backward, 3);
    if (cd.path.some((st) => st.forward)) legend.push(['forwards', C.forward]);
    if (cd.path.some((st) => !st.forward)) legend.push(['backwards', C.backward]);
    if (cd.reversals.length) legend.push(['reversal', C.reversal, 'dot']);
    const replanned = run.replanned || [];
    for (const p of replanned) polyline(ctx, v, p, C.replanned, 1.5);
    if (replanned.length) legend.push(['re-planned path', C.replanned]);
    const tracked = run.tracked || [];
    if (tracked.length > 1) {
      const at = opts.at == null ? tracked.length - 1 : Math.max(0, Math.min(tracked.length - 1, opts.at));
      polyline(ctx, v, tracked.slice(0, at + 1), C.tracked, 2, [4, 3]);
      drawCarAt(ctx, v, body, tracked[at], C.tracked, 2, C.trackedFill);
      legend.push(['tracked run', C.tracked, 'dash']);
    }
    // the reversal points on top of everything
    for (const [x, y] of cd.reversals) circle(ctx, v, x, y, 6, '#000000', C.reversal, 1.5);
  }
  return drawLegend(ctx, canvas, v, legend);
}

const fmt = (x, n = 2) => (typeof x === 'number' && Number.isFinite(x) ? x.toFixed(n) : '—');

/** The figures of a car run as [key, label, value] rows (the figures of `lcnp car`). */
export function carFigures(r, params) {
  const h = r.holonomic || {}, t = r.track || {};
  const rmax = params && params.car_rmax !== undefined ? ` (R_max ${params.car_rmax})` : '';
  return [
    ['success', 'success', r.success ? 'yes' : 'no' + (r.reason ? ' — ' + r.reason : '')],
    ['path_length', 'path length', fmt(r.path_length) + ' m'],
    ['reversals', 'reversals', String(r.reversals) + rmax],
    ['plan_ms', 'plan time (table + backchaining)', fmt(r.plan_ms, 0) + ' ms'],
    ['track_error', 'track error (largest)', fmt(r.track_error, 3) + ' m'],
    ['k', 'k (actions per sequence)', String(r.k)],
    ['delta_t', 'δ (action duration)', fmt(r.delta_t, 3) + ' s'],
    ['table_size', 'table size', `${r.table_size} sequences (of ${r.raw_sequences}), reaching ${r.coverage}/26 cells`],
    ['expanded', 'expansions', String(r.expanded)],
    ['start_gap', 'start gap', fmt(r.start_gap, 3) + ' m'],
    ['track', 'tracked run', `${count(t.steps, 'step')}, ${count(t.reversals, 'reversal')}, ${count(t.replans || 0, 're-plan')}, ${fmt(t.length)} m, final error ${fmt(t.final_position_error, 3)} m / ${degDelta(t.final_theta_error_deg, 1)}${t.collided ? ', collided' : ''}`],
    ['plain', 'plain controller (holonomic path)', h.found ? `${count(h.plain_steps, 'step')}, ${count(h.plain_reversals, 'reversal')}, ${h.plain_success ? 'reached the goal' : 'did not reach the goal'}` : 'no holonomic path'],
  ];
}

/** One status text for the car domain. */
export function carSummary(s) {
  const cs = s.car_scene_name ? `car scene: ${s.car_scene_name}` : 'car scene';
  const lines = [`status: ${s.status}${s.message ? ' — ' + s.message : ''}`, cs];
  const r = s.car_run;
  if (r) lines.push(r.found ? `path: ${fmt(r.path_length)} m, ${count(r.reversals, 'reversal')}; tracked ${r.success ? 'into the goal set' : 'without reaching the goal'}`
                            : 'no path: ' + (r.reason || ''));
  return lines.join('\n');
}
