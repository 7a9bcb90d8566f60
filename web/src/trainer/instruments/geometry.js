// The instruments' geometry: where a needle points, how far the horizon moves,
// where the slip ball and the stick dot sit. No canvas here (unit-tested in
// node); the instruments' files draw with it. Angles are radians clockwise from
// 12 o'clock, as a dial is read.

const RAD = Math.PI / 180;
const clamp = (x, lo, hi) => Math.min(hi, Math.max(lo, x));

// A value on a dial's scale [min, max], drawn over `sweep` degrees from `from`
// (degrees clockwise from 12 o'clock); pegged at the ends, as a real needle stops.
export function dialAngle(value, { min, max, from, sweep }) {
  const v = Number.isFinite(value) ? clamp(value, min, max) : min;
  return (from + (sweep * (v - min)) / (max - min)) * RAD;
}

// The canvas point at angle `a` and radius `r` from (cx, cy) (y grows downward).
export function polar(cx, cy, r, a) {
  return [cx + r * Math.sin(a), cy - r * Math.cos(a)];
}

// The value of each tick from min to max every `step` (rounded: 0.1 steps stay 0.3, not 0.30000000000000004).
export function ticks(min, max, step) {
  const out = [];
  for (let i = 0; min + i * step <= max + 1e-9; i += 1) out.push(Math.round((min + i * step) * 1e6) / 1e6);
  return out;
}

// The dials' scales. AOA: 0 to the indicator's maximum (30 units on the TA-4J,
// where Table A2 item 2 says it pegs in the spin), over 270°. Airspeed: 0–400 kt
// over 320° from the top (the TA-4J's spin flies 50–250 KIAS). Load factor: −3 to
// +8 g, 30° a g with 0 g at 9 o'clock as on an accelerometer (the pull-out's 2–2.5 g
// just left of the top).
export const aoaDial = (maxUnits = 30) => ({ min: 0, max: maxUnits, from: -135, sweep: 270 });
export const IAS_DIAL = { min: 0, max: 400, from: 0, sweep: 320 };
export const G_DIAL = { min: -3, max: 8, from: -180, sweep: 330 };

// A value modulo m, always in [0, m): an altimeter below sea level turns its hands backward.
const wrap = (x, m) => ((x % m) + m) % m;

// The three hands of a drum-less altimeter: a revolution per 1 000 ft, per
// 10 000 ft and per 100 000 ft.
export function altimeterHands(ft) {
  const h = Number.isFinite(ft) ? ft : 0;
  return {
    hundreds: (wrap(h, 1000) / 1000) * 2 * Math.PI,
    thousands: (wrap(h, 10000) / 10000) * 2 * Math.PI,
    tenThousands: (wrap(h, 100000) / 100000) * 2 * Math.PI,
  };
}

// The attitude indicator's horizon: turned against the bank (a right bank turns
// the horizon anticlockwise as the pilot sees it) and moved down by the pitch,
// `pxPerDeg` pixels a degree. roll: radians to rotate the canvas by; shift: pixels
// down along the turned vertical.
export function attitudeGeometry(pitchDeg, bankDeg, pxPerDeg) {
  return { roll: -(Number.isFinite(bankDeg) ? bankDeg : 0) * RAD, shift: (Number.isFinite(pitchDeg) ? pitchDeg : 0) * pxPerDeg };
}

// The compass card turns under the lubber line: heading ψ at the top.
export function headingRotation(headingDeg) {
  return -wrap(Number.isFinite(headingDeg) ? headingDeg : 0, 360) * RAD;
}

// The turn needle (−1 … 1 of full deflection, + right) leans `fullDeg` each way;
// the slip ball (−1 … 1, + right) runs `halfWidth` pixels each way in its tube.
export const turnNeedleAngle = (needle, fullDeg = 40) => clamp(Number.isFinite(needle) ? needle : 0, -1, 1) * fullDeg * RAD;
export const slipBallOffset = (slip, halfWidth) => clamp(Number.isFinite(slip) ? slip : 0, -1, 1) * halfWidth;

// The turn counter: whole turns made and where in the present turn the spin is
// (0 … 1, the ring's fill); negative turns are a left spin's.
export function turnProgress(turns) {
  const t = Number.isFinite(turns) ? Math.abs(turns) : 0;
  const whole = Math.floor(t + 1e-9);
  return { whole, fraction: t - whole, left: turns < 0 };
}

// Fig. A1's stick box: the stick's dot, `half` pixels from the centre at full
// travel; lateral right is right, aft stick is down (toward the pilot, the box
// seen from above with the nose up).
export function stickPoint(lateral, longitudinal, half) {
  return {
    x: clamp(Number.isFinite(lateral) ? lateral : 0, -1, 1) * half,
    y: clamp(Number.isFinite(longitudinal) ? longitudinal : 0, -1, 1) * half,
  };
}

// Where a trim setting lies in its travel [min, max], 0 … 1.
export function trimFraction(trimDeg, min, max) {
  if (!(max > min)) return 0.5;
  return clamp(((Number.isFinite(trimDeg) ? trimDeg : 0) - min) / (max - min), 0, 1);
}
