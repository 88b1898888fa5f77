// The browser client: one session at a time (?session=ID, else the server's first, else a new one
// from the chosen scene), its state streamed over the WebSocket (polled when that fails). Panels:
// the table (editing by dragging, replay with a scrubber), the C-space slice, the camera, the arm.
import { call, openStream, withToken } from './api.js';
import { drawArm, describeStatus, hasArm, ms } from './arm.js';
import { cameraPanel } from './camera.js';
import { drawTable, makeView, pickEditable } from './draw.js';
import { describeRecord, parseRunLog, recordedContext, replayState } from './replay.js';

const $ = (id) => document.getElementById(id);
const canvas = $('table');
let sessionId = null, scene = null, state = null, context = null, ws = null, pollTimer = null;
let sceneKey = '', contextKey = '', sliceKey = '';
let drag = null;    // {kind: 'obstacle'|'start'|'goal', id, pose, from: [x, y], dx, dy} while dragging
let replay = null;  // {records, index, source, context} while a recorded run is shown
let playTimer = null, cameraKey = '', lastCameraAt = 0;
const cellGeometry = new Map();  // "i,j,k" → GET …/context?cell= (for replayed cells)

function showError(e) {
  $('status').textContent = 'error: ' + e.message;
  $('status').classList.add('error');
}

function redraw() {
  if (!scene) return;
  if (replay) {
    const view = replayState(state, replay.records, replay.index);
    drawTable(canvas, scene, view, replay.context, null,
              { index: replay.index, count: replay.records.length, source: replay.source });
  } else {
    drawTable(canvas, scene, state, context, drag, null);
  }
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

// ---- backend and arm -------------------------------------------------------------------------

function showBackend(s) {
  const bs = s.backend_status || {};
  const badge = $('backend-active');
  let text = 'backend: ' + s.backend;
  if (bs.address) text += ' @ ' + bs.address;
  if (bs.link) text += ' — link ' + bs.link;
  if (bs.estop) text += ' — E-STOP';
  badge.textContent = text;
  badge.className = 'badge' + (bs.link ? ' ' + bs.link : '');
  if (document.activeElement !== $('backend-name') && $('backend-name').value !== s.backend &&
      [...$('backend-name').options].some((o) => o.value === s.backend))
    $('backend-name').value = s.backend;
  // the arm panel
  drawArm($('arm'), bs);
  $('arm-info').textContent = describeStatus(bs);
  const link = $('arm-link');
  link.textContent = hasArm(bs) ? `link: ${bs.link}  ♥ ${ms(bs.heartbeat_age_ms)}` : 'link: —';
  link.className = 'badge' + (bs.link ? ' ' + bs.link : '');
  $('arm-progress').value = hasArm(bs) ? Number(bs.arm.trajectory_progress || 0) : 0;
}

async function chooseBackend() {
  if (!sessionId) return;
  const name = $('backend-name').value;
  const address = $('backend-address').value.trim();
  const body = { name, options: address ? { address } : {} };
  try {
    await call('POST', `/api/sessions/${sessionId}/backend`, body);
    await poll();
  } catch (e) { showError(e); }
}

async function emergencyStop() {
  if (!sessionId) return;
  try {
    const r = await call('POST', `/api/sessions/${sessionId}/estop`, {});
    $('arm-info').textContent = `E-STOP sent${r.live ? '' : ' (no live run)'}\n` + describeStatus(r.status);
    $('estop').dataset.sent = String(Number($('estop').dataset.sent || 0) + 1);
  } catch (e) { showError(e); }
}

// ---- state -------------------------------------------------------------------------------------

async function onState(s) {
  state = s;
  $('status').textContent = summary(s);
  $('status').classList.toggle('error', s.status === 'error');
  $('state').textContent = JSON.stringify({ ...s, run: s.run ? { ...s.run, trail: `(${s.run.trail.length} poses)`, sensed_trail: undefined } : null, params: undefined }, null, 1);
  showBackend(s);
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
  followCamera(s);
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
  sceneKey = contextKey = sliceKey = cameraKey = '';
  cellGeometry.clear();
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

// ---- scene editing by dragging ----------------------------------------------------------------
// An obstacle moves by move_obstacle, the start and goal ghosts by set_start / set_goal (keeping
// their angle); each drops the C-space or the path on the server, as in the studio.

function tablePoint(ev) {
  const r = canvas.getBoundingClientRect();
  const v = makeView(canvas, scene.drawing.workspace);
  return v.toTable((ev.clientX - r.left) * canvas.width / r.width, (ev.clientY - r.top) * canvas.height / r.height);
}

function editCommand(d) {
  if (d.kind === 'obstacle') return { cmd: 'move_obstacle', id: d.id, dx: d.dx, dy: d.dy };
  const p = d.pose || { x: 0, y: 0, theta_deg: 0 };
  return { cmd: d.kind === 'start' ? 'set_start' : 'set_goal', x: p.x + d.dx, y: p.y + d.dy, theta_deg: p.theta_deg };
}

function setupDragging() {
  canvas.addEventListener('pointerdown', (ev) => {
    if (!scene || !sessionId || replay) return;
    const p = tablePoint(ev);
    const hit = pickEditable(scene, state, p);
    if (!hit) return;
    drag = { ...hit, from: p, dx: 0, dy: 0 };
    canvas.setPointerCapture(ev.pointerId);
  });
  canvas.addEventListener('pointermove', (ev) => {
    if (!drag) return;
    const p = tablePoint(ev);
    drag.dx = p[0] - drag.from[0];
    drag.dy = p[1] - drag.from[1];
    redraw();
  });
  const release = async () => {
    if (!drag) return;
    const d = drag;
    drag = null;
    if (Math.hypot(d.dx, d.dy) < 1e-4) { redraw(); return; }
    try {
      await call('POST', `/api/sessions/${sessionId}/command`, editCommand(d));
      sceneKey = '';
      await poll();
    } catch (e) { showError(e); redraw(); }
  };
  canvas.addEventListener('pointerup', release);
  canvas.addEventListener('pointercancel', () => { drag = null; redraw(); });
}

// ---- replay ------------------------------------------------------------------------------------

async function showRecord(i) {
  if (!replay) return;
  replay.index = Math.max(0, Math.min(replay.records.length - 1, i));
  $('scrub').value = String(replay.index);
  const r = replay.records[replay.index];
  $('replay-info').textContent = `REPLAY (${replay.source})\n` + describeRecord(replay.records, replay.index);
  const key = r.cell.join(',');
  let geom = cellGeometry.get(key);
  if (geom === undefined && sessionId) {
    try { geom = await call('GET', `/api/sessions/${sessionId}/context?cell=${key}`); }
    catch (e) { geom = null; }  // no C-space here, or a cell of another grid: no highlight
    cellGeometry.set(key, geom);
  }
  if (!replay || replay.records[replay.index] !== r) return;  // scrubbed on meanwhile
  replay.context = recordedContext(geom, r);
  redraw();
}

function startReplay(records, source) {
  stopPlaying();
  replay = { records, index: 0, source, context: null };
  drag = null;
  $('scrub').max = String(records.length - 1);
  $('scrub').disabled = false;
  $('live').disabled = false;
  $('replay-play').disabled = false;
  $('replay-mark').hidden = false;
  $('replay-info').hidden = false;
  document.body.classList.add('replaying');
  return showRecord(0);
}

function backToLive() {
  stopPlaying();
  replay = null;
  $('scrub').disabled = true;
  $('live').disabled = true;
  $('replay-play').disabled = true;
  $('replay-mark').hidden = true;
  $('replay-info').hidden = true;
  document.body.classList.remove('replaying');
  redraw();
}

function stopPlaying() {
  clearInterval(playTimer);
  playTimer = null;
  $('replay-play').textContent = '▶';
}

function togglePlay() {
  if (!replay) return;
  if (playTimer) { stopPlaying(); return; }
  $('replay-play').textContent = '⏸';
  playTimer = setInterval(() => {
    if (!replay || replay.index + 1 >= replay.records.length) { stopPlaying(); return; }
    showRecord(replay.index + 1);
  }, 100);
}

async function replayText(text, source) {
  try { await startReplay(parseRunLog(text), source); } catch (e) { showError(new Error(source + ': ' + e.message)); }
}

async function replayServerLog() {
  if (!sessionId) return;
  try {
    const r = await fetch(withToken(`/api/sessions/${sessionId}/log`), { cache: 'no-store' });
    if (!r.ok) throw new Error('log: HTTP ' + r.status);
    await replayText(await r.text(), 'server log');
  } catch (e) { showError(e); }
}

function setupReplay() {
  $('replay-server').onclick = replayServerLog;
  $('replay-file').onchange = async (ev) => {
    const f = ev.target.files[0];
    if (f) await replayText(await f.text(), f.name);
    ev.target.value = '';
  };
  $('scrub').oninput = () => { stopPlaying(); showRecord(parseInt($('scrub').value, 10)); };
  $('replay-play').onclick = togglePlay;
  $('live').onclick = backToLive;
  // a .jsonl dropped on the table view
  canvas.addEventListener('dragover', (ev) => { ev.preventDefault(); canvas.classList.add('dropping'); });
  canvas.addEventListener('dragleave', () => canvas.classList.remove('dropping'));
  canvas.addEventListener('drop', async (ev) => {
    ev.preventDefault();
    canvas.classList.remove('dropping');
    const f = ev.dataTransfer && ev.dataTransfer.files[0];
    if (f) await replayText(await f.text(), f.name);
  });
}

// ---- camera ------------------------------------------------------------------------------------

let camera = null;

function followCamera(s) {
  if (!camera || !$('camera-panel').open || !$('camera-auto').checked) return;
  const key = [s.version, s.backend].join('|');
  const now = performance.now();
  if (key === cameraKey || now - lastCameraAt < 500) return;  // at most 2 Hz: detection costs
  cameraKey = key;
  lastCameraAt = now;
  camera.refresh();
}

// ---- start -------------------------------------------------------------------------------------

async function start() {
  setupDragging();
  setupReplay();
  camera = cameraPanel($('camera-panel'), () => sessionId);
  $('camera-refresh').onclick = () => camera.refresh();
  $('camera-panel').addEventListener('toggle', () => { if ($('camera-panel').open) camera.refresh(); });
  $('plan').onclick = action('plan');
  $('step').onclick = action('step', () => ({ n: Math.max(1, parseInt($('n').value, 10) || 1) }));
  $('run').onclick = action('run');
  $('pause').onclick = action('pause');
  $('reset').onclick = action('reset');
  $('estop').onclick = emergencyStop;
  $('backend-apply').onclick = chooseBackend;
  $('new').onclick = () => newSession().catch(showError);
  $('theta').oninput = updateSlice;
  drawArm($('arm'), null);
  try {
    const health = await call('GET', '/api/health');
    for (const b of health.backends || []) $('backend-name').add(new Option(b, b));
    const names = (await call('GET', '/api/scenes')).scenes;
    for (const n of names) $('scene').add(new Option(n, n, false, n === 'peg-in-hole'));
    const wanted = new URLSearchParams(location.search).get('session');
    const live = (await call('GET', '/api/sessions')).sessions;
    if (wanted && live.some((s) => s.id === wanted)) follow(wanted);
    else if (live.length) follow(live[0].id);
    else await newSession();
  } catch (e) { showError(e); }
}

// For tests and the console: read-only views of what the page shows.
window.lcnp = {
  get sessionId() { return sessionId; },
  get state() { return state; },
  get scene() { return scene; },
  get context() { return context; },
  get replay() { return replay && { index: replay.index, count: replay.records.length, source: replay.source, record: replay.records[replay.index] }; },
  get camera() { return camera && camera.view; },
  /** What a drag at table point (x, y) would pick up. */
  pick(x, y) { return scene ? pickEditable(scene, state, [x, y]) : null; },
  /** Canvas pixel (CSS px from the canvas' top-left) of table point (x, y). */
  toCanvas(x, y) {
    const v = makeView(canvas, scene.drawing.workspace);
    const [px, py] = v.px(x, y);
    const r = canvas.getBoundingClientRect();
    return [px * r.width / canvas.width, py * r.height / canvas.height];
  },
};

start();
