// A trainer session's card verdict (GET /trainer-sessions/{id}'s `verdict`):
// every item of the card flown on the chosen item's flight, each check with its
// range and what the flight measured — the 6-DOF panel's card table, one
// verdict-check row per check.
import { table } from '../simulations/tables.js';
import { fmt } from '../ui/format.js';
import { expectedText } from './request.js';

const measuredText = (m) => (typeof m === 'string' ? m : fmt(m, 3));

// verdict: {passed, items: [{item, passed, checks: [{quantity, min, max, measured, passed}]}]}
// (docs/TRAINER_SESSIONS.md); rotaryd answers POST …/card's form, items with `id`
// and `test_item` and a failed check's `why`: both are read. card: the card's
// JSON, for the items' names where the verdict has none (optional).
const itemId = (it) => String(it.item ?? it.id);

export function verdictView(verdict, card = null) {
  const name = (it) => it.test_item ?? card?.items?.find((c) => String(c.id) === itemId(it))?.test_item ?? '';
  const checks = verdict.items.flatMap((it) => it.checks);
  const passed = checks.filter((c) => c.passed).length;
  const summary = document.createElement('p');
  summary.textContent = `${verdict.items.length} item${verdict.items.length === 1 ? '' : 's'} of this flight: ` +
    `${passed} check${passed === 1 ? '' : 's'} passed, ${checks.length - passed} failed — ${verdict.passed ? 'PASS' : 'FAIL'}`;
  const rows = verdict.items.flatMap((it) => it.checks.map((c) => ({
    data: { item: itemId(it), quantity: c.quantity, passed: String(c.passed) },
    cells: [`${itemId(it)} ${name(it)}`.trim(), c.quantity, expectedText(c), measuredText(c.measured),
      c.passed ? 'pass' : `FAIL${c.why ? `: ${c.why}` : ''}`],
  })));
  return [summary, table(['Item', 'Quantity', 'Expected', 'Measured', 'Result'], rows, 'verdict-check')];
}
