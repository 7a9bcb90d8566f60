// The simulation form's texts as a POST /api/v1/simulations body: rotaryctl's
// control-knot syntax, the checks made before anything is sent, and which
// forced-oscillation tables the form chooses. No DOM here (unit-tested in node).

const DECIMAL = '\\s*[+-]?(?:\\d+\\.?\\d*|\\.\\d+)(?:[eE][+-]?\\d+)?';
const KNOT = new RegExp(`^(${DECIMAL}):(${DECIMAL}):(${DECIMAL}):(${DECIMAL})$`);

// "t:de:da:dr,t:de:da:dr,…" (seconds, degrees) as rotaryctl's --controls reads it.
export function controlKnots(spec) {
  return spec.split(',').map((knot) => {
    const m = KNOT.exec(knot);
    if (!m) throw new Error(`'${knot}' is not t:de:da:dr (seconds, degrees)`);
    const [t, de, da, dr] = m.slice(1).map(Number);
    return { t_s: t, de_deg: de, da_deg: da, dr_deg: dr };
  });
}

// The POST /api/v1/simulations body from the form's texts, or the errors that
// keep it from being sent, each naming its request field (as the server does).
// An empty optional field is left out: the server's default applies.
export function simulationRequest(v) {
  const errors = [];
  const number = (text, field, what, required) => {
    if (text.trim() === '') {
      if (required) errors.push({ field, detail: `${field}: give ${what}` });
      return undefined;
    }
    const x = Number(text);
    if (!Number.isFinite(x)) errors.push({ field, detail: `${field}: ${what} must be a number` });
    return x;
  };
  const id = (text, field, what) => {
    if (!text) errors.push({ field, detail: `${field}: choose ${what}` });
    return Number(text);
  };
  const body = { aircraft_id: id(v.aircraft_id, 'aircraft_id', 'an aircraft') };
  if (v.mass_case_id) body.mass_case_id = Number(v.mass_case_id);
  const initial = { kind: v.kind };
  if (v.kind === 'mode') {
    initial.dataset_id = id(v.dataset_id, 'initial.dataset_id', 'the dataset whose predicted spin to start on');
    initial.direction = v.direction;
  } else {
    initial.velocity_m_s = number(v.velocity_m_s, 'initial.velocity_m_s', 'the glide airspeed in m/s', true);
  }
  const altitude = number(v.altitude_m, 'initial.altitude_m', 'the altitude in m', false);
  if (altitude !== undefined) initial.altitude_m = altitude;
  body.initial = initial;
  body.duration_s = number(v.duration_s, 'duration_s', 'the duration in s', true);
  const recovery = number(v.recovery_at_s, 'recovery_at_s', 'the recovery time in s', false);
  if (recovery !== undefined) body.recovery_at_s = recovery;
  if (v.aero_model === 'datasets') {
    const aero = {
      model: 'datasets',
      configuration_id: id(v.aero_configuration_id, 'aero.configuration_id', 'the configuration whose datasets to fly on'),
    };
    const tables = v.oscillation_table_ids ?? [];
    if (tables.length) aero.oscillation_table_ids = tables.map(Number);
    if (v.oscillation_offsets) aero.oscillation_offsets = v.oscillation_offsets;
    body.aero = aero;
  }
  if (v.stepper) body.stepper = v.stepper;
  const step = number(v.step_s ?? '', 'step_s', 'the RK4 step in s', false);
  if (step !== undefined) body.step_s = step;
  const output = number(v.output_interval_s ?? '', 'output_interval_s', 'the output interval in s', false);
  if (output !== undefined) body.output_interval_s = output;
  // "continue" is the server's default: sent only when the form asks to stop.
  if (v.outside_data === 'stop') body.outside_data = 'stop';
  const ground = number(v.ground_altitude_m ?? '', 'ground_altitude_m', 'the ground altitude in m', false);
  if (ground !== undefined) body.ground_altitude_m = ground;
  if (v.controls.trim() !== '') {
    try {
      body.controls = controlKnots(v.controls);
    } catch (e) {
      errors.push({ field: 'controls', detail: `controls: ${e.message}` });
    }
  }
  return { body, errors };
}

// Of forced-oscillation tables [{id, rate}], the one with the highest id per rate.
export function newestPerRate(tables) {
  const newest = new Map();
  for (const t of tables) if (!newest.has(t.rate) || newest.get(t.rate).id < t.id) newest.set(t.rate, t);
  return [...newest.values()];
}
