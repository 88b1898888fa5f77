// Numbers for people: angles folded into [0, 360) with no "−0", counts with the right plural, ages
// and durations without the clients' sentinels (a heartbeat never seen is "never", not 1e9 ms).

/** An angle in degrees, folded into [0, 360) and rounded to `digits`: never "−0°" or "360°". */
export function deg(v, digits = 1) {
  if (typeof v !== 'number' || !Number.isFinite(v)) return '?°';
  let a = ((v % 360) + 360) % 360;
  let s = a.toFixed(digits);
  if (Number(s) >= 360) s = (0).toFixed(digits);
  if (Number(s) === 0) s = (0).toFixed(digits);  // drops the sign of a rounded −0.0
  return s + '°';
}

/** A signed angle difference in degrees folded into (−180, 180], without "−0". */
export function degDelta(v, digits = 1) {
  if (typeof v !== 'number' || !Number.isFinite(v)) return '?°';
  let a = ((v % 360) + 540) % 360 - 180;
  let s = a.toFixed(digits);
  if (Number(s) === 0) s = (0).toFixed(digits);
  if (Number(s) === -180) s = (180).toFixed(digits);
  return s + '°';
}

/** "1 reversal", "3 reversals". */
export function count(n, word, plural = word + 's') {
  return `${n} ${Number(n) === 1 ? word : plural}`;
}

/** Seconds for people: "4 s", "3 min", "2 h". */
export function age(s) {
  if (typeof s !== 'number' || !Number.isFinite(s)) return '?';
  if (s < 90) return `${Math.round(s)} s`;
  if (s < 5400) return `${Math.round(s / 60)} min`;
  return `${Math.round(s / 3600)} h`;
}

/** A duration in ms; "never" for the "nothing seen yet" sentinel (≥ 1e8 ms, a rig's 1e9). */
export function ms(v) {
  if (typeof v !== 'number' || !Number.isFinite(v)) return '?';
  return v >= 1e8 ? 'never' : `${Math.round(v)} ms`;
}

/** A length in metres with `digits` decimals, no "−0". */
export function metres(v, digits = 3) {
  if (typeof v !== 'number' || !Number.isFinite(v)) return '?';
  let s = v.toFixed(digits);
  if (Number(s) === 0) s = (0).toFixed(digits);
  return s;
}
