// What the round instruments share: a canvas sized for the screen's pixels, the
// face and its name, a scale of ticks and numbers, a needle, and the OFF flag
// shown before the first state frame (or after the last).
import { dialAngle, polar, ticks } from './geometry.js';

export const FACE = '#15181d';
export const MARK = '#f2f2f2';
export const NEEDLE = '#ffffff';
export const AMBER = '#f0a020';

// A canvas of `size` CSS pixels drawn at the device's resolution: the context's
// units are CSS pixels. Resized only when the size or resolution changed.
export function prepare(canvas, size) {
  const ratio = globalThis.devicePixelRatio || 1;
  const px = Math.round(size * ratio);
  if (canvas.width !== px || canvas.height !== px) {
    canvas.width = px;
    canvas.height = px;
  }
  const ctx = canvas.getContext('2d');
  ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
  ctx.clearRect(0, 0, size, size);
  return ctx;
}

// The round face with its rim, and the instrument's name and unit at height
// `nameY` (a fraction of the face: where its scale leaves room).
export function face(ctx, size, name, nameY = 0.7) {
  const c = size / 2;
  ctx.fillStyle = '#3a3f47';
  ctx.beginPath();
  ctx.arc(c, c, c - 1, 0, 2 * Math.PI);
  ctx.fill();
  ctx.fillStyle = FACE;
  ctx.beginPath();
  ctx.arc(c, c, c - 6, 0, 2 * Math.PI);
  ctx.fill();
  if (name) text(ctx, name, c, size * nameY, size * 0.075, MARK);
}

export function text(ctx, s, x, y, px, colour, weight = '600') {
  ctx.fillStyle = colour;
  ctx.font = `${weight} ${Math.round(px)}px system-ui, 'DejaVu Sans', sans-serif`;
  ctx.textAlign = 'center';
  ctx.textBaseline = 'middle';
  ctx.fillText(s, x, y);
}

// Ticks every `minor` and numbered ones every `major` on `dial` (geometry.js's
// dials); label(v) the number printed at a major tick ('' for none).
// A tick mark inward from radius r at angle a about the centre (c, c).
export function tick(ctx, c, r, a, length, width) {
  const [x0, y0] = polar(c, c, r, a);
  const [x1, y1] = polar(c, c, r - length, a);
  ctx.lineWidth = width;
  ctx.beginPath();
  ctx.moveTo(x0, y0);
  ctx.lineTo(x1, y1);
  ctx.stroke();
}

export function scale(ctx, size, dial, { major, minor, label = String }) {
  const c = size / 2;
  const r = c - 8;
  ctx.strokeStyle = MARK;
  for (const v of ticks(dial.min, dial.max, minor)) {
    const a = dialAngle(v, dial);
    const isMajor = Math.abs(v / major - Math.round(v / major)) < 1e-6;
    tick(ctx, c, r, a, isMajor ? size * 0.08 : size * 0.045, isMajor ? 2 : 1);
    const printed = isMajor ? label(v) : '';
    if (printed) text(ctx, printed, ...polar(c, c, r - size * 0.16, a), size * 0.085, MARK);
  }
}

// A coloured arc along the scale from value `from` to `to` (a band to fly in).
export function band(ctx, size, dial, from, to, colour) {
  const c = size / 2;
  ctx.strokeStyle = colour;
  ctx.lineWidth = size * 0.035;
  ctx.beginPath();
  ctx.arc(c, c, c - 10, dialAngle(from, dial) - Math.PI / 2, dialAngle(to, dial) - Math.PI / 2);
  ctx.stroke();
}

// A needle from the centre at angle `a`, `length` a fraction of the radius.
export function needle(ctx, size, a, { length = 0.78, width = 3, colour = NEEDLE } = {}) {
  const c = size / 2;
  const [x, y] = polar(c, c, (c - 8) * length, a);
  const [bx, by] = polar(c, c, size * 0.06, a + Math.PI);
  ctx.strokeStyle = colour;
  ctx.lineWidth = width;
  ctx.lineCap = 'round';
  ctx.beginPath();
  ctx.moveTo(bx, by);
  ctx.lineTo(x, y);
  ctx.stroke();
  ctx.fillStyle = '#888';
  ctx.beginPath();
  ctx.arc(c, c, size * 0.035, 0, 2 * Math.PI);
  ctx.fill();
}

// The flag of an instrument with no state to show.
export function offFlag(ctx, size) {
  const w = size * 0.3;
  const h = size * 0.13;
  ctx.fillStyle = '#c0392b';
  ctx.fillRect(size * 0.62 - w / 2, size * 0.3 - h / 2, w, h);
  text(ctx, 'OFF', size * 0.62, size * 0.3, h * 0.75, '#fff', '700');
}

// The value in figures in a small window (digital repeat of the needle), at
// height `y` and `width` fractions of the face: narrow enough to leave the
// scale's numbers beside it readable.
export function readoutBox(ctx, size, s, y = 0.64, width = 0.32) {
  const w = size * width;
  const h = size * 0.12;
  ctx.fillStyle = '#000';
  ctx.fillRect(size / 2 - w / 2, size * y - h / 2, w, h);
  text(ctx, s, size / 2, size * y, h * 0.72, MARK, '600');
}
