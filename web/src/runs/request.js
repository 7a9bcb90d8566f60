// The start form's texts as a POST /api/v1/runs body: the test-matrix presets,
// rotaryctl's list syntax, and the checks made before anything is sent. No DOM
// here (unit-tested in node).

export const presets = [
  {
    name: 'GTM spin matrix',
    alpha: '0,10,20,25,30,35,40,45,50,60,70,80',
    beta: '-10,-5,0,5,10',
    rate: '-0.5,-0.3,-0.15,-0.05,0,0.05,0.15,0.3,0.5',
  },
  { name: 'quick check', alpha: '0:80:20', beta: '0', rate: '-0.3,0,0.3' },
];

const DECIMAL = /^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$/;

// The list syntax of rotaryctl (tools/rotaryctl/run_commands.cpp): "0,10,20", or
// "first:last:step" with both ends included, at most 1001 values, the same
// floating-point values as rotaryctl computes (a + i·step rounded to 1e-9, so that
// -0.3:0.3:0.1 holds an exact 0). Where rotaryctl's
// stream reading lets trailing text after the step pass, this refuses it.
export function numberList(spec, what) {
  const fail = () => new Error(`${what}: '${spec}' is neither 0,10,20 nor first:last:step`);
  if (spec.includes(':')) {
    const parts = spec.split(':').map((p) => p.trim());
    if (parts.length !== 3 || !parts.every((p) => DECIMAL.test(p))) throw fail();
    const [first, last, step] = parts.map(Number);
    if (step <= 0 || last < first) throw fail();
    const n = Math.floor((last - first) / step + 1e-9);
    if (n > 1000) throw fail();
    return Array.from({ length: n + 1 }, (_, i) => Math.round((first + i * step) * 1e9) / 1e9);
  }
  const items = spec.split(',');
  // Like getline: a comma at the very end ends the list, an empty item inside it does not.
  if (items.length > 1 && items[items.length - 1] === '') items.pop();
  return items.map((item) => {
    const text = item.trimStart();
    if (!DECIMAL.test(text)) throw fail();
    return Number(text);
  });
}

function numberField(text, field, what, { integer = false } = {}) {
  const v = Number(text);
  if (text.trim() === '' || !Number.isFinite(v)) return { error: { field, detail: `${field}: ${what} must be a number` } };
  if (integer && !Number.isInteger(v)) return { error: { field, detail: `${field}: ${what} must be a whole number` } };
  return { value: v };
}

// The POST /api/v1/runs body from the form's texts, or the errors that keep it
// from being sent, each naming the request field it is about (as the server does).
export function runRequest(v) {
  const errors = [];
  const take = ({ value, error }) => {
    if (error) errors.push(error);
    return value;
  };
  const list = (text, field, what) => {
    try {
      return numberList(text, what);
    } catch (e) {
      errors.push({ field, detail: `${field}: ${e.message}` });
      return [];
    }
  };
  if (!v.configuration_id) {
    errors.push({ field: 'configuration_id', detail: 'configuration_id: choose a configuration to run' });
  }
  const body = {
    configuration_id: Number(v.configuration_id),
    kind: v.kind,
    controls: {
      de_deg: take(numberField(v.de_deg, 'controls.de_deg', 'δe')),
      da_deg: take(numberField(v.da_deg, 'controls.da_deg', 'δa')),
      dr_deg: take(numberField(v.dr_deg, 'controls.dr_deg', 'δr')),
    },
    matrix: {
      alpha_deg: list(v.alpha_deg, 'matrix.alpha_deg', 'α'),
      beta_deg: list(v.beta_deg, 'matrix.beta_deg', 'β'),
      omega_b_2v: list(v.omega_b_2v, 'matrix.omega_b_2v', 'Ω̄'),
    },
    revolutions: take(numberField(v.revolutions, 'revolutions', 'revolutions', { integer: true })),
    sample_rate_hz: take(numberField(v.sample_rate_hz, 'sample_rate_hz', 'the sample rate')),
    pace: v.pace,
  };
  return { body, errors };
}

export function matrixSize(m) {
  return m.alpha_deg.length * m.beta_deg.length * m.omega_b_2v.length;
}
