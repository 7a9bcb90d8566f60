// The 6-DOF panel: start a simulation (engineers and admins; an operator sees the
// results only), follow it on `simulation` events, then its spin metrics, its
// time history against time and a spin test card checked against it.
import uPlot from 'uplot';
import { clearErrors, placeError } from './api.js';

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
  if (v.controls.trim() !== '') {
    try {
      body.controls = controlKnots(v.controls);
    } catch (e) {
      errors.push({ field: 'controls', detail: `controls: ${e.message}` });
    }
  }
  return { body, errors };
}

// {columns, rows} of GET …/history?format=json as one array per column.
export function historyColumns(history) {
  const out = {};
  history.columns.forEach((name, k) => {
    out[name] = history.rows.map((row) => row[k]);
  });
  return out;
}

const COLORS = ['#1f5fbf', '#c0392b', '#27864a', '#8e44ad', '#b9770e'];

// The three figures: x is time; each y series names its history column, its
// label (with unit) and its scale; every scale has an axis saying its unit.
const FIGURES = [
  {
    testid: 'sim-fig-alpha',
    axes: [{ scale: 'deg', label: 'angle (deg)' }],
    series: [
      { column: 'alpha_deg', label: 'α (deg)', scale: 'deg' },
      { column: 'beta_deg', label: 'β (deg)', scale: 'deg' },
    ],
  },
  {
    testid: 'sim-fig-rates',
    axes: [
      { scale: 'rad/s', label: 'body rate (rad/s)' },
      { scale: 'nd', label: 'Ω̄ = Ωb/2V (–)', side: 1 },
    ],
    series: [
      { column: 'p_rad_s', label: 'p (rad/s)', scale: 'rad/s' },
      { column: 'q_rad_s', label: 'q (rad/s)', scale: 'rad/s' },
      { column: 'r_rad_s', label: 'r (rad/s)', scale: 'rad/s' },
      { column: 'omega_b_2v', label: 'Ω̄ (–)', scale: 'nd' },
    ],
  },
  {
    testid: 'sim-fig-altitude',
    axes: [
      { scale: 'm', label: 'altitude (m)' },
      { scale: 'deg', label: 'attitude (deg)', side: 1 },
    ],
    series: [
      { column: 'altitude_m', label: 'h (m)', scale: 'm' },
      { column: 'theta_deg', label: 'θ (deg)', scale: 'deg' },
      { column: 'phi_deg', label: 'φ (deg)', scale: 'deg' },
    ],
  },
];

const PLOT_HEIGHT = 260;

// A uPlot over a container that follows the container's width (a hidden panel
// has none: the plot is sized when it is shown).
function timePlot(container, spec) {
  const labels = ['t (s)', ...spec.series.map((s) => s.label)];
  const opts = {
    height: PLOT_HEIGHT,
    scales: { x: { time: false } },
    axes: [
      { label: 't (s)' },
      ...spec.axes.map((a) => ({ scale: a.scale, label: a.label, side: a.side ?? 3, grid: { show: !a.side } })),
    ],
    series: [
      { label: 't (s)' },
      ...spec.series.map((s, i) => ({ label: s.label, scale: s.scale, stroke: COLORS[i], width: 1.5 })),
    ],
  };
  let plot = null;
  let redraws = 0;
  new ResizeObserver(() => {
    if (plot && container.clientWidth > 0) plot.setSize({ width: container.clientWidth, height: PLOT_HEIGHT });
  }).observe(container);
  container.dataset.series = JSON.stringify(labels);
  container.dataset.points = '0';
  container.dataset.redraws = '0';
  return (columns) => {
    const data = [columns.t_s, ...spec.series.map((s) => columns[s.column] ?? [])];
    if (plot) plot.setData(data);
    else plot = new uPlot({ ...opts, width: Math.max(300, container.clientWidth) }, data, container);
    const points = data.slice(1).reduce((n, ys) => n + ys.filter((y) => y !== null).length, 0);
    container.dataset.points = String(points);
    container.dataset.redraws = String(++redraws);
  };
}

const fmt = (v, digits = 2) => (v === null || v === undefined ? '—' : Number(v).toFixed(digits));
const range = (o, digits = 1) => `${fmt(o.mean, digits)} [${fmt(o.min, digits)}, ${fmt(o.max, digits)}]`;

function table(head, rows, rowTestid) {
  const t = document.createElement('table');
  const tr = t.createTHead().insertRow();
  for (const h of head) {
    const th = document.createElement('th');
    th.scope = 'col';
    th.textContent = h;
    tr.append(th);
  }
  const body = t.createTBody();
  for (const { cells, data } of rows) {
    const r = body.insertRow();
    r.dataset.testid = rowTestid;
    Object.assign(r.dataset, data);
    for (const c of cells) r.insertCell().textContent = c;
  }
  return t;
}

function metricsView(metrics) {
  const head = ['Phase', 'From–to (s)', 'Turns', 's / turn', 'm / turn', 'Turn rate (deg/s)', 'α mean [min, max] (deg)',
    'β mean [min, max] (deg)', 'θ mean [min, max] (deg)', 'φ amplitude (deg)', 'V mean [min, max] (m/s)'];
  const rows = metrics.phases.map((p) => ({
    data: { phase: p.name },
    cells: [p.name, `${fmt(p.start_s, 1)}–${fmt(p.end_s, 1)}`, fmt(p.turns), fmt(p.seconds_per_turn),
      fmt(p.height_loss_per_turn_m, 1), fmt(p.turn_rate_deg_s, 1), range(p.alpha_deg), range(p.beta_deg),
      range(p.theta_deg), fmt(p.phi_deg.amplitude, 1), range(p.velocity_m_s)],
  }));
  const summary = document.createElement('p');
  summary.textContent = metrics.turns_to_recover === null
    ? `Spin: ${metrics.kind}; no recovery measured.`
    : `Spin: ${metrics.kind}; recovered at ${fmt(metrics.recovered_at_s, 1)} s, ${fmt(metrics.turns_to_recover)} turns, ` +
      `${fmt(metrics.height_to_recover_m, 0)} m and ${fmt(metrics.seconds_to_recover, 1)} s after the recovery input.`;
  return [summary, table(head, rows, 'sim-phase')];
}

// A check's range as the card gave it: both ends, or the one it has.
function bounds(min, max) {
  if (min !== null && max !== null) return `${min} to ${max}`;
  return min !== null ? `≥ ${min}` : `≤ ${max}`;
}

function cardView(result) {
  const summary = document.createElement('p');
  summary.textContent = `${result.name}: ${result.checks_passed} passed, ${result.checks_failed} failed — ` +
    (result.passed ? 'PASS' : 'FAIL');
  const rows = [];
  for (const item of result.items) {
    for (const c of item.checks) {
      const expected = c.equals ?? bounds(c.min, c.max);
      const measured = typeof c.measured === 'string' ? c.measured : fmt(c.measured, 3);
      rows.push({
        data: { passed: String(c.passed), item: item.id, quantity: c.quantity },
        cells: [`${item.id} ${item.test_item}`, item.phase, c.quantity, expected, measured,
          c.passed ? 'pass' : `FAIL: ${c.why}`],
      });
    }
  }
  return [summary, table(['Item', 'Phase', 'Quantity', 'Expected', 'Measured', 'Result'], rows, 'card-check')];
}

const FINISHED = new Set(['completed', 'failed']);

export function mountSimulations(root, { api, events, role }) {
  const canStart = role === 'engineer' || role === 'admin';
  const q = (testid) => root.querySelector(`[data-testid=${testid}]`);
  const status = q('sim-status');
  const select = q('sim-select');
  const metricsBox = q('sim-metrics');
  const cardInput = q('sim-card-file');
  const cardBox = q('sim-card-result');
  const plots = FIGURES.map((spec) => timePlot(q(spec.testid), spec));
  const simulations = new Map(); // id → the latest record (state, metrics when read)
  let shown = null; // id whose results are on the page
  let loadedFor = null; // id whose results are loaded (or loading)

  function label(s) {
    const kind = s.metrics?.kind ?? s.kind;
    return `Simulation ${s.id}: ${s.state}${kind ? `, ${kind} spin` : ''}`;
  }

  function remember(s) {
    const known = simulations.get(s.id) ?? {};
    const merged = { ...known, ...s };
    simulations.set(s.id, merged);
    let option = [...select.options].find((o) => o.value === String(s.id));
    if (!option) {
      option = new Option('', s.id);
      const before = [...select.options].find((o) => Number(o.value) < s.id);
      select.add(option, before ?? null);
    }
    option.textContent = label(merged);
    return merged;
  }

  function describe(s) {
    if (s.state === 'failed') return `Simulation ${s.id} failed: ${s.error ?? 'no reason given'}`;
    if (s.state === 'completed') return `Simulation ${s.id} completed: ${s.rows} rows.`;
    return `Simulation ${s.id}: ${s.state}…`;
  }

  function clearResults() {
    loadedFor = null;
    metricsBox.replaceChildren();
    cardBox.replaceChildren();
    delete cardBox.dataset.passed;
    cardInput.disabled = true;
    for (const draw of plots) draw({ t_s: [] });
  }

  // Answers can come back out of order (a state read, then the `completed` event's
  // read): only the latest call may change the page.
  let latest = 0;
  async function show(id) {
    const ticket = ++latest;
    shown = id;
    select.value = String(id);
    const s = remember(await api.get(`/api/v1/simulations/${id}`));
    if (ticket !== latest) return;
    status.textContent = describe(s);
    if (s.state !== 'completed') {
      clearResults();
      return;
    }
    if (loadedFor === id) return;
    clearResults();
    loadedFor = id;
    try {
      metricsBox.replaceChildren(...metricsView(s.metrics));
      cardInput.disabled = false;
      const columns = historyColumns(await api.get(`/api/v1/simulations/${id}/history?format=json`));
      if (ticket === latest) for (const draw of plots) draw(columns);
    } catch (e) {
      loadedFor = null;
      throw e;
    }
  }

  const showing = (id) =>
    show(id).catch((e) => {
      status.textContent = `Simulation ${id} could not be read: ${e.message}`;
    });

  async function loadList() {
    try {
      const { simulations: list } = await api.get('/api/v1/simulations');
      for (const s of list) remember(s);
      if (shown === null && list.length > 0) await showing(list[0].id);
      else if (shown !== null && !FINISHED.has(simulations.get(shown)?.state)) await showing(shown);
      if (list.length === 0) status.textContent = 'No simulations yet.';
    } catch (e) {
      status.textContent = `The simulations could not be listed: ${e.message}`;
    }
  }

  select.addEventListener('change', () => showing(Number(select.value)));
  events.on('simulation', (e) => {
    remember(e);
    if (e.id === shown) {
      status.textContent = describe(simulations.get(e.id));
      if (FINISHED.has(e.state)) showing(e.id);
    }
  });
  events.on('open', loadList);
  loadList();

  cardInput.addEventListener('change', async () => {
    const file = cardInput.files[0];
    const id = shown;
    if (!file || id === null) return;
    // The verdict shown is the previous card's: gone while this one is checked.
    delete cardBox.dataset.passed;
    cardBox.textContent = `Checking ${file.name} against simulation ${id}…`;
    try {
      const result = await api.postText(`/api/v1/simulations/${id}/card`, await file.text(), 'application/json');
      cardBox.replaceChildren(...cardView(result));
      cardBox.dataset.passed = String(result.passed);
    } catch (e) {
      delete cardBox.dataset.passed;
      cardBox.textContent = `${file.name} was not checked: ${e.message}`;
    } finally {
      cardInput.value = '';
    }
  });

  if (canStart) mountForm(root.querySelector('[data-slot=sim-form]'));

  function mountForm(slot) {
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

    async function fillAircraft() {
      const id = f.aircraft_id.value;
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
        // Without forced-oscillation damping the tunnel's rotary data alone let the
        // GTM tumble within seconds: every table is chosen unless taken out.
        for (const t of tables) {
          f['aero.oscillation_table_ids'].add(new Option(`${t.name} (${t.rate}: ${t.outputs.join(', ')})`, t.id, true, true));
        }
      } catch (e) {
        placeError(form, { field: 'aircraft_id', detail: `aircraft ${id} could not be read: ${e.message}` });
      }
    }
    f.aircraft_id.addEventListener('change', () => {
      clearErrors(form);
      fillAircraft();
    });
    api.get('/api/v1/aircraft').then(({ aircraft }) => {
      for (const a of aircraft) f.aircraft_id.add(new Option(a.name, a.id));
      if (aircraft.length === 0) placeError(form, { field: 'aircraft_id', detail: 'No aircraft yet: load one first.' });
      return fillAircraft();
    }).catch((e) => placeError(form, { field: 'aircraft_id', detail: `The aircraft could not be listed: ${e.message}` }));

    form.addEventListener('submit', async (e) => {
      e.preventDefault();
      clearErrors(form);
      const values = {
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
      };
      const { body, errors } = simulationRequest(values);
      for (const err of errors) placeError(form, err);
      if (errors.length) {
        form.querySelector('[aria-invalid=true]')?.focus();
        return;
      }
      const button = form.querySelector('[data-testid=sim-start]');
      button.disabled = true;
      try {
        const queued = await api.post('/api/v1/simulations', body);
        remember(queued);
        await showing(queued.id);
      } catch (err) {
        placeError(form, err);
        form.querySelector('[aria-invalid=true]')?.focus();
      } finally {
        button.disabled = false;
      }
    });
  }
}
