// Replay of a recorded run (JSON Lines of LogRecords, docs/web-api.md GET …/log): parse, and turn
// the record at the scrubber into what the table view draws (pose, trail, target, push, cell).
import { deg } from './format.js';

/** Parses a .jsonl run log; throws an Error naming the first bad line. */
export function parseRunLog(text) {
  const records = [];
  text.split(/\r?\n/).forEach((line, i) => {
    if (!line.trim()) return;
    let r;
    try { r = JSON.parse(line); } catch (e) { throw new Error(`line ${i + 1}: not JSON (${e.message})`); }
    if (!r || typeof r !== 'object' || !r.sensed || !Array.isArray(r.cell) || r.cell.length !== 3 ||
        typeof r.sensed.x !== 'number' || typeof r.context !== 'number')
      throw new Error(`line ${i + 1}: not a run record (needs "sensed", "cell" [i, j, k], "context")`);
    records.push(r);
  });
  if (!records.length) throw new Error('the run log has no records');
  return records;
}

/** The six context bits of a context index, DESIGN.md order (+x −x +y −y +θ −θ). */
export const BIT_NAMES = ['+x', '-x', '+y', '-y', '+theta', '-theta'];
export function contextBits(index) {
  const bits = {};
  BIT_NAMES.forEach((n, d) => { bits[n] = index >= 0 && ((index >> d) & 1) === 1; });
  return bits;
}

/**
 * A state-like object for drawTable from record i: the live state's task, object and path, and the
 * recorded pose (true when logged, else sensed), trail up to i, target, push and cell.
 */
export function replayState(live, records, i) {
  const r = records[i];
  const poseOf = (q) => q.true || q.sensed;
  const trail = records.slice(0, i + 1).map((q) => { const p = poseOf(q); return [p.x, p.y, p.theta_deg]; });
  return {
    ...(live || {}),
    run: {
      state: 'replay', segment: r.segment, target: r.target, true: r.true || null, sensed: r.sensed,
      cell: r.cell, context: r.context, context_bits: contextBits(r.context), controller: r.controller,
      push: r.push || null, outcome: r.outcome, trail, sensed_trail: [],
    },
  };
}

/**
 * The context highlight of the record: the server's geometry for its cell (GET …/context?cell=),
 * coloured by the recorded context bits (a neighbour is drawn occupied when its bit was set).
 */
export function recordedContext(geometry, record) {
  if (!geometry) return null;
  return {
    ...geometry,
    neighbours: geometry.neighbours.map((n, d) => ({ ...n, occupied: ((record.context >> d) & 1) === 1 })),
  };
}

/** One line of text about record i. */
export function describeRecord(records, i) {
  const r = records[i];
  const p = r.true || r.sensed;
  const bits = Object.entries(contextBits(r.context)).filter(([, b]) => b).map(([k]) => k).join(' ') || 'free';
  const push = r.push ? `push [${r.push.map((v) => v.toFixed(3)).join(', ')}]` : 'no push';
  return `record ${i + 1}/${records.length}  cycle ${r.cycle}  t=${(r.t ?? 0).toFixed(2)} s  segment ${r.segment}\n` +
    `pose x=${p.x.toFixed(4)} y=${p.y.toFixed(4)} θ=${deg(p.theta_deg)}  cell [${r.cell.join(', ')}]\n` +
    `context ${r.context} (${bits})  controller ${r.controller}  ${push}  outcome: ${r.outcome}` +
    (r.note ? `  (${r.note})` : '');
}
