// How the page prints numbers, angles and failures: one formatter for every
// panel, so that a value reads the same in a table, a label or a title.

// An API failure as a sentence naming what failed and why (ApiError carries the
// problem's detail and, for a bad input, the field).
export function describeError(what, err) {
  const detail = err?.detail || err?.message || String(err);
  const status = err?.status ? ` (HTTP ${err.status})` : '';
  const field = err?.field ? ` [field ${err.field}]` : '';
  return `${what}: ${detail}${field}${status}`;
}

// What stands where there is no value (an en dash).
export const MISSING = '–';

// An angle for a title: "35°", or MISSING when there is none to show.
export const deg = (a) => (Number.isFinite(a) ? `${a}°` : MISSING);

// A number for a table cell or a label: fixed decimals, a real minus sign (U+2212),
// MISSING for null or anything not a finite number.
export function fmt(v, digits = 2) {
  if (v == null || !Number.isFinite(v)) return MISSING;
  return v.toFixed(digits).replace('-', '\u2212');
}
