// The 6-DOF panel's two tables: the spin metrics of a simulation, one sim-phase
// row per phase, and a test card's verdict, one card-check row per check.
import { fmt } from '../ui/format.js';

const range = (o, digits = 1) => `${fmt(o.mean, digits)} [${fmt(o.min, digits)}, ${fmt(o.max, digits)}]`;

// rows: [{cells (texts), data (the row's data-* attributes)}].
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

// The metrics (GET /simulations/{id} of a completed one): a summary line and the table.
export function metricsView(metrics) {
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
