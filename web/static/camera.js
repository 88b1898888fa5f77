// The camera panel: the backend's frame (GET …/camera.png) on a canvas with what the recognizer
// found (GET …/camera): each detection's outline, reference point, θ and score (ambiguous ones
// dashed and marked "?"), the calibration points, and, on a click, the table point under it
// (through calibration.image_to_table).
import { deg } from './format.js';
import { call, fetchBlob } from './api.js';

export const CAMERA_COLOURS = {
  outline: '#00c853',      // a confident detection
  ambiguous: '#ffab00',    // a detection the recognizer could not tell from a symmetric twin
  calibration: '#2962ff',  // calibration points (image side)
  click: '#d500f9',
};

/** Table point [x, y] (metres) under image pixel (u, v), by the 3×3 homography image_to_table. */
export function imageToTable(calibration, u, v) {
  const m = calibration && calibration.image_to_table;
  if (!m) return null;
  const x = m[0][0] * u + m[0][1] * v + m[0][2];
  const y = m[1][0] * u + m[1][1] * v + m[1][2];
  const w = m[2][0] * u + m[2][1] * v + m[2][2];
  return Math.abs(w) < 1e-12 ? null : [x / w, y / w];
}

function cross(ctx, x, y, r, colour, width = 2) {
  ctx.strokeStyle = colour;
  ctx.lineWidth = width;
  ctx.beginPath();
  ctx.moveTo(x - r, y); ctx.lineTo(x + r, y); ctx.moveTo(x, y - r); ctx.lineTo(x, y + r);
  ctx.stroke();
}

/** Draws the frame and the overlays; `click` = {u, v, table} or null. */
export function drawCamera(canvas, view, image, click) {
  const ctx = canvas.getContext('2d');
  if (image) {
    if (canvas.width !== image.width || canvas.height !== image.height) {
      canvas.width = image.width;
      canvas.height = image.height;
    }
    ctx.drawImage(image, 0, 0);
  } else {
    ctx.fillStyle = '#333';
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    ctx.fillStyle = '#eee';
    ctx.font = '14px system-ui, sans-serif';
    ctx.fillText(view && view.message ? view.message : 'no frame', 12, 24);
    return;
  }
  const scale = Math.max(1, canvas.width / 480);  // line widths readable on big frames
  for (const p of (view.calibration && view.calibration.points) || []) {
    cross(ctx, p.image[0], p.image[1], 6 * scale, CAMERA_COLOURS.calibration, 1.5 * scale);
  }
  ctx.font = `${Math.round(12 * scale)}px system-ui, sans-serif`;
  for (const d of view.detections || []) {
    const colour = d.ambiguous ? CAMERA_COLOURS.ambiguous : CAMERA_COLOURS.outline;
    const outline = d.outline_px || [];
    if (outline.length > 1) {
      ctx.setLineDash(d.ambiguous ? [6 * scale, 4 * scale] : []);
      ctx.strokeStyle = colour;
      ctx.lineWidth = 2 * scale;
      ctx.beginPath();
      outline.forEach(([u, v], i) => (i ? ctx.lineTo(u, v) : ctx.moveTo(u, v)));
      ctx.closePath();
      ctx.stroke();
      ctx.setLineDash([]);
    }
    cross(ctx, d.x_px, d.y_px, 7 * scale, colour, 2 * scale);
    // the reference direction θ (image frame)
    const t = (d.theta_deg * Math.PI) / 180;
    ctx.beginPath();
    ctx.moveTo(d.x_px, d.y_px);
    ctx.lineTo(d.x_px + 18 * scale * Math.cos(t), d.y_px + 18 * scale * Math.sin(t));
    ctx.stroke();
    const label = `${d.model} θ=${deg(d.theta_deg)} s=${d.score.toFixed(2)}${d.ambiguous ? ' ?' : ''}`;
    ctx.fillStyle = '#000';
    ctx.fillText(label, d.x_px + 9 * scale + 1, d.y_px - 9 * scale + 1);
    ctx.fillStyle = colour;
    ctx.fillText(label, d.x_px + 9 * scale, d.y_px - 9 * scale);
  }
  if (click) cross(ctx, click.u, click.v, 8 * scale, CAMERA_COLOURS.click, 2 * scale);
}

/** The panel's controller: refresh() fetches and draws; clicks report the table point. */
export function cameraPanel(el, getSession) {
  const canvas = el.querySelector('canvas');
  let view = null, image = null, click = null, busy = false;

  function describe() {
    if (!view) return '';
    const lines = [`source: ${view.source}  ${view.width}×${view.height}  detect ${view.detect_ms.toFixed(1)} ms` +
                   (view.calibration && view.calibration.mirrored ? '  (mirrored)' : '')];
    for (const d of view.detections) {
      lines.push(`${d.model}: (${d.x_px.toFixed(1)}, ${d.y_px.toFixed(1)}) px  θ ${deg(d.theta_deg)}  score ${d.score.toFixed(2)}` +
                 (d.ambiguous ? `  AMBIGUOUS (symmetry ${d.symmetry_order})` : '') +
                 (d.x_m !== undefined ? `  → table (${d.x_m.toFixed(4)}, ${d.y_m.toFixed(4)}) m` : ''));
    }
    if (!view.detections.length) lines.push('no detections' + (view.message ? ': ' + view.message : ''));
    return lines.join('\n');
  }

  async function refresh() {
    const id = getSession();
    if (!id || busy) return;
    busy = true;
    try {
      const [v, blob] = await Promise.all([
        call('GET', `/api/sessions/${id}/camera`),
        fetchBlob(`/api/sessions/${id}/camera.png`).catch(() => null),
      ]);
      view = v;
      image = blob ? await createImageBitmap(blob) : null;
      drawCamera(canvas, view, image, click);
      el.querySelector('.camera-info').textContent = describe();
      el.dataset.frames = String(Number(el.dataset.frames || 0) + 1);
    } catch (e) {
      el.querySelector('.camera-info').textContent = 'camera: ' + e.message;
    } finally {
      busy = false;
    }
  }

  canvas.addEventListener('click', (ev) => {
    if (!view || !image) return;
    const r = canvas.getBoundingClientRect();
    const u = ((ev.clientX - r.left) * canvas.width) / r.width, v = ((ev.clientY - r.top) * canvas.height) / r.height;
    const t = imageToTable(view.calibration, u, v);
    click = { u, v, table: t };
    el.querySelector('.camera-click').textContent = t
      ? `pixel (${u.toFixed(1)}, ${v.toFixed(1)}) → table x=${t[0].toFixed(4)} m, y=${t[1].toFixed(4)} m`
      : `pixel (${u.toFixed(1)}, ${v.toFixed(1)}): no calibration`;
    drawCamera(canvas, view, image, click);
  });

  return { refresh, get view() { return view; } };
}
