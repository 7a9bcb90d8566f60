// The instruments' geometry: needles pegged at their scale's ends, altimeter
// hands, the horizon against bank and pitch, compass card, turn needle and slip
// ball, the turn counter and Fig. A1's stick box.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import {
  G_DIAL, IAS_DIAL, altimeterHands, aoaDial, attitudeGeometry, dialAngle, headingRotation, polar, slipBallOffset,
  stickPoint, ticks, trimFraction, turnNeedleAngle, turnProgress,
} from '../../src/trainer/instruments/geometry.js';

const DEG = Math.PI / 180;
const near = (a, b, what, tol = 1e-9) => assert.ok(Math.abs(a - b) < tol, `${what}: ${a} is not ${b}`);

test('the AOA needle sweeps 270° over 0–30 units and pegs at 30 (Table A2 item 2: pegged in the spin)', () => {
  const d = aoaDial(30);
  near(dialAngle(0, d), -135 * DEG, '0 units');
  near(dialAngle(15, d), 0, '15 units at the top');
  near(dialAngle(30, d), 135 * DEG, '30 units');
  near(dialAngle(45, d), dialAngle(30, d), 'beyond the scale');
  near(dialAngle(-5, d), dialAngle(0, d), 'below the scale');
  near(dialAngle(NaN, d), dialAngle(0, d), 'no value');
});

test('airspeed from the top clockwise, 0.8° a knot; load factor 30° a g with 0 g at 9 o\'clock', () => {
  near(dialAngle(0, IAS_DIAL), 0, '0 kt');
  near(dialAngle(250, IAS_DIAL), 200 * DEG, '250 kt');
  near(dialAngle(0, G_DIAL), -90 * DEG, '0 g');
  near(dialAngle(1, G_DIAL), -60 * DEG, '1 g');
  near(dialAngle(3, G_DIAL), 0, '3 g');
});

test('polar: 12 o\'clock is up on the canvas, 3 o\'clock right', () => {
  const [x0, y0] = polar(100, 100, 50, 0);
  near(x0, 100, 'x at 12');
  near(y0, 50, 'y at 12');
  const [x3, y3] = polar(100, 100, 50, Math.PI / 2);
  near(x3, 150, 'x at 3');
  near(y3, 100, 'y at 3');
});

test('ticks run from min to max inclusive without binary drift', () => {
  assert.deepEqual(ticks(0, 30, 5), [0, 5, 10, 15, 20, 25, 30]);
  assert.deepEqual(ticks(0, 0.3, 0.1), [0, 0.1, 0.2, 0.3]);
});

test('the altimeter\'s hands turn once per 1 000, 10 000 and 100 000 ft, backward below zero', () => {
  const h = altimeterHands(28450);
  near(h.hundreds, 0.45 * 2 * Math.PI, '100-ft hand');
  near(h.thousands, 0.845 * 2 * Math.PI, '1 000-ft hand');
  near(h.tenThousands, 0.2845 * 2 * Math.PI, '10 000-ft hand');
  near(altimeterHands(-250).hundreds, 0.75 * 2 * Math.PI, '−250 ft');
});

test('the horizon turns against the bank and moves down as the nose goes up', () => {
  const g = attitudeGeometry(10, 30, 3);
  near(g.roll, -30 * DEG, 'roll');
  near(g.shift, 30, 'shift');
  near(attitudeGeometry(-35, -40, 2).shift, -70, 'nose down');
  assert.deepEqual(attitudeGeometry(NaN, undefined, 2), { roll: -0, shift: 0 });
});

test('the compass card turns so that the heading is under the lubber line, heading wrapped', () => {
  near(headingRotation(90), -90 * DEG, '090');
  near(headingRotation(450), -90 * DEG, '450 is 090');
  near(headingRotation(-90), -270 * DEG, '−90 is 270');
});

test('the turn needle leans its full deflection at ±1 and no further; the ball stays in its tube', () => {
  near(turnNeedleAngle(1), 40 * DEG, 'full right');
  near(turnNeedleAngle(-3), -40 * DEG, 'beyond full left');
  near(turnNeedleAngle(0.5, 30), 15 * DEG, 'half right');
  near(slipBallOffset(-0.4, 50), -20, 'ball left');
  near(slipBallOffset(2, 50), 50, 'ball at the tube\'s end');
});

test('the turn counter: whole turns and the fraction of the turn in progress, a left spin marked', () => {
  const p = turnProgress(2.25);
  assert.equal(p.whole, 2);
  near(p.fraction, 0.25, 'fraction');
  assert.equal(p.left, false);
  const l = turnProgress(-1.5);
  assert.equal(l.whole, 1);
  assert.equal(l.left, true);
  assert.equal(turnProgress(3).whole, 3);
});

test('Fig. A1\'s stick box: right is right, aft is down, full travel at the box\'s half width', () => {
  assert.deepEqual(stickPoint(1, 1, 40), { x: 40, y: 40 });
  assert.deepEqual(stickPoint(-0.5, -1, 40), { x: -20, y: -40 });
  assert.deepEqual(stickPoint(2, -3, 40), { x: 40, y: -40 });
});

test('the trim in its travel, 0 at trim_min_deg and 1 at trim_max_deg', () => {
  near(trimFraction(-4, -4, 10), 0, 'min');
  near(trimFraction(3, -4, 10), 0.5, 'middle');
  near(trimFraction(20, -4, 10), 1, 'beyond');
});
