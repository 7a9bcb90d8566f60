// The runs panel's start form (operators and admins only): the test matrix with
// its presets and its size as typed, the request checked here before it is sent,
// and the errors, the form's or the server's, placed at their fields.
import { clearErrors, placeError } from '../ui/form_errors.js';
import { submitChecked } from '../ui/form_submit.js';
import { matrixSize, presets, runRequest } from './request.js';

// The form's inputs by name; runRequest takes each under its last part.
const FIELDS = ['configuration_id', 'kind', 'controls.de_deg', 'controls.da_deg', 'controls.dr_deg',
  'matrix.alpha_deg', 'matrix.beta_deg', 'matrix.omega_b_2v', 'revolutions', 'sample_rate_hz', 'pace'];

function formValues(form) {
  const f = form.elements;
  return Object.fromEntries(FIELDS.map((n) => [n.split('.').pop(), f[n].value]));
}

// The matrix inputs (α, β, Ω̄), the size line and the preset select.
function matrixParts(form) {
  const f = form.elements;
  return {
    axes: [f['matrix.alpha_deg'], f['matrix.beta_deg'], f['matrix.omega_b_2v']],
    size: form.querySelector('[data-testid=run-matrix-size]'),
    select: form.querySelector('[data-testid=run-preset]'),
  };
}

function setAxes({ axes }, preset) {
  [axes[0].value, axes[1].value, axes[2].value] = [preset.alpha, preset.beta, preset.rate];
}

// The size of the matrix as typed, or what is wrong with it; and the preset
// select follows the texts, "custom" once they are no preset's.
function showMatrix(form, parts) {
  const { axes, size, select } = parts;
  const { body, errors } = runRequest(formValues(form));
  const broken = errors.filter((e) => e.field.startsWith('matrix'));
  const m = body.matrix;
  size.textContent = broken.length
    ? broken.map((e) => e.detail).join('; ')
    : `${m.alpha_deg.length} α × ${m.beta_deg.length} β × ${m.omega_b_2v.length} Ω̄ = ${matrixSize(m)} test points ` +
      '+ 1 zero reading';
  const i = presets.findIndex((p) => p.alpha === axes[0].value && p.beta === axes[1].value && p.rate === axes[2].value);
  select.value = i < 0 ? '' : String(i);
}

function mountPresets(form) {
  const parts = matrixParts(form);
  const { axes, select } = parts;
  select.append(new Option('custom', ''));
  presets.forEach((p, i) => select.append(new Option(p.name, String(i))));
  select.addEventListener('change', () => {
    // "custom" (value '') keeps the texts as they are: Number('') would be preset 0.
    const p = select.value === '' ? null : presets[Number(select.value)];
    if (!p) return;
    setAxes(parts, p);
    clearErrors(form);
    showMatrix(form, parts);
  });
  for (const input of axes) input.addEventListener('input', () => showMatrix(form, parts));
  setAxes(parts, presets.find((p) => p.name === 'quick check'));
  showMatrix(form, parts);
}

// status: the panel's status line. fetchRun(id): the panel reads the new run, so
// that its row is there whatever the events have said yet.
function submitRun(form, { api, status, fetchRun }) {
  return submitChecked(form, form.querySelector('[data-testid=run-start]'), {
    check: () => runRequest(formValues(form)),
    async send(body) {
      const queued = await api.post('/api/v1/runs', body);
      status.textContent = `Run ${queued.id} ${queued.state}.`;
      await fetchRun(queued.id);
    },
  });
}

// aircraft: GET /aircraft/{id} of each; configurations: the panel's map, filled
// from them, empty when no aircraft has a configuration.
function fillConfigurations(form, aircraft, configurations) {
  for (const a of aircraft) {
    const group = document.createElement('optgroup');
    group.label = a.name;
    for (const c of a.configurations) {
      const components = c.components.length ? ` (${c.components.join(', ')})` : '';
      group.append(new Option(`${c.name}${components}`, c.id));
    }
    form.elements.configuration_id.append(group);
  }
  if (configurations.size === 0) {
    placeError(form, {
      field: 'configuration_id',
      detail: 'No configuration yet: add one to an aircraft (rotaryctl configuration add) and reload.',
    });
  }
}

// The form is put in `slot` at once; the returned function fills its
// configurations, which come later (they are read from the server).
export function mountRunForm(slot, { api, status, configurations, fetchRun }) {
  slot.append(document.getElementById('run-controls-template').content.cloneNode(true));
  const form = slot.querySelector('form');
  mountPresets(form);
  form.addEventListener('submit', (e) => {
    e.preventDefault();
    submitRun(form, { api, status, fetchRun });
  });
  return (aircraft) => fillConfigurations(form, aircraft, configurations);
}
