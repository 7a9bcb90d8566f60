// The 6-DOF panel: start a simulation (engineers and admins; an operator sees the
// results only), follow it on `simulation` events, then its spin metrics, its
// time history against time and a spin test card checked against it.
import uPlot from 'uplot';
import { mountSimulationForm } from './form.js';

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

const label = (s) => {
  const kind = s.metrics?.kind ?? s.kind;
  return `Simulation ${s.id}: ${s.state}${kind ? `, ${kind} spin` : ''}`;
};

function describe(s) {
  if (s.state === 'failed') return `Simulation ${s.id} failed: ${s.error ?? 'no reason given'}`;
  if (s.state === 'completed') return `Simulation ${s.id} completed: ${s.rows} rows.`;
  return `Simulation ${s.id}: ${s.state}…`;
}

// The simulations known to the page, newest first in `select`: remember(s) merges
// what an answer or an event says of one and relabels its option.
function simulationList(select) {
  const known = new Map(); // id → the latest record (state, metrics when read)
  return {
    get: (id) => known.get(id),
    remember(s) {
      const merged = { ...(known.get(s.id) ?? {}), ...s };
      known.set(s.id, merged);
      let option = [...select.options].find((o) => o.value === String(s.id));
      if (!option) {
        option = new Option('', s.id);
        const before = [...select.options].find((o) => Number(o.value) < s.id);
        select.add(option, before ?? null);
      }
      option.textContent = label(merged);
      return merged;
    },
  };
}

// A test card file checked against the shown simulation (POST …/card).
function watchCardChecks(api, cardInput, cardBox, shownId) {
  cardInput.addEventListener('change', async () => {
    const file = cardInput.files[0];
    const id = shownId();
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
}

// One simulation's results on the page: show(id) reads its state, and once it is
// completed its metrics and history. Answers can come back out of order (a state
// read, then the `completed` event's read): only the latest call may change the page.
function resultsView({ api, q, list }) {
  const status = q('sim-status');
  const metricsBox = q('sim-metrics');
  const cardInput = q('sim-card-file');
  const cardBox = q('sim-card-result');
  const plots = FIGURES.map((spec) => timePlot(q(spec.testid), spec));
  let loadedFor = null; // id whose results are loaded (or loading)
  let latest = 0;

  function clear() {
    loadedFor = null;
    metricsBox.replaceChildren();
    cardBox.replaceChildren();
    delete cardBox.dataset.passed;
    cardInput.disabled = true;
    for (const draw of plots) draw({ t_s: [] });
  }

  async function show(id) {
    const ticket = ++latest;
    q('sim-select').value = String(id);
    const s = list.remember(await api.get(`/api/v1/simulations/${id}`));
    if (ticket !== latest) return;
    status.textContent = describe(s);
    if (s.state !== 'completed') return clear();
    if (loadedFor === id) return;
    clear();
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
  return { show, status };
}

export function mountSimulations(root, { api, events, role }) {
  const canStart = role === 'engineer' || role === 'admin';
  const q = (testid) => root.querySelector(`[data-testid=${testid}]`);
  const select = q('sim-select');
  const list = simulationList(select);
  const results = resultsView({ api, q, list });
  const { status } = results;
  let shown = null; // id whose results are on the page

  const showing = (id) => {
    shown = id;
    return results.show(id).catch((e) => {
      status.textContent = `Simulation ${id} could not be read: ${e.message}`;
    });
  };

  async function loadList() {
    try {
      const { simulations: all } = await api.get('/api/v1/simulations');
      for (const s of all) list.remember(s);
      if (shown === null && all.length > 0) await showing(all[0].id);
      else if (shown !== null && !FINISHED.has(list.get(shown)?.state)) await showing(shown);
      if (all.length === 0) status.textContent = 'No simulations yet.';
    } catch (e) {
      status.textContent = `The simulations could not be listed: ${e.message}`;
    }
  }

  select.addEventListener('change', () => showing(Number(select.value)));
  events.on('simulation', (e) => {
    list.remember(e);
    if (e.id === shown) {
      status.textContent = describe(list.get(e.id));
      if (FINISHED.has(e.state)) showing(e.id);
    }
  });
  events.on('open', loadList);
  loadList();
  watchCardChecks(api, q('sim-card-file'), q('sim-card-result'), () => shown);

  if (canStart) mountSimulationForm(root.querySelector('[data-slot=sim-form]'), { api, remember: list.remember, showing });
}
