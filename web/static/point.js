// The point robot of chapter 1 (thesis §1.2, Fig. 1-17, §1.2.3) in the browser: the lattice scene
// (the floor with its hole, Fig. 1-4b's step), the start's uncertainty disc, the nominal path (to the
// hole's top, then down), and after a run the traces of LCNP, the plain map and the behaviours, with
// the context LCNP read at the scrubbed step (the robot's point and the neighbours the context marks
// as walls, Fig. 1-13). Data: GET /scene in the point domain ({domain: "point", point_drawing}: built
// by core/view/point_drawing.h). Lattice units, y up.

export const POINT_COLOURS = {
  background: '#f5f2e8', lattice: '#00000018', obstacle: '#4d6185', obstacleEdge: '#333338', start: '#33a64d',
  startFill: '#33a64d40', goal: '#8c4dcc', nominal: '#d91a73', current: '#ffd900', wall: '#e63326', legend: '#222222',
};

const opaque = (hex) => hex.slice(0, 7);

/** Takes the shared roles from palette.json (core/view's palette) where they exist. */
export function usePalette(p) {
  if (!p || !p.roles) return;
  const r = p.roles;
  Object.assign(POINT_COLOURS, {
    background: opaque(r.table), obstacle: opaque(r.obstacle), obstacleEdge: opaque(r.workspace),
    start: opaque(r['start-ghost']), startFill: r['start-ghost'], goal: opaque(r['goal-ghost']), nominal: opaque(r.path),
    current: opaque(r['current-cell']), wall: opaque(r['neighbour-occupied']),
  });
}

const LEGEND_H = 62;  // px strip under the scene for the legend (three rows)

/** Canvas height fitting the drawing's view at the canvas' width (plus the legend strip). */
export function pointCanvasHeight(width, view) {
  const [x0, y0, x1, y1] = view;
  const m = 12;
  return Math.max(240, Math.min(900, Math.round((width - 2 * m) * (y1 - y0) / (x1 - x0)) + 2 * m + LEGEND_H));
}

/** Lattice units → canvas pixels (y up). */
export function pointView(canvas, view) {
  const [x0, y0, x1, y1] = view;
  const m = 12;
  const hAvail = canvas.height - 2 * m - LEGEND_H;
  const s = Math.min((canvas.width - 2 * m) / (x1 - x0), hAvail / (y1 - y0));
  return { s, px: (x, y) => [m + (x - x0) * s, m + (y1 - y) * s], legendY: canvas.height - LEGEND_H + 4 };
}

const BITS = [[1, '+x'], [2, '−x'], [4, '+y'], [8, '−y']];
/** A context's name: its wall bits (Fig. 1-13), "free" for none, "—" when none was read. */
export function contextName(c) {
  if (c == null || c < 0) return '—';
  const b = BITS.filter(([bit]) => c & bit).map(([, n]) => n);
  return b.length ? b.join(' ') : 'free';
}

function polyline(ctx, v, pts) {
  ctx.beginPath();
  pts.forEach(([x, y], i) => { const [px, py] = v.px(x, y); if (i) ctx.lineTo(px, py); else ctx.moveTo(px, py); });
}

/** The step shown for trace t at scrub position `at` (null: its end). */
export function stepOf(t, at) {
  const last = t.points.length - 1;
  return at == null ? last : Math.max(0, Math.min(last, at));
}

/**
 * Draws the point drawing; `at` is the scrubbed action index (null = the end of each run).
 * Returns the legend entries drawn ({label, colour}).
 */
export function drawPointScene(canvas, d, at) {
  const ctx = canvas.getContext('2d');
  const C = POINT_COLOURS;
  const v = pointView(canvas, d.view);
  ctx.fillStyle = C.background;
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  // the lattice points
  ctx.fillStyle = C.lattice;
  for (let x = Math.ceil(d.view[0]); x <= d.view[2]; ++x)
    for (let y = Math.ceil(d.view[1]); y <= d.view[3]; ++y) { const [px, py] = v.px(x, y); ctx.fillRect(px - 1, py - 1, 2, 2); }
  // the obstacle: floor, hole, step
  polyline(ctx, v, d.outline);
  ctx.closePath();
  ctx.fillStyle = C.obstacle;
  ctx.fill();
  ctx.strokeStyle = C.obstacleEdge;
  ctx.lineWidth = 1;
  ctx.stroke();
  // the start's uncertainty and the goal
  const [sx, sy] = v.px(d.start[0], d.start[1]);
  ctx.beginPath();
  ctx.arc(sx, sy, d.start_radius * v.s, 0, 2 * Math.PI);
  ctx.fillStyle = C.startFill;
  ctx.fill();
  ctx.strokeStyle = C.start;
  ctx.lineWidth = 2;
  ctx.stroke();
  const [gx, gy] = v.px(d.goal[0], d.goal[1]);
  ctx.fillStyle = C.goal;
  ctx.fillRect(gx - v.s * 0.4, gy - v.s * 0.4, v.s * 0.8, v.s * 0.8);
  // the nominal path
  ctx.setLineDash([8, 5]);
  polyline(ctx, v, d.nominal);
  ctx.strokeStyle = C.nominal;
  ctx.lineWidth = 2;
  ctx.stroke();
  ctx.setLineDash([]);
  for (const [x, y] of d.nominal) {
    const [px, py] = v.px(x, y);
    ctx.beginPath();
    ctx.arc(px, py, 4, 0, 2 * Math.PI);
    ctx.fillStyle = C.nominal;
    ctx.fill();
  }
  // the traces up to the scrubbed step, each ending in a dot (a cross when the run failed)
  const legend = [{ label: 'nominal path', colour: C.nominal }];
  const offset = (i) => (i - (d.traces.length - 1) / 2) * 0.12;  // keep overlapping traces apart
  d.traces.forEach((t, i) => {
    const n = stepOf(t, at);
    const pts = t.points.slice(0, n + 1).map(([x, y]) => [x + offset(i), y + offset(i)]);
    polyline(ctx, v, pts);
    ctx.strokeStyle = t.colour;
    ctx.lineWidth = 2.5;
    ctx.stroke();
    const [px, py] = v.px(pts[pts.length - 1][0], pts[pts.length - 1][1]);
    ctx.fillStyle = t.colour;
    ctx.beginPath();
    ctx.arc(px, py, 5, 0, 2 * Math.PI);
    ctx.fill();
    if (!t.success && n === t.points.length - 1) {
      ctx.strokeStyle = t.colour;
      ctx.beginPath();
      ctx.moveTo(px - 7, py - 7); ctx.lineTo(px + 7, py + 7); ctx.moveTo(px + 7, py - 7); ctx.lineTo(px - 7, py + 7);
      ctx.stroke();
    }
    legend.push({ label: `${t.label}: ${t.success ? 'in the hole' : 'failed'} (${t.steps} actions)`, colour: t.colour });
  });
  // the current context of LCNP's run: its point and the neighbours the context marks as walls
  const lc = d.traces.find((t) => t.method === 'lcnp');
  let current = null;
  if (lc) {
    const n = stepOf(lc, at);
    const c = n < lc.contexts.length ? lc.contexts[n] : null;
    const [x, y] = lc.points[n];
    current = { point: [x, y], context: c };
    const box = (bx, by, colour) => {
      const [px, py] = v.px(bx - 0.5, by + 0.5);
      ctx.strokeStyle = colour;
      ctx.lineWidth = 3;
      ctx.strokeRect(px, py, v.s, v.s);
    };
    box(x, y, C.current);
    for (const bit of [1, 2, 4, 8])
      if (c != null && c >= 0 && (c & bit)) { const [ox, oy] = d.context_walls[String(bit)][0]; box(x + ox, y + oy, C.wall); }
    legend.push({ label: `LCNP's context at step ${n}: ${contextName(c)}`, colour: C.current });
  }
  // the legend strip, two rows
  ctx.font = '12px sans-serif';
  let lx = 12, ly = v.legendY + 12;
  for (const e of legend) {
    const w = ctx.measureText(e.label).width + 30;
    if (lx + w > canvas.width - 8) { lx = 12; ly += 18; }
    ctx.fillStyle = e.colour;
    ctx.fillRect(lx, ly - 9, 14, 10);
    ctx.fillStyle = C.legend;
    ctx.fillText(e.label, lx + 18, ly);
    lx += w;
  }
  return { legend, current };
}

/** The status line of the point domain. */
export function pointSummary(s, name) {
  const runs = (s.point && s.point.runs) || [];
  if (!runs.length) return s.status === 'running' ? 'running the point robot…' : `point robot (${name}): press Run`;
  return `point robot (${name}): ` + runs.map((r) => `${r.method} ${r.success ? 'in the hole' : 'failed'} after ${r.steps}`).join(', ');
}
