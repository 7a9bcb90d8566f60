// The turn needle and slip ball: the needle pivots under the face and leans with
// the turn (pegged at ±1: in the developed spin it is, Table A2 item 2), the
// ball runs in its tube (+ right).
import { slipBallOffset, turnNeedleAngle } from './geometry.js';
import { MARK, face, offFlag, text } from './dial.js';
import { fmt } from '../../ui/format.js';

function tube(ctx, size, slip) {
  const c = size / 2;
  const half = size * 0.22;
  const y = size * 0.74;
  ctx.fillStyle = '#2c3038';
  ctx.fillRect(c - half - 10, y - 10, 2 * half + 20, 20);
  ctx.strokeStyle = MARK;
  ctx.lineWidth = 1.5;
  for (const dx of [-9, 9]) {
    ctx.beginPath();
    ctx.moveTo(c + dx, y - 10);
    ctx.lineTo(c + dx, y + 10);
    ctx.stroke();
  }
  ctx.fillStyle = '#eee';
  ctx.beginPath();
  ctx.arc(c + slipBallOffset(slip, half), y, 8, 0, 2 * Math.PI);
  ctx.fill();
}

function needleAndMarks(ctx, size, turn) {
  const c = size / 2;
  const pivot = [c, size * 0.62];
  const len = size * 0.44;
  ctx.strokeStyle = MARK;
  ctx.lineWidth = 3;
  for (const m of [-0.5, 0.5]) {
    const a = turnNeedleAngle(m);
    ctx.beginPath();
    ctx.moveTo(pivot[0] + (len + 4) * Math.sin(a), pivot[1] - (len + 4) * Math.cos(a));
    ctx.lineTo(pivot[0] + (len + 14) * Math.sin(a), pivot[1] - (len + 14) * Math.cos(a));
    ctx.stroke();
  }
  const a = turnNeedleAngle(turn);
  ctx.strokeStyle = '#fff';
  ctx.lineWidth = 5;
  ctx.lineCap = 'round';
  ctx.beginPath();
  ctx.moveTo(...pivot);
  ctx.lineTo(pivot[0] + len * Math.sin(a), pivot[1] - len * Math.cos(a));
  ctx.stroke();
}

export function drawTurnSlip(ctx, size, frame) {
  face(ctx, size, '');
  text(ctx, 'L', size * 0.2, size * 0.5, size * 0.1, MARK);
  text(ctx, 'R', size * 0.8, size * 0.5, size * 0.1, MARK);
  text(ctx, 'TURN', size * 0.5, size * 0.88, size * 0.075, MARK);
  if (!frame) return offFlag(ctx, size);
  needleAndMarks(ctx, size, frame.turn_needle);
  tube(ctx, size, frame.slip_ball);
  text(ctx, fmt(frame.turn_needle, 2), size * 0.5, size * 0.2, size * 0.075, MARK, '400');
}
