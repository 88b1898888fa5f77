// The arm panel, from the backend status (GET …/backend, and "backend_status" in every WebSocket
// state): the Puma drawn from arm.frames in a side view (x–z) and a top view (x–y), the push's
// waypoints, the trajectory progress, link and heartbeat, faults, and the E-STOP.
//
// Rig status (docs/rig-protocol.md): {"kind": "rig", "address", "link": "up|down|connecting",
// "heartbeat_age_ms", "estop", "faults": [...], "last_error", "arm": {"joints": [6], "frames":
// [[x, y, z] × 7], "tool": [x, y, z], "waypoints": [[x, y, z] × 4], "trajectory_progress": 0..1,
// "queue", "moving"}, "camera": {"frames", "last_stamp_s", "age_ms", "stale"}, "pushes"}.
// With the simulation it is {"backend": "sim", "live": …}: there is no arm; the panel draws instead
// the arm_preview command's answer for the run's last push, in the same format with "kind":
// "preview", "ok", "reason" and "duration_s" (the arm at the end of the descent, the four waypoints).
import { ms } from './format.js';
export { ms };  // "never" for the rig client's "no heartbeat yet" sentinel (1e9 ms)

export const ARM_COLOURS = { link: '#37474f', joint: '#ffffff', tool: '#e53935', waypoint: '#1e88e5', base: '#795548' };

/** True when the status describes an arm (a rig-like backend). */
export function hasArm(status) {
  return !!(status && status.arm && Array.isArray(status.arm.frames) && status.arm.frames.length >= 2);
}

// The table's workspace corners in the arm's base frame, from status.table {origin, yaw, workspace}.
function tableCorners(status) {
  const t = status.table;
  if (!t || !Array.isArray(t.origin) || !Array.isArray(t.workspace) || t.workspace.length !== 4) return [];
  const [xmin, ymin, xmax, ymax] = t.workspace, c = Math.cos(t.yaw || 0), s = Math.sin(t.yaw || 0);
  return [[xmin, ymin], [xmax, ymin], [xmax, ymax], [xmin, ymax]].map(([x, y]) =>
    [t.origin[0] + c * x - s * y, t.origin[1] + s * x + c * y, t.origin[2]]);
}

// One orthographic view of the points (axes a, b of [x, y, z]) into the box [x0, y0, w, h].
function drawView(ctx, box, status, a, b, title) {
  const [x0, y0, w, h] = box;
  const arm = status.arm;
  const table = tableCorners(status);
  const pts = [...arm.frames, ...(arm.waypoints || []), ...(arm.tool ? [arm.tool] : []), ...table].filter((p) => Array.isArray(p));
  let amin = Math.min(...pts.map((p) => p[a])), amax = Math.max(...pts.map((p) => p[a]));
  let bmin = Math.min(...pts.map((p) => p[b])), bmax = Math.max(...pts.map((p) => p[b]));
  if (a !== 2) { amin = Math.min(amin, 0); amax = Math.max(amax, 0); }  // keep the base in view
  if (b !== 2) { bmin = Math.min(bmin, 0); bmax = Math.max(bmax, 0); }
  const span = Math.max(amax - amin, bmax - bmin, 0.2);
  const m = 18, s = (Math.min(w, h) - 2 * m) / span;
  const ca = (amin + amax) / 2, cb = (bmin + bmax) / 2;
  const px = (p) => [x0 + w / 2 + (p[a] - ca) * s, y0 + h / 2 - (p[b] - cb) * s];

  ctx.fillStyle = '#fafafa';
  ctx.fillRect(x0, y0, w, h);
  ctx.strokeStyle = '#bbb';
  ctx.lineWidth = 1;
  ctx.strokeRect(x0 + 0.5, y0 + 0.5, w - 1, h - 1);
  ctx.fillStyle = '#555';
  ctx.font = '12px system-ui, sans-serif';
  ctx.fillText(title, x0 + 6, y0 + 14);
  if (table.length) {  // the table's workspace: its edge in the side view, its rectangle from above
    ctx.strokeStyle = ARM_COLOURS.base;
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    table.forEach((p, i) => { const [u, v] = px(p); if (i) ctx.lineTo(u, v); else ctx.moveTo(u, v); });
    ctx.closePath();
    ctx.stroke();
  }
  const wp = arm.waypoints || [];
  if (wp.length) {
    ctx.setLineDash([4, 3]);
    ctx.strokeStyle = ARM_COLOURS.waypoint;
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    wp.forEach((p, i) => { const [u, v] = px(p); if (i) ctx.lineTo(u, v); else ctx.moveTo(u, v); });
    ctx.stroke();
    ctx.setLineDash([]);
    wp.forEach((p, i) => {
      const [u, v] = px(p);
      ctx.fillStyle = ARM_COLOURS.waypoint;
      ctx.fillRect(u - 4, v - 4, 8, 8);
      ctx.fillText(String(i + 1), u + 5, v - 5);
    });
  }
  ctx.strokeStyle = ARM_COLOURS.link;
  ctx.lineWidth = 5;
  ctx.lineCap = 'round';
  ctx.beginPath();
  arm.frames.forEach((p, i) => { const [u, v] = px(p); if (i) ctx.lineTo(u, v); else ctx.moveTo(u, v); });
  if (arm.tool) { const [u, v] = px(arm.tool); ctx.lineTo(u, v); }
  ctx.stroke();
  ctx.lineCap = 'butt';
  for (const p of arm.frames) {
    const [u, v] = px(p);
    ctx.beginPath();
    ctx.arc(u, v, 3.5, 0, 2 * Math.PI);
    ctx.fillStyle = ARM_COLOURS.joint;
    ctx.fill();
    ctx.strokeStyle = ARM_COLOURS.link;
    ctx.lineWidth = 1.5;
    ctx.stroke();
  }
  if (arm.tool) {
    const [u, v] = px(arm.tool);
    ctx.beginPath();
    ctx.arc(u, v, 5, 0, 2 * Math.PI);
    ctx.fillStyle = ARM_COLOURS.tool;
    ctx.fill();
  }
}

/** Draws the side and top views, or "simulation: no arm". */
export function drawArm(canvas, status) {
  const ctx = canvas.getContext('2d');
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  if (!hasArm(status)) {
    ctx.fillStyle = '#eceff1';
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    ctx.fillStyle = '#455a64';
    ctx.font = '16px system-ui, sans-serif';
    const sim = !status || status.backend === 'sim' || status.kind === 'sim' || !status.kind;
    const refused = status && status.kind === 'preview';  // a preview without an arm: planPush refused the push
    ctx.fillText(refused ? 'the arm would refuse this push' : sim ? 'simulation: no arm' : 'no arm status yet', 16, canvas.height / 2);
    return;
  }
  const half = canvas.width / 2;
  drawView(ctx, [0, 0, half - 2, canvas.height], status, 0, 2, 'side (x–z)');
  drawView(ctx, [half + 2, 0, half - 2, canvas.height], status, 0, 1, 'top (x–y)');
}


/** One line about an arm_preview answer: the verdict, the motion's duration, or why the arm refuses. */
export function describePreview(p) {
  if (!p || p.kind !== 'preview') return '';
  return p.ok ? `preview (arm_preview): the run's last push on the Puma, ${Number(p.duration_s).toFixed(1)} s of motion; ` +
                'drawn at the end of the descent, waypoints 1–4'
              : `preview (arm_preview): the arm would refuse the run's last push: ${p.reason}`;
}

/** Text lines about the link, heartbeat, faults, camera and trajectory. */
export function describeStatus(status) {
  if (!hasArm(status)) {
    if (!status || status.backend === 'sim') return 'simulation: no arm';
    return `backend ${status.kind || status.backend}: ${status.live ? 'live, no arm status' : 'not connected (starts with the run)'}`;
  }
  const a = status.arm;
  const deg = (r) => ((r * 180) / Math.PI).toFixed(1);
  const lines = [
    `${status.kind} @ ${status.address || '?'}  link ${status.link}  heartbeat ${status.heartbeat_age_ms >= 1e8 ? 'none yet' : ms(status.heartbeat_age_ms) + ' ago'}` +
      (status.estop ? '  E-STOP ACTIVE' : ''),
    `joints [${(a.joints || []).map(deg).join(', ')}]°  ${a.moving ? 'moving' : 'still'}  queue ${a.queue ?? 0}` +
      `  pushes ${status.pushes ?? 0}`,
  ];
  if (status.camera) {
    const c = status.camera;
    lines.push(`camera: ${c.frames} frames, age ${ms(c.age_ms)}${c.stale ? '  STALE' : ''}`);
  }
  const faults = status.faults || [];
  lines.push(faults.length ? 'faults: ' + faults.join('; ') : 'faults: none');
  if (status.last_error) lines.push('last error: ' + status.last_error);
  return lines.join('\n');
}
