// The browser client: one session at a time (?session=ID, else the server's first, else a new one
// from the chosen scene), its state streamed over the WebSocket (polled when that fails). Panels:
// the table (editing by dragging, replay with a scrubber), the C-space slice, the camera, the arm.
// A car scene (state.domain "car", docs/car.md) shows instead the car panels of car.js: Plan & track,
// the figures, the car parameters and a scrubber along the tracked run; the pushing panels hide.
import { call, fetchBlob, fetchOk, openStream } from './api.js';
import { drawArm, describeStatus, hasArm, ms } from './arm.js';
import { cameraPanel } from './camera.js';
import { carCanvasHeight, carFigures, carSummary, carView, drawCarScene } from './car.js';
import { drawTable, makeView, pickEditable } from './draw.js';
import { describeRecord, parseRunLog, recordedContext, replayState } from './replay.js';

const $ = (id) => document.getElementById(id);
const canvas = $('table');
let sessionId = null, scene = null, state = null, context = null, ws = null, pollTimer = null;
let sceneKey = '', contextKey = '', sliceKey = '';
let sliceAsked = 0;  // the latest slice request (an older answer arriving late is dropped)
let drag = null;    // {kind: 'obstacle'|'start'|'goal', id, pose, from: [x, y], dx, dy} while dragging
let replay = null;  // {records, index, source, context} while a recorded run is shown
let playTimer = null, cameraKey = '', lastCameraAt = 0;
const cellGeometry = new Map();  // "i,j,k" → GET …/context?cell= (for replayed cells)
let carAt = null, carRunKey = '', carPlayTimer = null, carSpecs = null;  // the car domain's view
const PUSH_CANVAS_HEIGHT = canvas.height;
const isCar = () => !!(state && state.domain === 'car');

function showError(e) {
  $('status').textContent = 'error: ' + e.message;
  $('status').classList.add('error');
}

function redraw() {
  if (!scene) return;
  if (isCar() || scene.domain === 'car') {
    // the scene fetched may be of the other domain for a moment after a load: wait for the new one
    if (isCar() && scene.domain === 'car') drawCarScene(canvas, scene, state.car_run, { holonomic: $('car-holonomic').checked, at: carAt });
    return;
  }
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
  const h = scene.domain === 'car' ? carCanvasHeight(canvas.width, scene.drawing.workspace) : PUSH_CANVAS_HEIGHT;
  if (canvas.height !== h) canvas.height = h;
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

// ---- the car domain -----------------------------------------------------------------------------

function setDomain(car) {
  document.body.classList.toggle('domain-car', car);
  $('domain').textContent = car ? 'car' : 'push';
  $('domain').className = 'badge' + (car ? ' car' : '');
  if (car && replay) backToLive();
}

function showCarFigures(s) {
  const t = $('car-figures');
  t.textContent = '';
  if (!s.car_run) {
    t.insertRow().insertCell().textContent = s.status === 'planning' ? 'planning and tracking…' : 'press Plan & track';
    return;
  }
  for (const [key, label, value] of carFigures(s.car_run, s.params)) {
    const row = t.insertRow();
    row.dataset.key = key;
    if (key === 'success' && !s.car_run.success) row.className = 'bad';
    row.insertCell().textContent = label;
    row.insertCell().textContent = value;
  }
}

function showCarStep() {
  const r = state && state.car_run, n = r && r.tracked ? r.tracked.length : 0;
  const i = carAt == null ? n - 1 : carAt;
  const p = n ? r.tracked[i] : null;
  $('car-step').textContent = p ? `pose ${i + 1}/${n}: x=${p[0].toFixed(2)} y=${p[1].toFixed(2)} θ=${p[2].toFixed(1)}°` : '';
}

function stopCarPlay() {
  clearInterval(carPlayTimer);
  carPlayTimer = null;
  $('car-play').textContent = '▶';
}

function toggleCarPlay() {
  const r = state && state.car_run;
  if (!r || !r.tracked || r.tracked.length < 2) return;
  if (carPlayTimer) { stopCarPlay(); return; }
  if (carAt == null || carAt >= r.tracked.length - 1) carAt = 0;
  $('car-play').textContent = '⏸';
  carPlayTimer = setInterval(() => {
    const rr = state && state.car_run;
    if (!rr || !rr.tracked || carAt >= rr.tracked.length - 1) { carAt = null; stopCarPlay(); }
    else carAt += 1;
    $('car-scrub').value = String(carAt == null ? $('car-scrub').max : carAt);
    showCarStep();
    redraw();
  }, 80);
}

// The car parameters form: the declared specs of group "car" and the seed, filled from the state.
async function buildCarParams() {
  if (carSpecs) return;
  const r = await call('POST', `/api/sessions/${sessionId}/command`, { cmd: 'params' });
  carSpecs = r.specs.filter((p) => p.group === 'car' || p.name === 'seed');
  const box = $('car-params');
  box.textContent = '';
  for (const p of carSpecs) {
    const label = document.createElement('label');
    label.textContent = p.label.replace(/^Car: /, '');
    label.title = p.help;
    const input = document.createElement('input');
    input.id = 'param-' + p.name;
    input.dataset.name = p.name;
    input.title = p.help;
    if (p.kind === 'bool') input.type = 'checkbox';
    else {
      input.type = 'number';
      if (p.min !== undefined) input.min = p.min;
      if (p.max !== undefined) input.max = p.max;
      input.step = p.kind === 'int' ? '1' : 'any';
    }
    label.htmlFor = input.id;
    box.append(label, input);
  }
}

function fillCarParams(values) {
  for (const p of carSpecs || []) {
    const input = $('param-' + p.name);
    if (!input || document.activeElement === input || input.dataset.dirty) continue;
    if (p.kind === 'bool') input.checked = !!values[p.name];
    else input.value = values[p.name];
  }
}

function readCarParams() {
  const out = {};
  for (const p of carSpecs || []) {
    const input = $('param-' + p.name);
    if (!input) continue;
    if (p.kind === 'bool') out[p.name] = input.checked;
    else if (input.value !== '') out[p.name] = p.kind === 'int' ? parseInt(input.value, 10) : Number(input.value);
  }
  return out;
}

async function carRun() {
  if (!sessionId || !isCar()) return;
  try {
    stopCarPlay();
    await call('POST', `/api/sessions/${sessionId}/car_run`, carSpecs ? { params: readCarParams() } : {});
    for (const input of $('car-params').querySelectorAll('input')) delete input.dataset.dirty;
    if (!ws || ws.readyState !== WebSocket.OPEN) poll();
  } catch (e) { showError(e); }
}

async function onCarState(s) {
  const name = scene && scene.domain === 'car' ? scene.car_scene.name : '';
  $('status').textContent = carSummary({ ...s, car_scene_name: name });
  $('status').classList.toggle('error', s.status === 'error');
  const cr = s.car_run;
  const brief = cr ? { ...cr, path: `(${(cr.path || []).length} poses)`, knots: `(${(cr.knots || []).length} knots)`,
                       tracked: `(${(cr.tracked || []).length} poses)`,
                       holonomic: { ...cr.holonomic, waypoints: undefined, plain_tracked: undefined } } : null;
  $('state').textContent = JSON.stringify({ ...s, car_run: brief, params: undefined }, null, 1);
  $('car-run').disabled = s.status === 'planning';
  try {
    // the scene again once idle, and after each new run (its car_drawing draws the run's path)
    const sk = ['car', s.status === 'idle' || s.status === 'empty' ? s.version : '', cr ? cr.plan_ms : ''].join('|');
    if (sk !== sceneKey || !scene || scene.domain !== 'car') { sceneKey = sk; await refreshScene(); }
    await buildCarParams();
  } catch (e) { /* transient (busy, deleted): the next state retries */ }
  // a newer state came in while this one waited for the scene or the specs: that one shows, not this
  // (else an early "planning" state finishing last would hide the run's figures for good)
  if (state !== s) return;
  fillCarParams(s.params || {});
  const rk = cr ? [cr.plan_ms, cr.path_length, (cr.tracked || []).length, cr.track_error].join('|') : '';
  if (rk !== carRunKey) {
    carRunKey = rk;
    stopCarPlay();
    carAt = null;
    const n = cr && cr.tracked ? cr.tracked.length : 0;
    $('car-scrub').max = String(Math.max(0, n - 1));
    $('car-scrub').value = String(Math.max(0, n - 1));
    $('car-scrub').disabled = n < 2;
    $('car-play').disabled = n < 2;
    showCarStep();
  }
  showCarFigures(s);
}

async function onState(s) {
  state = s;
  setDomain(s.domain === 'car');
  if (s.domain === 'car') {
    await onCarState(s);
    redraw();
    return;
  }
  $('status').textContent = summary(s);
  $('status').classList.toggle('error', s.status === 'error');
  $('state').textContent = JSON.stringify({ ...s, run: s.run ? { ...s.run, trail: `(${s.run.trail.length} poses)`, sensed_trail: undefined } : null, params: undefined }, null, 1);
  showBackend(s);
  try {
    const sk = ['push', !!s.run, s.path ? s.path.ms : null, s.task_id, s.status === 'idle' ? s.version : ''].join('|');
    if (sk !== sceneKey || !scene || scene.domain === 'car') { sceneKey = sk; await refreshScene(); }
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
  if (!state || !state.cspace) { ++sliceAsked; $('slice').removeAttribute('src'); return; }
  // fetched with the token header (an <img src> could only carry it in the URL), shown as a blob URL
  const want = ++sliceAsked;
  fetchBlob(`/api/sessions/${sessionId}/slice?theta_deg=${theta}&format=png&v=${encodeURIComponent(state.cspace.ms)}`)
    .then((b) => {
      if (want !== sliceAsked) return;  // a newer slice was asked for meanwhile
      const img = $('slice');
      if (img.src.startsWith('blob:')) URL.revokeObjectURL(img.src);
      img.src = URL.createObjectURL(b);
    })
    .catch(() => { /* transient (busy, deleted): the next state retries */ });
}

async function poll() {
  try { await onState(await call('GET', `/api/sessions/${sessionId}/state`)); } catch (e) { showError(e); }
}

function follow(id) {
  sessionId = id;
  sceneKey = contextKey = sliceKey = cameraKey = carRunKey = '';
  scene = null;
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
    if (!scene || !sessionId || replay || isCar() || scene.domain === 'car') return;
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
    const r = await fetchOk(`/api/sessions/${sessionId}/log`);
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
  if (s.domain === 'car') return;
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
  $('car-run').onclick = carRun;
  $('car-cancel').onclick = action('cancel');
  $('car-holonomic').onchange = redraw;
  $('car-scrub').oninput = () => {
    stopCarPlay();
    const i = parseInt($('car-scrub').value, 10);
    carAt = i >= parseInt($('car-scrub').max, 10) ? null : i;
    showCarStep();
    redraw();
  };
  $('car-play').onclick = toggleCarPlay;
  $('car-params').addEventListener('input', (ev) => { if (ev.target.dataset) ev.target.dataset.dirty = '1'; });
  drawArm($('arm'), null);
  try {
    const health = await call('GET', '/api/health');
    for (const b of health.backends || []) $('backend-name').add(new Option(b, b));
    const lists = await call('GET', '/api/scenes');
    const group = (label, names, preferred) => {
      if (!names || !names.length) return;
      const g = document.createElement('optgroup');
      g.label = label;
      for (const n of names) g.append(new Option(n, n, false, n === preferred));
      $('scene').append(g);
    };
    group('Pushing scenes', lists.scenes, 'peg-in-hole');
    group('Car scenes', lists.car_scenes, null);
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
  get domain() { return state ? state.domain : null; },
  get carRun() { return state ? state.car_run : null; },
  get carAt() { return carAt; },
  get replay() { return replay && { index: replay.index, count: replay.records.length, source: replay.source, record: replay.records[replay.index] }; },
  get camera() { return camera && camera.view; },
  /** What a drag at table point (x, y) would pick up. */
  pick(x, y) { return scene ? pickEditable(scene, state, [x, y]) : null; },
  /** Canvas pixel (CSS px from the canvas' top-left) of table point (x, y). */
  toCanvas(x, y) {
    const v = scene.domain === 'car' ? carView(canvas, scene.drawing.workspace) : makeView(canvas, scene.drawing.workspace);
    const [px, py] = v.px(x, y);
    const r = canvas.getBoundingClientRect();
    return [px * r.width / canvas.width, py * r.height / canvas.height];
  },
};

start();
