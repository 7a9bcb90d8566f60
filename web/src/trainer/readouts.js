// The cockpit's state in words and figures beside the instruments: one element
// per quantity, with data-testid `${prefix}-…` and the frame's own value in
// data-value (the figures shown are rounded; the tests and a screen reader read
// these). A state frame of docs/TRAINER_SESSIONS.md fills them all.
import { el } from '../ui/dom.js';
import { MISSING, fmt } from '../ui/format.js';

// [test id suffix, label, the frame's member, how it is printed].
const ROWS = [
  ['phase', 'Phase', 'phase', (v) => v],
  ['t', 'Session time', 't_s', (v) => `${fmt(v, 1)} s`],
  ['aoa', 'AOA', 'aoa_units', (v) => `${fmt(v, 1)} units`],
  ['ias', 'Airspeed', 'ias_kt', (v) => `${fmt(v, 0)} kt`],
  ['altitude', 'Altitude', 'altitude_ft', (v) => `${fmt(v, 0)} ft`],
  ['vs', 'Vertical speed', 'vertical_speed_ft_min', (v) => `${fmt(v, 0)} ft/min`],
  ['heading', 'Heading', 'heading_deg', (v) => `${fmt(v, 0)}°`],
  ['pitch', 'Pitch', 'pitch_deg', (v) => `${fmt(v, 1)}°`],
  ['bank', 'Bank', 'bank_deg', (v) => `${fmt(v, 1)}°`],
  ['turn-needle', 'Turn needle', 'turn_needle', (v) => fmt(v, 2)],
  ['slip', 'Slip ball', 'slip_ball', (v) => fmt(v, 2)],
  ['g', 'Load factor', 'load_factor', (v) => `${fmt(v, 2)} g`],
  ['turns', 'Turns', 'turns', (v) => fmt(v, 2)],
  ['frozen', 'Frozen', 'frozen', (v) => (v ? 'FROZEN by the instructor' : 'no')],
  ['uncovered', 'Uncovered controls', 'uncovered_controls', (v) => (v ? 'yes: the spin goes on unchanged' : 'no')],
  ['frame', 'Frame', 'frame', (v) => String(v)],
  ['seq', 'Control frame applied', 'control_seq', (v) => String(v)],
];

const controlsText = (c) =>
  `stick ${fmt(c.stick_longitudinal, 2)} aft, ${fmt(c.stick_lateral, 2)} right; rudder ${fmt(c.rudder, 2)}; trim ${fmt(c.trim_deg, 1)}°`;

// The control positions on an element: the text and one data-* per control.
export function showControls(element, c) {
  if (!c) {
    element.textContent = MISSING;
    return;
  }
  element.textContent = controlsText(c);
  element.dataset.stickLongitudinal = String(c.stick_longitudinal);
  element.dataset.stickLateral = String(c.stick_lateral);
  element.dataset.rudder = String(c.rudder);
  element.dataset.trimDeg = String(c.trim_deg);
}

export function createReadouts(prefix) {
  const cells = new Map();
  const list = el('dl', { class: 'readouts', 'data-testid': `${prefix}-readouts` });
  for (const [id, label, member] of ROWS) {
    const dd = el('dd', { 'data-testid': `${prefix}-${id}`, 'data-member': member }, MISSING);
    cells.set(id, dd);
    list.append(el('dt', {}, label), dd);
  }
  const applied = el('dd', { class: 'wide', 'data-testid': `${prefix}-controls` }, MISSING);
  list.append(el('dt', { class: 'wide' }, 'Controls applied'), applied);
  return {
    root: list,
    show(frame) {
      for (const [id, , member, print] of ROWS) {
        const dd = cells.get(id);
        const v = frame?.[member];
        dd.textContent = v === undefined || v === null ? MISSING : print(v);
        dd.dataset.value = v === undefined || v === null ? '' : String(v);
      }
      showControls(applied, frame?.controls ?? null);
    },
  };
}
