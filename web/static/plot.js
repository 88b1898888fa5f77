// Line plots on a canvas with axes, ticks, tick labels, axis titles with units and a legend: the
// run's figures (distance to the goal per push, true and sensed). Returns the layout (the plot
// rectangle in canvas pixels) so tests can look at known regions.

/** Round tick values covering [lo, hi] (about `n` of them). */
export function ticks(lo, hi, n = 5) {
  if (!(hi > lo)) hi = lo + 1;
  const raw = (hi - lo) / n, mag = Math.pow(10, Math.floor(Math.log10(raw)));
  const step = [1, 2, 5, 10].map((f) => f * mag).find((s) => s >= raw) || 10 * mag;
  const out = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  return out;
}

const label = (v) => String(Number(v.toPrecision(6)));

/**
 * Draws `series` ([{label, colour, points: [[x, y], ...], dash?}]) with axis titles `xlabel`,
 * `ylabel` (units included). An empty plot says `empty`.
 */
export function drawPlot(canvas, { series, xlabel, ylabel, empty = 'no run yet' }) {
  const ctx = canvas.getContext('2d');
  const W = canvas.width, H = canvas.height;
  ctx.clearRect(0, 0, W, H);
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, W, H);
  const L = 52, R = 10, T = 26, B = 40;  // margins: y tick labels, legend strip, x tick labels + title
  const plot = [L, T, W - R, H - B];
  const pts = series.flatMap((s) => s.points);
  ctx.font = '12px system-ui, sans-serif';
  ctx.fillStyle = '#222';
  ctx.strokeStyle = '#222';
  ctx.lineWidth = 1;
  ctx.strokeRect(L, T, W - R - L, H - B - T);
  // axis titles
  ctx.textAlign = 'center';
  ctx.fillText(xlabel, (L + W - R) / 2, H - 6);
  ctx.save();
  ctx.translate(12, (T + H - B) / 2);
  ctx.rotate(-Math.PI / 2);
  ctx.fillText(ylabel, 0, 0);
  ctx.restore();
  if (!pts.length) {
    ctx.fillStyle = '#777';
    ctx.fillText(empty, (L + W - R) / 2, (T + H - B) / 2);
    ctx.textAlign = 'start';
    return { plot, empty: true };
  }
  let xl = Math.min(...pts.map((p) => p[0])), xh = Math.max(...pts.map((p) => p[0]));
  let yl = Math.min(0, ...pts.map((p) => p[1])), yh = Math.max(...pts.map((p) => p[1]));
  if (xh <= xl) xh = xl + 1;
  if (yh <= yl) yh = yl + 1;
  const xt = ticks(xl, xh, 6), yt = ticks(yl, yh, 4);
  xl = Math.min(xl, xt[0]); xh = Math.max(xh, xt[xt.length - 1]);
  yl = Math.min(yl, yt[0]); yh = Math.max(yh, yt[yt.length - 1]);
  const px = (x) => L + (x - xl) / (xh - xl) * (W - R - L);
  const py = (y) => H - B - (y - yl) / (yh - yl) * (H - B - T);
  ctx.fillStyle = '#222';
  for (const t of xt) {
    ctx.beginPath(); ctx.moveTo(px(t), H - B); ctx.lineTo(px(t), H - B + 4); ctx.stroke();
    ctx.fillText(label(t), px(t), H - B + 16);
  }
  ctx.textAlign = 'right';
  for (const t of yt) {
    ctx.strokeStyle = '#0002';
    ctx.beginPath(); ctx.moveTo(L, py(t)); ctx.lineTo(W - R, py(t)); ctx.stroke();
    ctx.strokeStyle = '#222';
    ctx.beginPath(); ctx.moveTo(L - 4, py(t)); ctx.lineTo(L, py(t)); ctx.stroke();
    ctx.fillText(label(t), L - 6, py(t) + 4);
  }
  ctx.textAlign = 'start';
  for (const s of series) {
    ctx.strokeStyle = s.colour;
    ctx.lineWidth = 2;
    ctx.setLineDash(s.dash ? [5, 3] : []);
    ctx.beginPath();
    s.points.forEach(([x, y], i) => (i ? ctx.lineTo(px(x), py(y)) : ctx.moveTo(px(x), py(y))));
    ctx.stroke();
    ctx.setLineDash([]);
  }
  // the legend strip above the plot
  let x = L;
  for (const s of series) {
    ctx.strokeStyle = s.colour;
    ctx.lineWidth = 3;
    ctx.setLineDash(s.dash ? [5, 3] : []);
    ctx.beginPath(); ctx.moveTo(x, 13); ctx.lineTo(x + 18, 13); ctx.stroke();
    ctx.setLineDash([]);
    ctx.fillStyle = '#222';
    ctx.fillText(s.label, x + 22, 17);
    x += 30 + ctx.measureText(s.label).width;
  }
  return { plot, empty: false, xticks: xt, yticks: yt };
}

/** The pushing run's figures from the state: the distance to the goal (cm) per push, true and sensed. */
export function runSeries(state, palette, css) {
  const run = state && state.run, goal = state && state.task && state.task.goal;
  if (!run || !goal) return [];
  const dist = (p) => Math.hypot(p[0] - goal.x, p[1] - goal.y) * 100;
  const out = [
    { label: 'true pose', colour: css(palette['true-pose']), points: (run.trail || []).map((p, i) => [i, dist(p)]) },
    { label: 'sensed pose', colour: css(palette['sensed-pose']), dash: true, points: (run.sensed_trail || []).map((p, i) => [i, dist(p)]) },
  ];
  return out.filter((s) => s.points.length);
}
