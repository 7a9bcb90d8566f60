// The few DOM helpers the dataset view's panels share.
import { COEFFICIENTS } from '../transforms.js';

// el('div', {class: 'x', 'data-testid': 'y'}, child, 'text', ...)
export function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v == null || v === false) continue;
    if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
    else e.setAttribute(k, v === true ? '' : String(v));
  }
  e.append(...children.filter((c) => c != null));
  return e;
}

// Replaces a select's options (only when they changed: a redraw must not reset a
// select the user has open) and chooses `chosen` if offered, else keeps the
// current choice if still offered, else the first. Returns the value chosen.
export function setOptions(select, options, chosen) {
  const same =
    select.options.length === options.length &&
    options.every((o, i) => select.options[i].value === String(o.value) && select.options[i].text === o.label);
  if (select.multiple) {
    const before = new Set([...select.selectedOptions].map((o) => o.value));
    if (!same) select.replaceChildren(...options.map((o) => el('option', { value: o.value }, o.label)));
    for (const o of select.options) o.selected = before.has(o.value);
    return [...select.selectedOptions].map((o) => o.value);
  }
  const before = select.value;
  if (!same) select.replaceChildren(...options.map((o) => el('option', { value: o.value }, o.label)));
  const values = options.map((o) => String(o.value));
  if (chosen != null && values.includes(String(chosen))) select.value = String(chosen);
  else if (values.includes(before)) select.value = before;
  else if (values.length) select.value = values[0];
  return select.value;
}

// The value of `values` nearest `target`.
export function nearest(values, target) {
  let best = values[0];
  for (const v of values) if (Math.abs(v - target) < Math.abs(best - target)) best = v;
  return best;
}

// A select of angles that follows a preferred angle (the spin's α, β 0) until the
// user picks one, and keeps the user's pick while it is offered.
export function anglePicker(testid, name) {
  const select = el('select', { 'data-testid': testid });
  let picked = false;
  select.addEventListener('change', () => {
    picked = true;
  });
  return {
    select,
    label: el('label', {}, `${name} `, select),
    // Offers `values` (degrees); returns the angle chosen, NaN when there is none.
    choose(values, preferred) {
      if (!values.length) {
        setOptions(select, []);
        return NaN;
      }
      const keep = picked && values.map(String).includes(select.value);
      const target = keep ? Number(select.value) : nearest(values, preferred ?? values[values.length >> 1]);
      setOptions(
        select,
        values.map((v) => ({ value: v, label: `${v}°` })),
        target,
      );
      return Number(select.value);
    },
  };
}

// The x label of every figure against the rate.
export const OMEGA_AXIS = 'Ω̄ = Ωb/2V (non-dimensional)';

// CL and CD are in wind axes; the rest are body axes about the moment reference.
export const inWindAxes = (coef) => coef === 'CL' || coef === 'CD';

// A figure's coefficient select (Cn shown first) and its α and β pickers, with the
// given test ids; `labels` go in the figure's controls row.
export function coefficientPickers({ coefTestid, alphaTestid, betaTestid }) {
  const coef = el('select', { 'data-testid': coefTestid }, ...COEFFICIENTS.map((c) => el('option', { value: c }, c)));
  coef.value = 'Cn';
  const alpha = anglePicker(alphaTestid, 'α');
  const beta = anglePicker(betaTestid, 'β');
  return { coef, alpha, beta, labels: [el('label', {}, 'coefficient ', coef), alpha.label, beta.label] };
}

// An API failure as a sentence naming what failed and why (ApiError carries the
// problem's detail and, for a bad input, the field).
export function describeError(what, err) {
  const detail = err?.detail || err?.message || String(err);
  const status = err?.status ? ` (HTTP ${err.status})` : '';
  const field = err?.field ? ` [field ${err.field}]` : '';
  return `${what}: ${detail}${field}${status}`;
}

// An angle for a title: "35°", or "–" when there is none to show.
export const deg = (a) => (Number.isFinite(a) ? `${a}°` : '–');

// A number for a table cell or a label: fixed decimals, a real minus sign.
export function fmt(v, digits = 2) {
  if (v == null || !Number.isFinite(v)) return '–';
  return v.toFixed(digits).replace('-', '−');
}
