// The heading indicator: a compass card turning under the lubber line (a spin
// turns it ~100°/s: the figures in the window are what is read).
import { headingRotation } from './geometry.js';
import { AMBER, MARK, face, offFlag, readoutBox, text } from './dial.js';

const CARDINAL = { 0: 'N', 90: 'E', 180: 'S', 270: 'W' };

function card(ctx, size, headingDeg) {
  const c = size / 2;
  const r = c - 8;
  ctx.save();
  ctx.translate(c, c);
  ctx.rotate(headingRotation(headingDeg));
  ctx.strokeStyle = MARK;
  for (let d = 0; d < 360; d += 5) {
    const long = d % 10 === 0;
    ctx.lineWidth = long ? 2 : 1;
    ctx.beginPath();
    ctx.moveTo(0, -r);
    ctx.lineTo(0, -r + (long ? size * 0.07 : size * 0.04));
    ctx.stroke();
    if (d % 30 === 0) text(ctx, CARDINAL[d] ?? String(d / 10), 0, -r + size * 0.14, size * 0.09, CARDINAL[d] ? AMBER : MARK);
    ctx.rotate((5 * Math.PI) / 180);
  }
  ctx.restore();
}

export function drawHeading(ctx, size, frame) {
  face(ctx, size, '');
  if (!frame) return offFlag(ctx, size);
  card(ctx, size, frame.heading_deg);
  const c = size / 2;
  ctx.fillStyle = AMBER;
  ctx.beginPath();
  ctx.moveTo(c, 10);
  ctx.lineTo(c - 6, 2);
  ctx.lineTo(c + 6, 2);
  ctx.fill();
  const h = ((Math.round(frame.heading_deg || 0) % 360) + 360) % 360;
  readoutBox(ctx, size, `HDG ${String(h).padStart(3, '0')}°`, 0.64, 0.42);
}
