// Control frames between the cockpit and the session: none before the first
// state frame, whose controls the cockpit takes; then one per flush when the
// controls changed, seq counting up; the server's own change of the controls (a
// reset to the entry) taken only when nothing of the pilot's is pending.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { controlLink } from '../../src/trainer/control_link.js';
import { KEYS, createControls } from '../../src/trainer/controls.js';

const TRIM_STICK = { stick_longitudinal: 0.12, stick_lateral: 0, rudder: 0, trim_deg: 4 };

function link() {
  const sent = [];
  const controls = createControls();
  const l = controlLink(controls, (m) => {
    sent.push(m);
    return true;
  });
  return { sent, controls, l };
}

test('nothing is sent before the first state frame, which gives the controls and starts the flight', () => {
  const { sent, controls, l } = link();
  controls.set({ rudder: 1 });
  assert.equal(l.flush(), null);
  assert.equal(l.frame({ type: 'state', controls: TRIM_STICK, control_seq: null }), true);
  assert.deepEqual(controls.values(), TRIM_STICK);
  assert.equal(l.flush(), null, 'the controls the server has are not sent back');
  assert.deepEqual(sent, []);
  assert.equal(l.frame({ type: 'state', controls: TRIM_STICK }), false, 'only the first frame starts the flight');
});

test('a change is one control frame with all four controls and the next seq; no change sends nothing', () => {
  const { sent, controls, l } = link();
  l.frame({ controls: TRIM_STICK });
  controls.hold('ArrowDown', ...KEYS.ArrowDown, 0);
  controls.advance(100);
  const v = l.flush();
  assert.ok(Math.abs(v.stick_longitudinal - 0.22) < 1e-12, `stick ${v.stick_longitudinal}: 0.12 + 0.1 s at 1/s`);
  assert.deepEqual({ ...v, stick_longitudinal: 0 }, { ...TRIM_STICK, stick_longitudinal: 0 });
  assert.equal(l.flush(), null);
  controls.advance(200);
  l.flush();
  assert.deepEqual(sent.map((m) => m.seq), [1, 2]);
  assert.deepEqual(Object.keys(sent[0]).sort(), ['rudder', 'seq', 'stick_lateral', 'stick_longitudinal', 'trim_deg']);
  assert.equal(l.seq, 2);
});

test('a frame that could not go is sent again at the next flush, with the same seq', () => {
  const controls = createControls();
  let up = false;
  const sent = [];
  const l = controlLink(controls, (m) => (up ? sent.push(m) > 0 : false));
  l.frame({ controls: TRIM_STICK });
  controls.set({ rudder: 1 });
  assert.equal(l.flush(), null);
  up = true;
  assert.equal(l.flush().rudder, 1);
  assert.deepEqual(sent.map((m) => m.seq), [1]);
});

test('an instructor\'s reset (controls the server changed, every frame applied) is taken; it is not sent back', () => {
  const { sent, controls, l } = link();
  l.frame({ controls: TRIM_STICK });
  controls.set({ rudder: 0.5 });
  l.flush();
  const entry = { stick_longitudinal: 1, stick_lateral: 0, rudder: 1, trim_deg: 4 };
  // Not yet applied (control_seq 0): the pilot's frame is still on its way.
  l.frame({ controls: TRIM_STICK, control_seq: 0 });
  assert.equal(controls.values().rudder, 0.5);
  l.frame({ controls: { ...TRIM_STICK, rudder: 0.5 }, control_seq: 1 });
  l.frame({ controls: entry, control_seq: 1 });
  assert.deepEqual(controls.values(), entry);
  assert.equal(l.flush(), null);
  assert.equal(sent.length, 1);
});

test('while a key is held or a pad axis moved, the pilot\'s controls stand against the server\'s', () => {
  const { controls, l } = link();
  l.frame({ controls: TRIM_STICK });
  controls.hold('KeyX', ...KEYS.KeyX, 0);
  l.frame({ controls: { ...TRIM_STICK, rudder: -1 }, control_seq: 0 });
  assert.equal(controls.values().rudder, 0);
  controls.release('KeyX', 0);
  l.frame({ controls: { ...TRIM_STICK, rudder: -1 }, control_seq: 0 }, true);
  assert.equal(controls.values().rudder, 0);
});

test('a pad\'s moved axes set their controls and its trim button holds the trim moving', () => {
  const { controls, l } = link();
  assert.equal(l.pad({ moved: { rudder: 1 }, trim: 0 }, 0), false, 'before the first frame the pad does nothing');
  l.frame({ controls: TRIM_STICK });
  assert.equal(l.pad({ moved: { stick_lateral: 0.5, stick_longitudinal: -0.4 }, trim: 1 }, 0), true);
  assert.equal(l.pad({ moved: {}, trim: 1 }, 500), false);
  l.pad({ moved: {}, trim: 0 }, 1000);
  const v = controls.values();
  assert.equal(v.stick_lateral, 0.5);
  assert.equal(v.stick_longitudinal, -0.4);
  assert.ok(Math.abs(v.trim_deg - 6) < 1e-9, `trim ${v.trim_deg}: 4 + 2 deg/s × 1 s`);
});
