// The altimeter in feet: the 100-ft, 1 000-ft and 10 000-ft hands of a
// three-pointer altimeter and the figures in a window (a spin loses ~1 300 ft a
// turn, the 100-ft hand spins: the window is what is read).
import { altimeterHands, polar, ticks } from './geometry.js';
import { MARK, face, needle, offFlag, readoutBox, text, tick } from './dial.js';

function figures(ctx, size) {
  const c = size / 2;
  const r = c - 8;
  ctx.strokeStyle = MARK;
  for (const i of ticks(0, 49, 1)) {
    const a = (i / 50) * 2 * Math.PI;
    const major = i % 5 === 0;
    tick(ctx, c, r, a, major ? size * 0.08 : size * 0.04, major ? 2 : 1);
    if (major) text(ctx, String(i / 5), ...polar(c, c, r - size * 0.16, a), size * 0.09, MARK);
  }
}

// 28450 → "28 450" (a thin space between thousands, as the cards print feet).
const feet = (ft) => (Number.isFinite(ft) ? Math.round(ft) : 0).toString().replace(/\B(?=(\d{3})+(?!\d))/g, '\u2009').replace('-', '\u2212');

export function drawAltimeter(ctx, size, frame) {
  face(ctx, size, '');
  figures(ctx, size);
  text(ctx, 'ALT FT', size / 2, size * 0.34, size * 0.065, MARK, '400');
  if (!frame) return offFlag(ctx, size);
  readoutBox(ctx, size, feet(frame.altitude_ft), 0.64, 0.4);
  const h = altimeterHands(frame.altitude_ft);
  needle(ctx, size, h.tenThousands, { length: 0.9, width: 1.5, colour: '#9ad' });
  needle(ctx, size, h.thousands, { length: 0.5, width: 5 });
  needle(ctx, size, h.hundreds, { length: 0.82, width: 3 });
}
