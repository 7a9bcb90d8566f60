// The predicted modes, one row each: what the spin would be (seed 000 Eqs. 1–2 at
// the equilibrium), the row's attributes carrying the exact values for tests.
import { el } from '../ui/dom.js';
import { fmt } from '../ui/format.js';

const columns = [
  ['direction', (m) => m.direction],
  ['stable', (m) => (m.stable ? 'stable' : 'unstable')],
  ['α deg', (m) => fmt(m.alpha_deg, 1)],
  ['β deg', (m) => fmt(m.beta_deg, 1)],
  ['Ω̄', (m) => fmt(m.omega_b_2v, 3)],
  ['V m/s', (m) => fmt(m.velocity_m_s, 1)],
  ['rate rpm', (m) => fmt(m.rate_rpm, 1)],
  ['radius m', (m) => fmt(m.radius_m, 2)],
  ['s per turn', (m) => fmt(m.turn_period_s, 2)],
  ['m per turn', (m) => fmt(m.height_loss_per_turn_m, 1)],
];

export function createModesTable() {
  const body = el('tbody');
  const caption = el('caption');
  const table = el(
    'table',
    { class: 'dv-table', 'data-testid': 'modes-table' },
    caption,
    el('thead', {}, el('tr', {}, ...columns.map(([name]) => el('th', { scope: 'col' }, name)))),
    body,
  );
  let shown = '';
  return {
    root: table,
    // `source` says where the modes come from: "stored, 4347 points", "inline mass case".
    show(modes, source) {
      // The same modes come with the event and again with the fetched prediction.
      const key = JSON.stringify([source, modes]);
      if (key === shown) return;
      shown = key;
      caption.textContent = modes.length
        ? `Predicted modes (${source})`
        : `No spin equilibrium predicted (${source})`;
      body.replaceChildren(
        ...modes.map((m) =>
          el(
            'tr',
            {
              'data-testid': 'mode-row',
              'data-direction': m.direction,
              'data-stable': String(m.stable),
              'data-alpha-deg': m.alpha_deg,
              'data-omega-b-2v': m.omega_b_2v,
              class: m.stable ? 'dv-stable' : 'dv-unstable',
            },
            ...columns.map(([, cell]) => el('td', {}, cell(m))),
          ),
        ),
      );
    },
  };
}
