// The browser client: one session at a time (?session=ID, else the server's first, else a new one
// from the chosen scene), its state streamed over the WebSocket (polled when that fails).
import { call, openStream, withToken } from './api.js';
import { drawTable, makeView, pickObstacle } from './draw.js';

const $ = (id) => document.getElementById(id);
const canvas = $('table');
let sessionId = null, scene = null, state = null, context = null, ws = null, pollTimer = null;
let sceneKey = '', contextKey = '', sliceKey = '';
let drag = null;  // {id, from: [x, y], dx, dy} while an obstacle is dragged

function showError(e) {
  $('status').textContent = 'error: ' + e.message;
  $('status').classList.add('error');
}

function redraw() {
  if (scene) drawTable(canvas, scene, state, context, drag);
}

async function refreshScene() {
  scene = await call('GET', `/api/sessions/${sessionId}/scene`);
  redraw();
}

function summary(s) {
  const lines = [`status: ${s.status}${s.message ? ' — ' + s.message : ''}`, `task: ${s.task_id}  backend: ${s.backend}`];
  if (s.cspace) lines.push(`C-space: ${s.cspace.grid.join('×')} cells, ${s.cspace.occupied} occupied`);
  if (s.path) lines.push(`path: ${s.path.found ? s.path.cells + ' cells, ' + s.path.segments.length + ' segments' : 'none: ' + s.path.reason}`);
  const r = s.run;
  if (r) {
    const bits = Object.entries(r.context_bits).map(([k, b]) => (b ? k : '')).filter(Boolean).join(' ') || 'free';
    lines.push(`segment ${r.segment}  cell [${r.cell.join(', ')}]  context ${r.context} (${bits})  controller ${r.controller}`);
    const p = r.true || r.sensed;
    lines.push(`pose x=${p.x.toFixed(4)} y=${p.y.toFixed(4)} θ=${p.theta_deg.toFixed(1)}°  outcome: ${r.outcome}`);
    lines.push(`pushes: ${r.metrics.steps ?? ''}  replans: ${r.metrics.replans ?? ''}`);
  }
  return lines.join('\n');
}

async function onState(s) {
  state = s;
  $('status').textContent = summary(s);
  $('status').classList.toggle('error', s.status === 'error');
  $('state').textContent = JSON.stringify({ ...s, run: s.run ? { ...s.run, trail: `(${s.run.trail.length} poses)`, sensed_trail: undefined } : null, params: undefined }, null, 1);
  try {
    const sk = [!!s.run, s.path ? s.path.ms : null, s.task_id, s.status === 'idle' ? s.version : ''].join('|');
    if (sk !== sceneKey) { sceneKey = sk; await refreshScene(); }
    const ck = s.run ? s.run.cell.join(',') : '';
    if (ck !== contextKey) {
      contextKey = ck;
      context = s.run && s.cspace ? await call('GET', `/api/sessions/${sessionId}/context`) : null;
    }
    const lk = s.cspace ? s.cspace.ms + ':' + $('theta').value : '';
    if (lk !== sliceKey) { sliceKey = lk; updateSlice(); }
  } catch (e) { /* transient (busy, deleted): the next state retries */ }
  redraw();
}

function updateSlice() {
  const theta = $('theta').value;
  $('theta-val').textContent = theta + '°';
  if (!state || !state.cspace) { $('slice').removeAttribute('src'); return; }
  $('slice').src = withToken(`/api/sessions/${sessionId}/slice?theta_deg=${theta}&format=png&v=${encodeURIComponent(state.cspace.ms)}`);
}

async function poll() {
  try { await onState(await call('GET', `/api/sessions/${sessionId}/state`)); } catch (e) { showError(e); }
}

function follow(id) {
  sessionId = id;
  sceneKey = contextKey = sliceKey = '';
  $('session').textContent = 'session ' + id;
  const u = new URL(location.href);
  u.searchParams.set('session', id);
  history.replaceState(null, '', u);
  if (ws) { ws.onclose = null; ws.close(); }
  clearInterval(pollTimer);
  ws = openStream(id, onState, (m) => { if (m.type === 'error') showError(new Error(m.error)); },
                  () => { pollTimer = setInterval(poll, 250); });
  poll();
}

async function newSession() {
  const r = await call('POST', '/api/sessions', { scene_id: $('scene').value });
  follow(r.id);
}

function action(path, bodyFn) {
  return async () => {
    if (!sessionId) return;
    try {
      await call('POST', `/api/sessions/${sessionId}/${path}`, bodyFn ? bodyFn() : {});
      if (!ws || ws.readyState !== WebSocket.OPEN) poll();
    } catch (e) { showError(e); }
  };
}

// Scene editing: drag an obstacle; on release the server moves it (move_obstacle), which drops the
// C-space and the path, as in the studio.
function tablePoint(ev) {
  const r = canvas.getBoundingClientRect();
  const v = makeView(canvas, scene.drawing.workspace);
  return v.toTable((ev.clientX - r.left) * canvas.width / r.width, (ev.clientY - r.top) * canvas.height / r.height);
}

function setupDragging() {
  canvas.addEventListener('pointerdown', (ev) => {
    if (!scene || !sessionId) return;
    const p = tablePoint(ev);
    const id = pickObstacle(scene, p);
    if (!id) return;
    drag = { id, from: p, dx: 0, dy: 0 };
    canvas.setPointerCapture(ev.pointerId);
  });
  canvas.addEventListener('pointermove', (ev) => {
    if (!drag) return;
    const p = tablePoint(ev);
    drag.dx = p[0] - drag.from[0];
    drag.dy = p[1] - drag.from[1];
    redraw();
  });
  canvas.addEventListener('pointerup', async () => {
    if (!drag) return;
    const d = drag;
    drag = null;
    if (Math.hypot(d.dx, d.dy) < 1e-4) { redraw(); return; }
    try {
      await call('POST', `/api/sessions/${sessionId}/command`, { cmd: 'move_obstacle', id: d.id, dx: d.dx, dy: d.dy });
      sceneKey = '';
      await poll();
    } catch (e) { showError(e); redraw(); }
  });
}

async function start() {
  setupDragging();
  $('plan').onclick = action('plan');
  $('step').onclick = action('step', () => ({ n: Math.max(1, parseInt($('n').value, 10) || 1) }));
  $('run').onclick = action('run');
  $('pause').onclick = action('pause');
  $('reset').onclick = action('reset');
  $('new').onclick = () => newSession().catch(showError);
  $('theta').oninput = updateSlice;
  try {
    const names = (await call('GET', '/api/scenes')).scenes;
    for (const n of names) $('scene').add(new Option(n, n, false, n === 'peg-in-hole'));
    const wanted = new URLSearchParams(location.search).get('session');
    const live = (await call('GET', '/api/sessions')).sessions;
    if (wanted && live.some((s) => s.id === wanted)) follow(wanted);
    else if (live.length) follow(live[0].id);
    else await newSession();
  } catch (e) { showError(e); }
}

start();
