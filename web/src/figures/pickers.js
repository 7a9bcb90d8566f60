// The figures' pickers: a select of angles that follows the spin until the user
// picks one, and the coefficient figures' coefficient, α and β selects.
import { COEFFICIENTS } from '../transforms.js';
import { el, setOptions } from '../ui/dom.js';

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

// A figure's coefficient select (Cn shown first) and its α and β pickers, with the
// given test ids; `labels` go in the figure's controls row.
export function coefficientPickers({ coefTestid, alphaTestid, betaTestid }) {
  const coef = el('select', { 'data-testid': coefTestid }, ...COEFFICIENTS.map((c) => el('option', { value: c }, c)));
  coef.value = 'Cn';
  const alpha = anglePicker(alphaTestid, 'α');
  const beta = anglePicker(betaTestid, 'β');
  return { coef, alpha, beta, labels: [el('label', {}, 'coefficient ', coef), alpha.label, beta.label] };
}
