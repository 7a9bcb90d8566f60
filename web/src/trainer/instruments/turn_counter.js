// The turn counter: turns since the departure, whole turns in figures and the
// present turn as a filling ring (a recovery "within 1-1/2 turns", Table A2 item
// 3, is counted on it), R or L for the spin's side.
import { turnProgress } from './geometry.js';
import { AMBER, MARK, face, offFlag, text } from './dial.js';
import { fmt } from '../../ui/format.js';

export function drawTurnCounter(ctx, size, frame) {
  face(ctx, size, 'TURNS');
  if (!frame) return offFlag(ctx, size);
  const c = size / 2;
  const p = turnProgress(frame.turns);
  ctx.strokeStyle = '#2c3038';
  ctx.lineWidth = size * 0.06;
  ctx.beginPath();
  ctx.arc(c, c, c - 18, 0, 2 * Math.PI);
  ctx.stroke();
  ctx.strokeStyle = AMBER;
  ctx.beginPath();
  // Anticlockwise for a left spin, as it turns.
  const sweep = p.fraction * 2 * Math.PI;
  ctx.arc(c, c, c - 18, -Math.PI / 2, -Math.PI / 2 + (p.left ? -sweep : sweep), p.left);
  ctx.stroke();
  text(ctx, String(p.whole), c, c - size * 0.04, size * 0.3, MARK, '700');
  const side = Math.abs(frame.turns) < 0.005 ? '' : (p.left ? ' L' : ' R');
  text(ctx, `${fmt(Math.abs(frame.turns), 2)}${side}`, c, c + size * 0.3, size * 0.08, MARK, '400');
}
