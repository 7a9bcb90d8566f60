// The body of POST /api/v1/runs the run form builds: rotaryctl's list syntax, the
// presets, and the fields it refuses before sending.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { matrixSize, numberList, presets, runRequest } from '../../src/runs/request.js';

test('lists read as rotaryctl reads them: 0,10,20 and first:last:step with both ends', () => {
  assert.deepEqual(numberList('0,10,20', 'α'), [0, 10, 20]);
  assert.deepEqual(numberList('-5, 0,5', 'β'), [-5, 0, 5]);
  assert.deepEqual(numberList('0:80:20', 'α'), [0, 20, 40, 60, 80]);
  assert.deepEqual(numberList('0:70:20', 'α'), [0, 20, 40, 60]);
  assert.deepEqual(numberList('5:5:1', 'α'), [5]);
  assert.deepEqual(numberList(' 0 : 80 : 40 ', 'α'), [0, 40, 80]);
  assert.deepEqual(numberList('1e1,.5,-2.', 'α'), [10, 0.5, -2]);
  assert.deepEqual(numberList('1,2,', 'α'), [1, 2]);
  // a + i·step rounded to 1e-9, as rotaryctl does: an exact 0 and 0.3 (the sum
  // alone gives 5.55e-17 and 0.30000000000000004).
  const rates = numberList('-0.3:0.3:0.1', 'Ω̄');
  assert.deepEqual(rates, [-0.3, -0.2, -0.1, 0, 0.1, 0.2, 0.3]);
  assert.equal(numberList('0:1000:1', 'α').length, 1001);
});

test('what rotaryctl refuses is refused, saying what was wrong', () => {
  for (const bad of ['', ',', '1,,2', '1;2', 'a', '1 2', '0:80', '0:80:0', '0:80:-10', '80:0:10', '0:1001:1', '0:80:20:5', '0:x:1']) {
    assert.throws(() => numberList(bad, 'α'), { message: `α: '${bad}' is neither 0,10,20 nor first:last:step` }, bad);
  }
});

test('the presets are the GTM spin matrix and the quick check', () => {
  const sizes = Object.fromEntries(
    presets.map((p) => [
      p.name,
      matrixSize({ alpha_deg: numberList(p.alpha, 'α'), beta_deg: numberList(p.beta, 'β'), omega_b_2v: numberList(p.rate, 'Ω̄') }),
    ]),
  );
  assert.deepEqual(sizes, { 'GTM spin matrix': 12 * 5 * 9, 'quick check': 5 * 1 * 3 });
  const gtm = presets.find((p) => p.name === 'GTM spin matrix');
  assert.deepEqual(numberList(gtm.alpha, 'α'), [0, 10, 20, 25, 30, 35, 40, 45, 50, 60, 70, 80]);
  assert.deepEqual(numberList(gtm.rate, 'Ω̄'), [-0.5, -0.3, -0.15, -0.05, 0, 0.05, 0.15, 0.3, 0.5]);
});

const runForm = {
  configuration_id: '2',
  kind: 'wind_on',
  de_deg: '-20',
  da_deg: '0',
  dr_deg: '-30',
  alpha_deg: '0:80:20',
  beta_deg: '0',
  omega_b_2v: '-0.3,0,0.3',
  revolutions: '10',
  sample_rate_hz: '1000',
  pace: 'fast',
};

test('the run form becomes the POST /api/v1/runs body of the API', () => {
  const { body, errors } = runRequest(runForm);
  assert.deepEqual(errors, []);
  assert.deepEqual(body, {
    configuration_id: 2,
    kind: 'wind_on',
    controls: { de_deg: -20, da_deg: 0, dr_deg: -30 },
    matrix: { alpha_deg: [0, 20, 40, 60, 80], beta_deg: [0], omega_b_2v: [-0.3, 0, 0.3] },
    revolutions: 10,
    sample_rate_hz: 1000,
    pace: 'fast',
  });
});

test('every field the run form cannot send is named, by its request field', () => {
  const { errors } = runRequest({
    ...runForm,
    configuration_id: '',
    de_deg: '',
    alpha_deg: '0:80',
    revolutions: '2.5',
    sample_rate_hz: 'x',
  });
  assert.deepEqual(errors.map((e) => e.field), [
    'configuration_id',
    'controls.de_deg',
    'matrix.alpha_deg',
    'revolutions',
    'sample_rate_hz',
  ]);
  assert.match(errors[2].detail, /^matrix\.alpha_deg: α: '0:80' is neither/);
  assert.match(errors[3].detail, /whole number/);
});
