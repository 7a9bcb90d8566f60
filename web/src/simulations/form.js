// The 6-DOF panel's form (engineers and admins): aircraft and start, time and
// controls, aerodynamics and integration; sent as POST /api/v1/simulations
// (request.js builds and checks the body), the fields the form or the server
// refuses marked where they are.
import { clearErrors, placeError } from '../ui/form_errors.js';
import { submitChecked } from '../ui/form_submit.js';
import { fmt } from '../ui/format.js';
import { newestPerRate, simulationRequest } from './request.js';

// remember(simulation) lists a queued one; showing(id) shows it.
export function mountSimulationForm(slot, { api, remember, showing }) {
  slot.append(document.getElementById('sim-form-template').content.cloneNode(true));
  const form = slot.querySelector('form');
  const f = form.elements;

  function showKind() {
    for (const el of form.querySelectorAll('[data-when]')) el.hidden = el.dataset.when !== f['initial.kind'].value;
    for (const el of form.querySelectorAll('[data-when-aero]')) el.hidden = el.dataset.whenAero !== f['aero.model'].value;
    // DOPRI5 chooses its own steps: the RK4 step would be ignored.
    f.step_s.disabled = f.stepper.value !== 'rk4';
  }
  for (const name of ['initial.kind', 'aero.model', 'stepper']) f[name].addEventListener('change', showKind);
  showKind();

  const fillAircraft = () => fillChoices(api, form, f.aircraft_id.value);
  f.aircraft_id.addEventListener('change', () => {
    clearErrors(form);
    fillAircraft();
  });
  api.get('/api/v1/aircraft').then(({ aircraft }) => {
    for (const a of aircraft) f.aircraft_id.add(new Option(a.name, a.id));
    if (aircraft.length === 0) placeError(form, { field: 'aircraft_id', detail: 'No aircraft yet: load one first.' });
    return fillAircraft();
  }).catch((e) => placeError(form, { field: 'aircraft_id', detail: `The aircraft could not be listed: ${e.message}` }));

  form.addEventListener('submit', (e) => {
    e.preventDefault();
    submitChecked(form, form.querySelector('[data-testid=sim-start]'), {
      check: () => simulationRequest(formValues(f)),
      async send(body) {
        const queued = await api.post('/api/v1/simulations', body);
        remember(queued);
        await showing(queued.id);
      },
    });
  });
}

// The choices that depend on the aircraft: its mass cases, its datasets (to start on
// a predicted spin), its configurations with data (to fly on) and its
// forced-oscillation tables.
async function fillChoices(api, form, id) {
  const f = form.elements;
  for (const name of ['mass_case_id', 'initial.dataset_id', 'aero.configuration_id', 'aero.oscillation_table_ids']) {
    f[name].replaceChildren();
  }
  if (!id) return;
  try {
    const [aircraft, { datasets }, { oscillation_tables: tables }] = await Promise.all([
      api.get(`/api/v1/aircraft/${id}`),
      api.get(`/api/v1/datasets?aircraft=${id}`),
      api.get(`/api/v1/aircraft/${id}/oscillation-tables`),
    ]);
    for (const m of aircraft.mass_cases) f.mass_case_id.add(new Option(`${m.name} (${fmt(m.mass_kg, 2)} kg)`, m.id));
    for (const d of datasets) {
      const c = d.controls;
      f['initial.dataset_id'].add(new Option(
        `dataset ${d.id}: ${d.configuration}, δe ${c.de_deg} δa ${c.da_deg} δr ${c.dr_deg}, ${d.points} points`, d.id));
    }
    // A configuration flies on all its datasets with points (one per control
    // setting), as the server takes configuration_id.
    const settings = new Map();
    for (const d of datasets.filter((x) => x.points > 0)) {
      settings.set(d.configuration_id, [...(settings.get(d.configuration_id) ?? []), d]);
    }
    for (const [cid, ds] of settings) {
      f['aero.configuration_id'].add(new Option(`${ds[0].configuration}: ${ds.length} control setting${ds.length === 1 ? '' : 's'}`, cid));
    }
    // Without forced-oscillation damping the tunnel's rotary data alone let the GTM
    // tumble within seconds: the newest table of each rate is chosen unless taken
    // out (the server takes one per rate; an older one is usually superseded).
    const chosen = new Set(newestPerRate(tables).map((t) => t.id));
    for (const t of tables) {
      const on = chosen.has(t.id);
      f['aero.oscillation_table_ids'].add(new Option(`${t.name} (${t.rate}: ${t.outputs.join(', ')})`, t.id, on, on));
    }
  } catch (e) {
    placeError(form, { field: 'aircraft_id', detail: `aircraft ${id} could not be read: ${e.message}` });
  }
}

// The form's texts and choices, as simulationRequest reads them.
function formValues(f) {
  return {
    aircraft_id: f.aircraft_id.value,
    mass_case_id: f.mass_case_id.value,
    kind: f['initial.kind'].value,
    dataset_id: f['initial.dataset_id'].value,
    direction: f['initial.direction'].value,
    velocity_m_s: f['initial.velocity_m_s'].value,
    altitude_m: f['initial.altitude_m'].value,
    duration_s: f.duration_s.value,
    recovery_at_s: f.recovery_at_s.value,
    controls: f.controls.value,
    aero_model: f['aero.model'].value,
    aero_configuration_id: f['aero.configuration_id'].value,
    oscillation_table_ids: [...f['aero.oscillation_table_ids'].selectedOptions].map((o) => o.value),
    oscillation_offsets: f['aero.oscillation_offsets'].value,
    stepper: f.stepper.value,
    step_s: f.step_s.disabled ? '' : f.step_s.value,
    output_interval_s: f.output_interval_s.value,
    outside_data: f.outside_data.value,
    ground_altitude_m: f.ground_altitude_m.value,
  };
}
