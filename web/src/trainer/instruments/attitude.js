// The attitude indicator: the horizon turned by the bank and moved by the pitch
// behind a fixed aircraft symbol, a pitch ladder every 10°, a bank pointer on a
// scale at the top. ±35° of pitch fill the face: in the spin's −30° nose-down
// attitude the horizon is near the top, at −70° (the recovery) off the face.
import { attitudeGeometry } from './geometry.js';
import { AMBER, MARK, offFlag, readoutBox, text } from './dial.js';
import { fmt } from '../../ui/format.js';

const SKY = '#2f6fb0';
const GROUND = '#7a4e24';

function horizon(ctx, size, frame) {
  const c = size / 2;
  const ppd = c / 35;
  const { roll, shift } = attitudeGeometry(frame.pitch_deg, frame.bank_deg, ppd);
  ctx.save();
  ctx.translate(c, c);
  ctx.rotate(roll);
  ctx.translate(0, shift);
  const big = size * 4;
  ctx.fillStyle = SKY;
  ctx.fillRect(-big, -big, 2 * big, big);
  ctx.fillStyle = GROUND;
  ctx.fillRect(-big, 0, 2 * big, big);
  ctx.strokeStyle = MARK;
  ctx.lineWidth = 2;
  ctx.beginPath();
  ctx.moveTo(-big, 0);
  ctx.lineTo(big, 0);
  ctx.stroke();
  ctx.lineWidth = 1;
  for (let p = -90; p <= 90; p += 10) {
    if (p === 0) continue;
    const y = -p * ppd;
    const w = p % 30 === 0 ? size * 0.22 : size * 0.12;
    ctx.beginPath();
    ctx.moveTo(-w / 2, y);
    ctx.lineTo(w / 2, y);
    ctx.stroke();
    if (p % 30 === 0) text(ctx, String(Math.abs(p)), w / 2 + size * 0.06, y, size * 0.065, MARK);
  }
  ctx.restore();
}

// The bank scale (10, 20, 30, 60, 90°) fixed, its pointer turning with the horizon.
function bankScale(ctx, size, frame) {
  const c = size / 2;
  const r = c - 12;
  ctx.strokeStyle = MARK;
  ctx.lineWidth = 2;
  for (const b of [-90, -60, -30, -20, -10, 0, 10, 20, 30, 60, 90]) {
    const a = (b * Math.PI) / 180;
    ctx.beginPath();
    ctx.moveTo(c + r * Math.sin(a), c - r * Math.cos(a));
    ctx.lineTo(c + (r - size * 0.05) * Math.sin(a), c - (r - size * 0.05) * Math.cos(a));
    ctx.stroke();
  }
  const a = -(frame.bank_deg * Math.PI) / 180;
  ctx.fillStyle = AMBER;
  ctx.beginPath();
  const tip = r - size * 0.06;
  ctx.moveTo(c + tip * Math.sin(a), c - tip * Math.cos(a));
  ctx.lineTo(c + (tip - 12) * Math.sin(a - 0.06), c - (tip - 12) * Math.cos(a - 0.06));
  ctx.lineTo(c + (tip - 12) * Math.sin(a + 0.06), c - (tip - 12) * Math.cos(a + 0.06));
  ctx.fill();
}

function aircraftSymbol(ctx, size) {
  const c = size / 2;
  ctx.strokeStyle = AMBER;
  ctx.lineWidth = 4;
  ctx.beginPath();
  ctx.moveTo(c - size * 0.28, c);
  ctx.lineTo(c - size * 0.09, c);
  ctx.lineTo(c - size * 0.04, c + size * 0.05);
  ctx.moveTo(c + size * 0.28, c);
  ctx.lineTo(c + size * 0.09, c);
  ctx.lineTo(c + size * 0.04, c + size * 0.05);
  ctx.stroke();
  ctx.fillStyle = AMBER;
  ctx.fillRect(c - 2, c - 2, 4, 4);
}

export function drawAttitude(ctx, size, frame) {
  const c = size / 2;
  ctx.save();
  ctx.beginPath();
  ctx.arc(c, c, c - 2, 0, 2 * Math.PI);
  ctx.clip();
  ctx.fillStyle = '#15181d';
  ctx.fillRect(0, 0, size, size);
  if (frame) horizon(ctx, size, frame);
  ctx.restore();
  if (!frame) return offFlag(ctx, size);
  bankScale(ctx, size, frame);
  aircraftSymbol(ctx, size);
  readoutBox(ctx, size, `θ ${fmt(frame.pitch_deg, 0)}°  φ ${fmt(frame.bank_deg, 0)}°`, 0.84, 0.5);
}
