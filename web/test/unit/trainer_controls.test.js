// The cockpit's controls: held keys move a control at its rate for exactly the
// time held, positions hold on release, the stick and rudder centre while the
// trim stays, and every control stays within its travel.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { KEYS, RATES, createControls, sameControls } from '../../src/trainer/controls.js';

const near = (a, b, what) => assert.ok(Math.abs(a - b) < 1e-9, `${what}: ${a} is not ${b}`);

test('a key held 0.25 s moves its control a quarter second of its rate, and the position holds after release', () => {
  const c = createControls();
  c.hold('ArrowDown', ...KEYS.ArrowDown, 1000);
  c.release('ArrowDown', 1250);
  near(c.values().stick_longitudinal, 0.25 * RATES.stick_longitudinal, 'aft stick');
  c.advance(5000);
  near(c.values().stick_longitudinal, 0.25, 'the stick after the key was released');
});

test('a press and release between two animation frames still counts its whole time', () => {
  const c = createControls();
  c.advance(0);
  c.hold('KeyX', ...KEYS.KeyX, 3);
  c.release('KeyX', 10); // both before the next frame at 16.7 ms
  c.advance(16.7);
  near(c.values().rudder, 0.007 * RATES.rudder, 'right rudder');
});

test('Up is forward stick (toward −1), Down aft, Left/Right lateral, Z/X rudder, [ ] trim', () => {
  const c = createControls();
  const press = (code, from, to) => {
    c.hold(code, ...KEYS[code], from);
    c.release(code, to);
  };
  press('ArrowUp', 0, 300);
  press('ArrowLeft', 300, 500);
  press('KeyZ', 500, 600);
  press('BracketRight', 600, 1100);
  const v = c.values();
  near(v.stick_longitudinal, -0.3, 'forward stick');
  near(v.stick_lateral, -0.2, 'left stick');
  near(v.rudder, -0.2, 'left rudder');
  near(v.trim_deg, 1, 'nose-up trim');
  press('BracketLeft', 1100, 2600);
  near(c.values().trim_deg, -2, 'nose-down trim');
});

test('every held key counts while advancing, and a held key pressed again (auto-repeat) is counted once', () => {
  const c = createControls();
  c.hold('ArrowRight', ...KEYS.ArrowRight, 0);
  c.hold('KeyX', ...KEYS.KeyX, 0);
  c.advance(100);
  c.hold('ArrowRight', ...KEYS.ArrowRight, 150); // the key's repeat
  c.advance(200);
  near(c.values().stick_lateral, 0.2, 'lateral');
  near(c.values().rudder, 0.4, 'rudder');
  c.releaseAll(300);
  assert.equal(c.holding(), false);
  near(c.values().stick_lateral, 0.3, 'lateral after release');
});

test('controls stop at their travel: ±1 for stick and rudder, the trainer\'s trim travel for the trim', () => {
  const c = createControls({ trimMin: -4, trimMax: 10 });
  c.hold('ArrowDown', ...KEYS.ArrowDown, 0);
  c.hold('KeyZ', ...KEYS.KeyZ, 0);
  c.hold('BracketRight', ...KEYS.BracketRight, 0);
  c.advance(10_000);
  c.releaseAll(10_000);
  assert.deepEqual(c.values(), { stick_longitudinal: 1, stick_lateral: 0, rudder: -1, trim_deg: 10 });
  c.hold('BracketLeft', ...KEYS.BracketLeft, 10_000);
  c.release('BracketLeft', 30_000);
  assert.equal(c.values().trim_deg, -4);
  c.set({ stick_lateral: 3, rudder: -0.5, trim_deg: 40 });
  assert.deepEqual(c.values(), { stick_longitudinal: 1, stick_lateral: 1, rudder: -0.5, trim_deg: 10 });
});

test('centring puts stick and rudder to neutral and leaves the trim', () => {
  const c = createControls();
  c.set({ stick_longitudinal: 0.7, stick_lateral: -0.3, rudder: 1, trim_deg: 4 });
  c.center(0);
  assert.deepEqual(c.values(), { stick_longitudinal: 0, stick_lateral: 0, rudder: 0, trim_deg: 4 });
});

test('a key held through a centring goes on moving its control from neutral', () => {
  const c = createControls();
  c.hold('ArrowDown', ...KEYS.ArrowDown, 0);
  c.center(500);
  c.advance(700);
  near(c.values().stick_longitudinal, 0.2, 'aft stick after centring');
});

test('sameControls compares all four controls; nothing sent yet (null) is never the same', () => {
  const a = { stick_longitudinal: 0.1, stick_lateral: 0, rudder: 1, trim_deg: 4 };
  assert.ok(sameControls(a, { ...a }));
  assert.ok(!sameControls(a, { ...a, trim_deg: 4.5 }));
  assert.ok(!sameControls(null, a));
});
