// The gamepad on the page: polled on each animation frame
// (navigator.getGamepads()), its mapping said and its live axis values shown
// (gamepad-status, gamepad-mapping, gamepad-axes), the rudder's axis chosen
// (gamepad-rudder-axis: 2 or 3). poll() hands the flight what the pad says.
import { el } from '../ui/dom.js';
import { fmt } from '../ui/format.js';
import { DEFAULT_MAPPING, describeMapping, firstPad, padFollower, readPad } from './gamepad.js';

export function createGamepadPanel() {
  const status = el('p', { 'data-testid': 'gamepad-status' }, 'No gamepad: press a button on one to connect it.');
  const mappingText = el('p', { class: 'muted', 'data-testid': 'gamepad-mapping' }, describeMapping());
  const axesText = el('p', { 'data-testid': 'gamepad-axes', 'data-axes': '[]' });
  const rudderAxis = el('select', { id: 'gamepad-rudder-axis', 'data-testid': 'gamepad-rudder-axis' },
    el('option', { value: '2' }, 'axis 2'), el('option', { value: '3' }, 'axis 3'));
  const root = el('div', { class: 'gamepad', 'data-testid': 'gamepad' },
    status, mappingText, el('label', { for: 'gamepad-rudder-axis' }, 'Rudder on '), rudderAxis, axesText);
  const mapping = () => ({ ...DEFAULT_MAPPING, rudder: Number(rudderAxis.value) });
  let follow = padFollower();
  // Another rudder axis takes the rudder once it is moved, not at the change.
  rudderAxis.addEventListener('change', () => {
    mappingText.textContent = describeMapping(mapping());
    follow = padFollower();
  });
  let shownId = null;
  let lastAxes = '';

  return {
    root,
    // {moved (the axes that moved, as controls), trim (−1, 0, 1)}, or null without a pad.
    poll() {
      const pads = typeof navigator.getGamepads === 'function' ? navigator.getGamepads() : [];
      const pad = firstPad(pads);
      if (!pad) {
        if (shownId !== null) status.textContent = 'No gamepad: press a button on one to connect it.';
        shownId = null;
        return null;
      }
      if (pad.id !== shownId) {
        shownId = pad.id;
        follow = padFollower();
        status.textContent = `Gamepad: ${pad.id}`;
      }
      const inputs = readPad(pad, mapping());
      const axes = JSON.stringify(inputs.raw);
      if (axes !== lastAxes) {
        lastAxes = axes;
        axesText.dataset.axes = axes;
        axesText.textContent = inputs.raw.map((v, i) => `axis ${i} ${fmt(v, 2)}`).join(' · ');
      }
      return { moved: follow(inputs.axes), trim: inputs.trim };
    },
  };
}
