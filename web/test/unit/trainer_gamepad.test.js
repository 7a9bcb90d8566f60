// A gamepad as the cockpit's controls: the standard layout's axes and buttons,
// the deadzone, which pad is used, and which axes moved since the last poll.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { DEFAULT_MAPPING, describeMapping, firstPad, padFollower, readPad } from '../../src/trainer/gamepad.js';

const pad = (axes, pressedButtons = []) => ({
  id: 'test pad', connected: true, axes,
  buttons: Array.from({ length: 16 }, (_, i) => ({ pressed: pressedButtons.includes(i), value: pressedButtons.includes(i) ? 1 : 0 })),
});

test('axis 0 is the lateral stick, axis 1 the longitudinal with up (−1) forward, axis 2 the rudder', () => {
  const r = readPad(pad([0.5, -0.4, 0.8, -0.9]));
  assert.deepEqual(r.axes, { stick_lateral: 0.5, stick_longitudinal: -0.4, rudder: 0.8 });
  assert.deepEqual(r.raw, [0.5, -0.4, 0.8, -0.9]);
});

test('the rudder can be axis 3', () => {
  assert.equal(readPad(pad([0, 0, 0.8, -0.9]), { ...DEFAULT_MAPPING, rudder: 3 }).axes.rudder, -0.9);
});

test('a resting stick\'s few hundredths are nought; beyond the deadzone values are as read, within ±1', () => {
  const r = readPad(pad([0.03, -0.049, 1.2]));
  assert.deepEqual(r.axes, { stick_lateral: 0, stick_longitudinal: 0, rudder: 1 });
  assert.equal(readPad(pad([0.05, 0, 0])).axes.stick_lateral, 0.05);
});

test('a missing axis reads nought (a two-axis joystick has no rudder)', () => {
  assert.equal(readPad(pad([0.2, 0.3])).axes.rudder, 0);
});

test('buttons 4 and 5 trim down and up; both held cancel', () => {
  assert.equal(readPad(pad([0, 0, 0], [5])).trim, 1);
  assert.equal(readPad(pad([0, 0, 0], [4])).trim, -1);
  assert.equal(readPad(pad([0, 0, 0], [4, 5])).trim, 0);
  assert.equal(readPad(pad([0, 0, 0])).trim, 0);
});

test('the first connected pad of the list, holes and disconnected pads skipped', () => {
  const p = pad([0, 0]);
  assert.equal(firstPad([null, { ...pad([]), connected: false }, p]), p);
  assert.equal(firstPad([null, null]), null);
  assert.equal(firstPad(undefined), null);
});

test('only axes that moved take their controls; on the first poll an axis at rest does not', () => {
  const follow = padFollower();
  assert.deepEqual(follow({ stick_lateral: 0, stick_longitudinal: 0.3, rudder: 0 }), { stick_longitudinal: 0.3 });
  assert.deepEqual(follow({ stick_lateral: 0, stick_longitudinal: 0.3, rudder: 0 }), {});
  assert.deepEqual(follow({ stick_lateral: 0.5, stick_longitudinal: 0.3, rudder: 0 }), { stick_lateral: 0.5 });
  assert.deepEqual(follow({ stick_lateral: 0.5, stick_longitudinal: 0.3, rudder: 0 }), {});
  assert.deepEqual(follow({ stick_lateral: 0, stick_longitudinal: 0.3, rudder: 0 }), { stick_lateral: 0 });
});

test('the mapping is said in words, axis by axis', () => {
  const text = describeMapping();
  for (const part of ['axis 0 → lateral', 'axis 1 → longitudinal', 'up = forward', 'axis 2 → rudder', 'button 4 / 5 → trim']) {
    assert.ok(text.includes(part), `"${text}" does not say "${part}"`);
  }
});
