// Recovery across the datasets of one configuration: is a spin predicted with
// pro-spin, neutral and recovery controls, the verdict, and below the spin α the
// sign of Cn with recovery controls (damping or autorotative).
import { el } from '../ui/dom.js';
import { MISSING, describeError, fmt } from '../ui/format.js';
import { coalesced } from '../coalesced.js';

const roles = [
  ['pro_spin', 'pro-spin'],
  ['neutral', 'neutral'],
  ['recovery', 'recovery'],
];

const controlsText = (c) => `δe ${fmt(c.de_deg, 0)}° δa ${fmt(c.da_deg, 0)}° δr ${fmt(c.dr_deg, 0)}°`;

function spinText(entry) {
  if (!entry) return 'no dataset';
  if (!entry.spin) return 'none';
  return entry.modes.map((m) => `spin at α ${fmt(m.alpha_deg, 1)}°, Ω̄ ${fmt(m.omega_b_2v, 3)}`).join('; ');
}

function cnMap(d) {
  if (!d.recovery_cn_map.length) return null;
  return el(
    'details',
    {},
    el('summary', {}, `Cn with recovery controls below α ${fmt(d.pro_spin_alpha_deg, 1)}°`),
    el(
      'ul',
      {},
      ...d.recovery_cn_map.map((row) =>
        el(
          'li',
          {},
          `α ${fmt(row.alpha_deg, 1)}° (β ${fmt(row.beta_deg, 1)}°): ` +
            row.points.map((p) => `Ω̄ ${fmt(p.omega_b_2v, 2)} ${p.effect}`).join(', '),
        ),
      ),
    ),
  );
}

function direction(d) {
  return el(
    'div',
    { class: 'dv-recovery-direction' },
    el(
      'p',
      { 'data-testid': 'recovery-verdict', 'data-direction': d.direction, 'data-verdict': d.verdict, class: 'dv-verdict' },
      `${d.direction} spin: ${d.verdict}`,
    ),
    el(
      'table',
      { class: 'dv-table' },
      el('thead', {}, el('tr', {}, ...['controls', 'dataset', 'setting', 'steady spin'].map((h) => el('th', {}, h)))),
      el(
        'tbody',
        {},
        ...roles.map(([key, name]) => {
          const entry = d.controls[key];
          return el(
            'tr',
            {
              'data-testid': 'recovery-row',
              'data-direction': d.direction,
              'data-role': key,
              'data-spin': entry ? String(entry.spin) : 'unknown',
            },
            el('td', {}, name),
            el('td', {}, entry ? `#${entry.dataset_id}` : MISSING),
            el('td', {}, entry ? controlsText(entry.controls) : MISSING),
            el('td', {}, spinText(entry)),
          );
        }),
      ),
    ),
    cnMap(d),
  );
}

// During a run predictions come several a second; the verdict is read again at
// most every 2 s (each read costs the server a prediction lookup per setting).
const refreshMs = 2000;

export function createRecoveryPanel({ api }) {
  const title = el('h3', {}, 'Recovery');
  const body = el('div');
  const message = el('p', { class: 'dv-message', role: 'status' });
  const root = el('section', { class: 'dv-panel', 'data-testid': 'recovery-panel' }, title, body, message);

  function showMessage(text) {
    body.replaceChildren();
    message.textContent = text;
  }

  // {configurationId, configurationName, massCaseId} of the dataset shown.
  let target = null;
  const fetchRecovery = coalesced(async () => {
    const t = target;
    if (!t) return;
    try {
      const r = await api.get(`/api/v1/configurations/${t.configurationId}/recovery?mass_case=${t.massCaseId}`);
      if (t !== target) return;
      title.textContent = `Recovery — configuration ${t.configurationName}, mass case ${r.mass_case_id}`;
      body.replaceChildren(...r.directions.map(direction));
      message.textContent = '';
    } catch (e) {
      if (t === target) showMessage(describeError(`The recovery of configuration ${t.configurationId} could not be read`, e));
    }
  });
  let timer = null;

  return {
    root,
    showMessage,
    load(t) {
      target = t;
      fetchRecovery();
    },
    // A prediction of one of the configuration's datasets changed.
    loadSoon() {
      timer ??= setTimeout(() => {
        timer = null;
        fetchRecovery();
      }, refreshMs);
    },
  };
}
