// The runs panel: the list of runs with live progress, and for operators (and
// admins) the start form and the abort / resume buttons. An engineer gets the
// list only: the controls are not rendered at all, not merely hidden.
import { clearErrors, placeError } from './api.js';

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

const NO_RUNS = 'No runs yet.';
const ABORTABLE = new Set(['queued', 'running']);
const RESUMABLE = new Set(['aborted', 'interrupted', 'failed']);

export function mountRuns(root, { api, events, role }) {
  const operator = role === 'operator' || role === 'admin';
  const status = root.querySelector('[data-testid=runs-status]');
  const tbody = root.querySelector('[data-testid=runs-table] tbody');
  const rowTemplate = document.getElementById('run-row-template');
  const actionsTemplate = document.getElementById('run-actions-template');
  const configurations = new Map(); // id → {name, aircraft}
  const runs = new Map(); // id → the latest run record
  const rows = new Map(); // id → <tr>
  if (!operator) root.querySelector('[data-slot=actions-head]').remove();

  function setProgress(tr, done, total) {
    tr.querySelector('[data-testid=run-progress]').textContent = `${done} / ${total}`;
    const bar = tr.querySelector('progress');
    bar.max = Math.max(1, total);
    bar.value = done;
  }

  function rowFor(id) {
    let tr = rows.get(id);
    if (tr) return tr;
    tr = rowTemplate.content.firstElementChild.cloneNode(true);
    const actions = tr.querySelector('[data-cell=actions]');
    if (operator) {
      actions.append(actionsTemplate.content.cloneNode(true));
      actions.querySelector('[data-testid=run-abort]').addEventListener('click', () => act(id, 'abort'));
      actions.querySelector('[data-testid=run-resume]').addEventListener('click', () => act(id, 'resume'));
    } else {
      actions.remove();
    }
    // Newest first: before the first row of a smaller id.
    const after = [...rows.keys()].filter((k) => k < id).sort((a, b) => b - a)[0];
    tbody.insertBefore(tr, after === undefined ? null : rows.get(after));
    rows.set(id, tr);
    return tr;
  }

  function render(run) {
    if (status.textContent === NO_RUNS) status.textContent = '';
    runs.set(run.id, run);
    const tr = rowFor(run.id);
    tr.dataset.runId = run.id;
    tr.dataset.state = run.state;
    const cell = (name, text) => {
      tr.querySelector(`[data-cell=${name}]`).textContent = text;
    };
    cell('id', run.id);
    const c = configurations.get(run.configuration_id);
    cell('configuration', c?.name ?? `configuration ${run.configuration_id}`);
    tr.querySelector('[data-cell=configuration]').title = c?.aircraft ?? '';
    cell('kind', run.kind === 'tare' ? 'tare' : 'wind on');
    cell('state', run.state);
    const { de_deg, da_deg, dr_deg } = run.controls;
    cell('controls', `${de_deg} / ${da_deg} / ${dr_deg}`);
    cell('dataset', run.dataset_id ?? '—');
    cell('message', run.message ?? '');
    setProgress(tr, run.points_done, run.points_total);
    if (operator) {
      tr.querySelector('[data-testid=run-abort]').disabled = !ABORTABLE.has(run.state);
      tr.querySelector('[data-testid=run-resume]').disabled =
        !(RESUMABLE.has(run.state) && run.points_done < run.points_total);
    }
  }

  // Which state of a run is the latest: the event stream is in order, and a read
  // of one run says the id of the last event it already reflects (events_after).
  // An answer to abort or resume may be older than the events that passed it,
  // so the run is read again rather than shown from that answer.
  const versions = new Map(); // run id → last event id reflected on the page
  function newer(id, version) {
    if (version < (versions.get(id) ?? -1)) return false;
    versions.set(id, version);
    return true;
  }

  const reading = new Set(); // runs being read: a burst of points asks once
  async function fetchRun(id) {
    if (reading.has(id)) return;
    reading.add(id);
    try {
      const run = await api.get(`/api/v1/runs/${id}`);
      if (newer(id, run.events_after)) render(run);
    } catch (e) {
      status.textContent = `run ${id}: ${e.message}`;
    } finally {
      reading.delete(id);
    }
  }

  function onRun(run, _arrivedAt, { id }) {
    if (newer(run.id, Number(id))) render(run);
  }

  function onPoint(p, _arrivedAt, { id }) {
    const run = runs.get(p.run_id);
    if (!run) return fetchRun(p.run_id);
    if (!newer(p.run_id, Number(id))) return;
    run.points_done = p.points_done;
    run.points_total = p.points_total;
    setProgress(rows.get(p.run_id), p.points_done, p.points_total);
  }

  async function act(id, what) {
    const tr = rows.get(id);
    const buttons = tr.querySelectorAll('[data-cell=actions] button');
    for (const b of buttons) b.disabled = true;
    try {
      await api.post(`/api/v1/runs/${id}/${what}`);
      status.textContent = `run ${id}: ${what === 'abort' ? 'aborted' : 'queued again'}`;
    } catch (e) {
      status.textContent = `run ${id} could not be ${what === 'abort' ? 'aborted' : 'resumed'}: ${e.message}`;
    }
    await fetchRun(id);
  }

  // Events that come while the list is loading wait for it, then apply in order
  // over it: the list is never older than what is shown, whatever arrives first.
  let loading = 0;
  let waiting = [];
  const apply = (fn) => (...args) => (loading > 0 ? waiting.push(() => fn(...args)) : fn(...args));
  events.on('run', apply(onRun));
  events.on('point', apply(onPoint));

  async function loadRuns() {
    loading++;
    try {
      const { runs: list } = await api.get('/api/v1/runs');
      for (const run of list) render(run);
      if (list.length === 0) status.textContent = NO_RUNS;
    } catch (e) {
      status.textContent = `The runs could not be listed: ${e.message}`;
    } finally {
      if (--loading === 0) {
        const replay = waiting;
        waiting = [];
        for (const fn of replay) fn();
      }
    }
  }

  async function loadConfigurations() {
    const { aircraft } = await api.get('/api/v1/aircraft');
    const details = await Promise.all(aircraft.map((a) => api.get(`/api/v1/aircraft/${a.id}`)));
    for (const a of details) {
      for (const c of a.configurations) configurations.set(c.id, { name: c.name, aircraft: a.name });
    }
    return details;
  }

  // The form is there as soon as the panel is (a test or a user finds it at once);
  // its configurations come when read.
  const fillConfigurations = operator ? mountControls(root.querySelector('[data-slot=run-controls]')) : () => {};
  const ready = loadConfigurations()
    .then(fillConfigurations)
    .catch((e) => {
      status.textContent = `The configurations could not be read: ${e.message}`;
    })
    .then(() => {
      for (const run of runs.values()) render(run);
    });
  // Now, and at every (re)connection of the stream: what changed while it was down
  // (or before it was up) is not in it.
  ready.then(loadRuns);
  events.on('open', () => {
    // A restarted rotaryd numbers its events from 1 again.
    versions.clear();
    ready.then(loadRuns);
  });

  function mountControls(slot) {
    slot.append(document.getElementById('run-controls-template').content.cloneNode(true));
    const form = slot.querySelector('form');
    const f = form.elements;

    const presetSelect = form.querySelector('[data-testid=run-preset]');
    presetSelect.append(new Option('custom', ''));
    presets.forEach((p, i) => presetSelect.append(new Option(p.name, String(i))));
    const axes = [f['matrix.alpha_deg'], f['matrix.beta_deg'], f['matrix.omega_b_2v']];
    const size = form.querySelector('[data-testid=run-matrix-size]');

    function showSize() {
      const { body, errors } = runRequest(values());
      const broken = errors.filter((e) => e.field.startsWith('matrix'));
      const m = body.matrix;
      size.textContent = broken.length
        ? broken.map((e) => e.detail).join('; ')
        : `${m.alpha_deg.length} α × ${m.beta_deg.length} β × ${m.omega_b_2v.length} Ω̄ = ${matrixSize(m)} test points ` +
          '+ 1 zero reading';
      const i = presets.findIndex((p) => p.alpha === axes[0].value && p.beta === axes[1].value && p.rate === axes[2].value);
      presetSelect.value = i < 0 ? '' : String(i);
    }
    presetSelect.addEventListener('change', () => {
      const p = presets[Number(presetSelect.value)];
      if (!p) return;
      [axes[0].value, axes[1].value, axes[2].value] = [p.alpha, p.beta, p.rate];
      clearErrors(form);
      showSize();
    });
    for (const input of axes) input.addEventListener('input', showSize);
    const quick = presets.find((p) => p.name === 'quick check');
    [axes[0].value, axes[1].value, axes[2].value] = [quick.alpha, quick.beta, quick.rate];
    showSize();

    function values() {
      const names = ['configuration_id', 'kind', 'controls.de_deg', 'controls.da_deg', 'controls.dr_deg',
        'matrix.alpha_deg', 'matrix.beta_deg', 'matrix.omega_b_2v', 'revolutions', 'sample_rate_hz', 'pace'];
      return Object.fromEntries(names.map((n) => [n.split('.').pop(), f[n].value]));
    }

    form.addEventListener('submit', async (e) => {
      e.preventDefault();
      clearErrors(form);
      const { body, errors } = runRequest(values());
      for (const err of errors) placeError(form, err);
      if (errors.length) {
        form.querySelector('[aria-invalid=true]')?.focus();
        return;
      }
      const button = form.querySelector('[data-testid=run-start]');
      button.disabled = true;
      try {
        const queued = await api.post('/api/v1/runs', body);
        status.textContent = `Run ${queued.id} ${queued.state}.`;
        await fetchRun(queued.id);
      } catch (err) {
        placeError(form, err);
        form.querySelector('[aria-invalid=true]')?.focus();
      } finally {
        button.disabled = false;
      }
    });

    return (aircraft) => {
      for (const a of aircraft) {
        const group = document.createElement('optgroup');
        group.label = a.name;
        for (const c of a.configurations) {
          const components = c.components.length ? ` (${c.components.join(', ')})` : '';
          group.append(new Option(`${c.name}${components}`, c.id));
        }
        f.configuration_id.append(group);
      }
      if (configurations.size === 0) {
        placeError(form, {
          field: 'configuration_id',
          detail: 'No configuration yet: add one to an aircraft (rotaryctl configuration add) and reload.',
        });
      }
    };
  }
}
