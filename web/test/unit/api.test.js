// What the page sends to rotaryd and how it reads the answers: the API client on
// a recording fetch, and the request bodies the run and simulation forms build.
import assert from 'node:assert/strict';
import { afterEach, test } from 'node:test';
import { ApiError, createApi } from '../../src/api.js';
import { matrixSize, numberList, presets, runRequest } from '../../src/runs/request.js';
import { controlKnots, newestPerRate, simulationRequest } from '../../src/simulations/form.js';
import { historyColumns } from '../../src/simulations/panel.js';

const realFetch = globalThis.fetch;
afterEach(() => {
  globalThis.fetch = realFetch;
});

function answer(status, body, type = 'application/json') {
  const calls = [];
  globalThis.fetch = async (path, init) => {
    calls.push({ path, init });
    if (status === 204) return new Response(null, { status });
    return new Response(typeof body === 'string' ? body : JSON.stringify(body), {
      status,
      headers: { 'content-type': type },
    });
  };
  return calls;
}

test('every call carries the bearer token; a JSON body goes as application/json', async () => {
  const calls = answer(202, { id: 4, state: 'queued' });
  const api = createApi('rty_abc');
  assert.deepEqual(await api.post('/api/v1/runs', { configuration_id: 2 }), { id: 4, state: 'queued' });
  const { path, init } = calls[0];
  assert.equal(path, '/api/v1/runs');
  assert.equal(init.method, 'POST');
  assert.equal(init.headers.Authorization, 'Bearer rty_abc');
  assert.equal(init.headers['Content-Type'], 'application/json');
  assert.equal(init.body, '{"configuration_id":2}');
});

test('get, put and del use their methods; a 204 answers null', async () => {
  const calls = answer(204);
  const api = createApi('t');
  assert.equal(await api.del('/api/v1/mass-cases/3'), null);
  await api.put('/api/v1/mass-cases/3', { name: 'x' });
  await api.get('/api/v1/runs');
  assert.deepEqual(calls.map((c) => c.init.method), ['DELETE', 'PUT', 'GET']);
  assert.equal(calls[0].init.body, undefined);
});

test('getText, getBlob and postText carry text as it is', async () => {
  const calls = answer(200, '{"passed":true}');
  const api = createApi('t');
  assert.equal(await api.getText('/api/v1/datasets/1/points?format=csv'), '{"passed":true}');
  assert.equal(await (await api.getBlob('/api/v1/aircraft/1/buildup?format=csv')).text(), '{"passed":true}');
  assert.deepEqual(await api.postText('/api/v1/simulations/1/card', '{ "name": "c" }', 'application/json'), {
    passed: true,
  });
  assert.equal(calls[2].init.body, '{ "name": "c" }');
  assert.equal(calls[2].init.headers['Content-Type'], 'application/json');
});

test('a problem+json answer becomes an ApiError with its status, detail and field', async () => {
  answer(
    422,
    {
      type: 'urn:rotary:problem:invalid-field',
      title: 'Invalid value',
      status: 422,
      detail: 'matrix.alpha_deg[3]: must be within [-90.000000, 90.000000]',
      field: 'matrix.alpha_deg[3]',
    },
    'application/problem+json',
  );
  const err = await createApi('t').post('/api/v1/runs', {}).catch((e) => e);
  assert.ok(err instanceof ApiError);
  assert.equal(err.status, 422);
  assert.equal(err.field, 'matrix.alpha_deg[3]');
  assert.equal(err.detail, 'matrix.alpha_deg[3]: must be within [-90.000000, 90.000000]');
  assert.equal(err.message, err.detail);
});

test('an answer that is not a problem still says what came back', async () => {
  answer(502, 'Bad Gateway', 'text/plain');
  const err = await createApi('t').get('/api/v1/runs').catch((e) => e);
  assert.equal(err.status, 502);
  assert.equal(err.field, null);
  assert.match(err.message, /GET \/api\/v1\/runs answered 502: Bad Gateway/);
});

test('a server that cannot be reached is an ApiError of status 0', async () => {
  globalThis.fetch = async () => {
    throw new TypeError('fetch failed');
  };
  const err = await createApi('t').get('/api/v1/session').catch((e) => e);
  assert.equal(err.status, 0);
  assert.match(err.message, /cannot be reached \(fetch failed\)/);
});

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

test('control knots read as rotaryctl --controls reads them', () => {
  assert.deepEqual(controlKnots('0:-20:0:-30,10:-20:0:-30,10.5:0:0:0'), [
    { t_s: 0, de_deg: -20, da_deg: 0, dr_deg: -30 },
    { t_s: 10, de_deg: -20, da_deg: 0, dr_deg: -30 },
    { t_s: 10.5, de_deg: 0, da_deg: 0, dr_deg: 0 },
  ]);
  assert.deepEqual(controlKnots(' 1: 2:3:4'), [{ t_s: 1, de_deg: 2, da_deg: 3, dr_deg: 4 }]);
  for (const bad of ['1:2:3', '1:2:3:4:5', '1:2:3:4,', '1 :2:3:4', '1:2:3:4 ', 'a:2:3:4']) {
    assert.throws(() => controlKnots(bad), /is not t:de:da:dr \(seconds, degrees\)/, bad);
  }
});

const simForm = {
  aircraft_id: '1',
  mass_case_id: '1',
  kind: 'mode',
  dataset_id: '3',
  direction: 'right',
  velocity_m_s: '40',
  altitude_m: '',
  duration_s: '30',
  recovery_at_s: '10',
  controls: '0:-20:0:-30,10:-20:0:-30,10.5:0:0:0',
};

test('the simulation form becomes the POST /api/v1/simulations body; empty optional fields stay out', () => {
  assert.deepEqual(simulationRequest(simForm), {
    errors: [],
    body: {
      aircraft_id: 1,
      mass_case_id: 1,
      initial: { kind: 'mode', dataset_id: 3, direction: 'right' },
      duration_s: 30,
      recovery_at_s: 10,
      controls: controlKnots(simForm.controls),
    },
  });
  const trim = simulationRequest({ ...simForm, kind: 'trim', altitude_m: '1219', recovery_at_s: '', controls: '' });
  assert.deepEqual(trim.body, {
    aircraft_id: 1,
    mass_case_id: 1,
    initial: { kind: 'trim', velocity_m_s: 40, altitude_m: 1219 },
    duration_s: 30,
  });
});

test('the aerodynamics and integration fields: the datasets of a configuration, chosen tables, stepper, step, output', () => {
  const { body, errors } = simulationRequest({
    ...simForm,
    aero_model: 'datasets',
    aero_configuration_id: '2',
    oscillation_table_ids: ['4', '5'],
    oscillation_offsets: 'as_tabulated',
    stepper: 'rk4',
    step_s: '0.005',
    output_interval_s: '0.1',
  });
  assert.deepEqual(errors, []);
  assert.deepEqual(body.aero, {
    model: 'datasets', configuration_id: 2, oscillation_table_ids: [4, 5], oscillation_offsets: 'as_tabulated',
  });
  assert.equal(body.stepper, 'rk4');
  assert.equal(body.step_s, 0.005);
  assert.equal(body.output_interval_s, 0.1);
  // The GTM database is the server's default: no aero member; no tables chosen
  // means none (the server then flies on the rotary data alone).
  assert.equal(simulationRequest({ ...simForm, aero_model: 'gtm-t2' }).body.aero, undefined);
  const bare = simulationRequest({ ...simForm, aero_model: 'datasets', aero_configuration_id: '2', oscillation_table_ids: [] });
  assert.deepEqual(bare.body.aero, { model: 'datasets', configuration_id: 2 });
  const dopri = simulationRequest({ ...simForm, stepper: 'dopri5', step_s: '', output_interval_s: '' });
  assert.equal(dopri.body.stepper, 'dopri5');
  assert.equal('step_s' in dopri.body, false);
  assert.equal('output_interval_s' in dopri.body, false);
});

test('of forced-oscillation tables the form chooses the newest of each rate', () => {
  const tables = [
    { id: 1, rate: 'q_hat' }, { id: 2, rate: 'p_hat' }, { id: 3, rate: 'r_hat' }, { id: 7, rate: 'q_hat' }, { id: 5, rate: 'q_hat' },
  ];
  assert.deepEqual(newestPerRate(tables).map((t) => t.id).sort((a, b) => a - b), [2, 3, 7]);
  assert.deepEqual(newestPerRate([]), []);
});

test('every field the simulation form cannot send is named', () => {
  const { errors } = simulationRequest({ ...simForm, dataset_id: '', duration_s: '', controls: '1:2' });
  assert.deepEqual(errors.map((e) => e.field), ['initial.dataset_id', 'duration_s', 'controls']);
  const trim = simulationRequest({ ...simForm, kind: 'trim', velocity_m_s: '' });
  assert.deepEqual(trim.errors.map((e) => e.field), ['initial.velocity_m_s']);
  const aero = simulationRequest({ ...simForm, aero_model: 'datasets', aero_configuration_id: '', step_s: 'x', output_interval_s: '1e' });
  assert.deepEqual(aero.errors.map((e) => e.field), ['aero.configuration_id', 'step_s', 'output_interval_s']);
});

test('a history of columns and rows becomes one array per column, nulls kept', () => {
  const columns = historyColumns({ columns: ['t_s', 'alpha_deg'], rows: [[0, 10], [0.05, null], [0.1, 12]] });
  assert.deepEqual(columns, { t_s: [0, 0.05, 0.1], alpha_deg: [10, null, 12] });
});
