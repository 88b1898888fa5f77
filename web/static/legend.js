// Legends as HTML lists (a swatch and a label per entry), in the palette the canvases use: the table
// (what each shape and overlay is) and the C-space slice. Every entry drawn has one.

/** The table's entries: [role, label, kind] (kind: fill, line, dash, box, dot). */
export const TABLE_LEGEND = [
  ['obstacle', 'obstacle', 'fill'],
  ['object', 'pushed object', 'fill'],
  ['start-ghost', 'start', 'fill'],
  ['goal-ghost', 'goal', 'fill'],
  ['path', 'nominal path', 'line'],
  ['waypoint', 'waypoint', 'fill'],
  ['trail', 'trail (true pose)', 'line'],
  ['sensed-pose', 'sensed pose', 'dash'],
  ['target', 'target waypoint', 'line'],
  ['push', 'push (pusher → direction)', 'line'],
  ['current-cell', 'current cell', 'box'],
  ['neighbour-free', 'free neighbour', 'box'],
  ['neighbour-occupied', 'occupied neighbour', 'box'],
];

/** The slice's entries. */
export const SLICE_LEGEND = [
  ['free-cell', 'free cell', 'fill'],
  ['occupied-cell', 'occupied cell (C-obstacle)', 'fill'],
  ['c-obstacle-boundary', 'exact C-obstacle boundary', 'line'],
  ['path', 'nominal path (x, y)', 'line'],
  ['current-cell', 'current cell', 'box'],
  ['target', 'goal', 'dot'],
];

/** "#rrggbbaa" → "rgba(r, g, b, a)". */
export function cssColour(hex) {
  if (!hex || hex[0] !== '#') return hex || '#000';
  const h = hex.slice(1);
  const n = (i) => parseInt(h.slice(i, i + 2), 16);
  const a = h.length >= 8 ? n(6) / 255 : 1;
  return `rgba(${n(0)}, ${n(2)}, ${n(4)}, ${a.toFixed(3)})`;
}

/** Fills <ul> `list` with `entries` coloured from `palette` ({role: "#rrggbbaa"}). */
export function fillLegend(list, entries, palette) {
  const key = JSON.stringify([entries, palette]);
  if (list.dataset.key === key) return;
  list.dataset.key = key;
  list.textContent = '';
  for (const [role, label, kind] of entries) {
    const li = document.createElement('li');
    li.dataset.role = role;
    const sw = document.createElement('span');
    sw.className = 'swatch ' + kind;
    const c = cssColour(palette[role]);
    if (kind === 'fill' || kind === 'dot') sw.style.background = c;
    else sw.style.borderColor = c;
    if (kind === 'dot') sw.style.borderRadius = '50%';
    li.append(sw, document.createTextNode(label));
    list.append(li);
  }
}
