// The 6-DOF panel's two tables: the spin metrics of a simulation, one sim-phase
// row per phase, and a test card's verdict, one card-check row per check.
import { fmt } from '../ui/format.js';

const range = (o, digits = 1) => `${fmt(o.mean, digits)} [${fmt(o.min, digits)}, ${fmt(o.max, digits)}]`;

// rows: [{cells (texts), data (the row's data-* attributes)}]. The Trainer tab's
// verdict is such a table too.
export function table(head, rows, rowTestid) {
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

// A phase's time outside the data, and "beyond data" when that is over half of it.
const outsideCell = (p) => (p.outside_s === undefined ? fmt(null) : `${fmt(p.outside_s, 1)}${p.beyond_data ? ' beyond data' : ''}`);

const STOPS = {
  duration: 'ran its duration', diverged: 'diverged', outside_data: 'stopped at the edge of the data',
  ground: 'stopped at the ground', cancelled: 'was cancelled',
};

// Why the run ended and where it left the data: the metrics' stopped and envelope.
function envelopeText(m) {
  if (!m.envelope) return 'Not tracked whether it left the aerodynamic data (stored before it was).';
  const stop = m.stopped_outside
    ? `${STOPS[m.stopped] ?? m.stopped} (${m.stopped_outside.table}, ${m.stopped_outside.variable} ${fmt(m.stopped_outside.value, 3)})`
    : STOPS[m.stopped] ?? m.stopped;
  const e = m.envelope;
  if (e.first_exit_s === null) return `It ${stop}; inside the aerodynamic data throughout.`;
  // Table by table, in the order they were first left.
  const byTable = new Map();
  for (const x of e.excursions) {
    const what = `${x.variable} [${fmt(x.range[0], 3)}, ${fmt(x.range[1], 3)}] to ${fmt(x.worst, 3)} for ${fmt(x.outside_s, 1)} s`;
    byTable.set(x.table, [...(byTable.get(x.table) ?? []), what]);
  }
  const left = [...byTable].map(([table, whats]) => `${table}: ${whats.join(', ')}`);
  return `It ${stop}; outside the aerodynamic data ${fmt(e.outside_s, 1)} s from ${fmt(e.first_exit_s, 1)} s — ${left.join('; ')}.`;
}

// The metrics (GET /simulations/{id} of a completed one): a summary line, the
// envelope line and the table.
export function metricsView(metrics) {
  const head = ['Phase', 'From–to (s)', 'Turns', 's / turn', 'm / turn', 'Turn rate (deg/s)', 'α mean [min, max] (deg)',
    'β mean [min, max] (deg)', 'θ mean [min, max] (deg)', 'φ amplitude (deg)', 'V mean [min, max] (m/s)',
    'Outside data (s)'];
  const rows = metrics.phases.map((p) => ({
    data: { phase: p.name, beyondData: String(p.beyond_data ?? false) },
    cells: [p.name, `${fmt(p.start_s, 1)}–${fmt(p.end_s, 1)}`, fmt(p.turns), fmt(p.seconds_per_turn),
      fmt(p.height_loss_per_turn_m, 1), fmt(p.turn_rate_deg_s, 1), range(p.alpha_deg), range(p.beta_deg),
      range(p.theta_deg), fmt(p.phi_deg.amplitude, 1), range(p.velocity_m_s), outsideCell(p)],
  }));
  const summary = document.createElement('p');
  summary.textContent = metrics.turns_to_recover === null
    ? `Spin: ${metrics.kind}; no recovery measured.`
    : `Spin: ${metrics.kind}; recovered at ${fmt(metrics.recovered_at_s, 1)} s, ${fmt(metrics.turns_to_recover)} turns, ` +
      `${fmt(metrics.height_to_recover_m, 0)} m and ${fmt(metrics.seconds_to_recover, 1)} s after the recovery input.`;
  const envelope = document.createElement('p');
  envelope.dataset.testid = 'sim-envelope';
  envelope.textContent = envelopeText(metrics);
  return [summary, envelope, table(head, rows, 'sim-phase')];
}

// A check's range as the card gave it: both ends, or the one it has.
function bounds(min, max) {
  if (min !== null && max !== null) return `${min} to ${max}`;
  return min !== null ? `≥ ${min}` : `≤ ${max}`;
}

// A card's result (POST …/card): a summary line and the table of checks.
export function cardView(result) {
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
