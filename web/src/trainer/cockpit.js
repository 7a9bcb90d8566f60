// A cockpit: the instruments on their canvases and the readouts beside them, for
// the pilot (prefix "cockpit") or an instructor watching (prefix "watch"). Drawn
// from one state frame at a time, the newest, on an animation frame
// (panel.js's loop); the highest and lowest load factor of the flight kept for
// the accelerometer's memory needles.
import { el } from '../ui/dom.js';
import { prepare } from './instruments/dial.js';
import { drawAirspeed } from './instruments/airspeed.js';
import { drawAttitude } from './instruments/attitude.js';
import { drawAltimeter } from './instruments/altimeter.js';
import { drawTurnSlip } from './instruments/turn_slip.js';
import { drawHeading } from './instruments/heading.js';
import { drawAoa } from './instruments/aoa.js';
import { drawGMeter } from './instruments/g_meter.js';
import { drawTurnCounter } from './instruments/turn_counter.js';
import { drawControlPosition } from './instruments/control_position.js';
import { createReadouts } from './readouts.js';

// The panel's layout, three by three as a T of the flight instruments with the
// spin's own (AOA, turn counter) and the controls on the right and below.
// [id, label for a screen reader, draw(ctx, size, frame, state)].
const INSTRUMENTS = [
  ['airspeed', 'Airspeed indicator, knots', (c, s, f) => drawAirspeed(c, s, f)],
  ['attitude', 'Attitude indicator, pitch and bank', (c, s, f) => drawAttitude(c, s, f)],
  ['altimeter', 'Altimeter, feet', (c, s, f) => drawAltimeter(c, s, f)],
  ['turn-slip', 'Turn needle and slip ball', (c, s, f) => drawTurnSlip(c, s, f)],
  ['heading', 'Heading indicator', (c, s, f) => drawHeading(c, s, f)],
  ['aoa', 'Angle of attack indicator, units', (c, s, f, st) => drawAoa(c, s, f, st)],
  ['g', 'Accelerometer, g', (c, s, f, st) => drawGMeter(c, s, f, st)],
  ['turn-counter', 'Turn counter', (c, s, f) => drawTurnCounter(c, s, f)],
  ['controls', 'Control positions (Fig. A1)', (c, s, f, st) =>
    drawControlPosition(c, s, f?.controls ?? null, f ? st.command : null, st)],
];

const SIZE = 184; // CSS pixels a side: three rows fit beside the readouts at 1280×800

export function createCockpit(prefix) {
  const canvases = INSTRUMENTS.map(([id, label]) =>
    el('canvas', { 'data-testid': `${prefix}-instrument-${id}`, role: 'img', 'aria-label': label, width: SIZE, height: SIZE }));
  const readouts = createReadouts(prefix);
  const state = { aoaMax: 30, trimMin: -4, trimMax: 10, gMax: null, gMin: null, command: null };
  let last = null; // the frame drawn

  // At the size the page lays each canvas out (wider than SIZE at tablet width),
  // so that the figures stay sharp; SIZE while hidden.
  function draw(frame) {
    INSTRUMENTS.forEach(([, , paint], i) => {
      const size = canvases[i].clientWidth || SIZE;
      paint(prepare(canvases[i], size), size, frame, state);
    });
  }

  return {
    instruments: el('div', { class: 'instruments', 'data-testid': `${prefix}-instruments` }, ...canvases),
    readouts: readouts.root,
    // The trainer's instrument scaling and trim travel (GET /trainers/{id}'s parameters).
    setTrainer(parameters) {
      state.aoaMax = parameters?.instruments?.aoa_units_max ?? 30;
      state.trimMin = parameters?.gearing?.trim_min_deg ?? -4;
      state.trimMax = parameters?.gearing?.trim_max_deg ?? 10;
    },
    // A state frame (null: no state, the OFF flags); command: the pilot's controls.
    show(frame, command = null) {
      if (frame && Number.isFinite(frame.load_factor)) {
        state.gMax = Math.max(state.gMax ?? frame.load_factor, frame.load_factor);
        state.gMin = Math.min(state.gMin ?? frame.load_factor, frame.load_factor);
      }
      state.command = command;
      last = frame;
      draw(frame);
      readouts.show(frame);
    },
    // A new flight: no state, the memory needles cleared.
    reset() {
      state.gMax = null;
      state.gMin = null;
      state.command = null;
      last = null;
      draw(null);
      readouts.show(null);
    },
    get frame() {
      return last;
    },
  };
}
