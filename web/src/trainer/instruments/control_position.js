// The control positions, drawn after the Appendix's Fig. A1 ("Cockpit control
// position symbology"). The seed's text of Fig. A1 keeps only its caption and
// one label, "TRIM: 10 DEG LONGITUDINAL TRIM SETTING (POSITIVE NOSE UP)"; its
// drawing did not survive. So this follows what the cards say of it: a box of
// the stick's travel seen from above, nose up, with a dot for the stick
// (lateral right is right, aft is down), a bar of the rudder pedals below it
// (right pedal right), and the trim written as Fig. A1's label writes it, + nose
// up, with its place in the trainer's trim travel. The filled dot and marks are
// the controls the server applied; a ring, the pilot's command not yet applied.
import { stickPoint, trimFraction } from './geometry.js';
import { AMBER, MARK, offFlag, text } from './dial.js';
import { fmt } from '../../ui/format.js';

function stickBox(ctx, size, applied, command) {
  const half = size * 0.24;
  const cx = size * 0.42;
  const cy = size * 0.34;
  ctx.strokeStyle = MARK;
  ctx.lineWidth = 1.5;
  ctx.strokeRect(cx - half, cy - half, 2 * half, 2 * half);
  ctx.setLineDash([3, 3]);
  ctx.beginPath();
  ctx.moveTo(cx - half, cy);
  ctx.lineTo(cx + half, cy);
  ctx.moveTo(cx, cy - half);
  ctx.lineTo(cx, cy + half);
  ctx.stroke();
  ctx.setLineDash([]);
  text(ctx, 'FWD', cx, cy - half - 8, size * 0.06, MARK, '400');
  text(ctx, 'AFT', cx, cy + half + 8, size * 0.06, MARK, '400');
  if (command) {
    const q = stickPoint(command.stick_lateral, command.stick_longitudinal, half);
    ctx.strokeStyle = '#9ad';
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.arc(cx + q.x, cy + q.y, 9, 0, 2 * Math.PI);
    ctx.stroke();
  }
  const p = stickPoint(applied.stick_lateral, applied.stick_longitudinal, half);
  ctx.fillStyle = AMBER;
  ctx.beginPath();
  ctx.arc(cx + p.x, cy + p.y, 6, 0, 2 * Math.PI);
  ctx.fill();
}

function rudderBar(ctx, size, applied, command) {
  const half = size * 0.24;
  const cx = size * 0.42;
  const y = size * 0.74;
  ctx.strokeStyle = MARK;
  ctx.lineWidth = 1.5;
  ctx.strokeRect(cx - half, y - 6, 2 * half, 12);
  ctx.beginPath();
  ctx.moveTo(cx, y - 9);
  ctx.lineTo(cx, y + 9);
  ctx.stroke();
  if (command) {
    ctx.strokeStyle = '#9ad';
    ctx.strokeRect(cx + command.rudder * half - 4, y - 10, 8, 20);
  }
  ctx.fillStyle = AMBER;
  ctx.fillRect(cx + applied.rudder * half - 3, y - 8, 6, 16);
  text(ctx, 'L   RUDDER   R', cx, y + 16, size * 0.06, MARK, '400');
}

function trimScale(ctx, size, applied, { trimMin, trimMax }) {
  const x = size * 0.9;
  const top = size * 0.1;
  const h = size * 0.58;
  ctx.strokeStyle = MARK;
  ctx.strokeRect(x - 4, top, 8, h);
  // Nose up at the top.
  const y = top + h * (1 - trimFraction(applied.trim_deg, trimMin, trimMax));
  ctx.fillStyle = AMBER;
  ctx.fillRect(x - 9, y - 2, 18, 4);
  text(ctx, 'NU', x, top - 8, size * 0.055, MARK, '400');
  text(ctx, `TRIM: ${fmt(applied.trim_deg, 1)} DEG`, size * 0.5, size * 0.95, size * 0.065, MARK);
}

// applied: the state frame's controls; command: the pilot's own (none on an
// instructor's screen); travel: {trimMin, trimMax}.
export function drawControlPosition(ctx, size, applied, command, travel) {
  ctx.fillStyle = '#15181d';
  ctx.fillRect(0, 0, size, size);
  if (!applied) {
    offFlag(ctx, size);
    return;
  }
  stickBox(ctx, size, applied, command);
  rudderBar(ctx, size, applied, command);
  trimScale(ctx, size, applied, travel);
}
