// The body of POST /api/v1/simulations the simulation form builds: control knots,
// the optional fields left out, the tables chosen, and the fields it refuses.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { controlKnots, newestPerRate, simulationRequest } from '../../src/simulations/request.js';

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

test('the data-envelope and ground fields reach the body; continue and an empty ground stay out (the defaults)', () => {
  const asked = simulationRequest({ ...simForm, outside_data: 'stop', ground_altitude_m: '250' });
  assert.deepEqual(asked.errors, []);
  assert.equal(asked.body.outside_data, 'stop');
  assert.equal(asked.body.ground_altitude_m, 250);
  const defaults = simulationRequest({ ...simForm, outside_data: 'continue', ground_altitude_m: '' }).body;
  assert.equal('outside_data' in defaults, false);
  assert.equal('ground_altitude_m' in defaults, false);
  const bad = simulationRequest({ ...simForm, ground_altitude_m: 'sea level' });
  assert.deepEqual(bad.errors.map((e) => e.field), ['ground_altitude_m']);
});
