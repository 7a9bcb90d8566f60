// The airspeed indicator: knots indicated, 0–400 kt, as the cards give airspeeds.
import { IAS_DIAL, dialAngle } from './geometry.js';
import { band, face, needle, offFlag, readoutBox, scale } from './dial.js';
import { fmt } from '../../ui/format.js';

export function drawAirspeed(ctx, size, frame) {
  face(ctx, size, 'KNOTS', 0.34);
  // Table A2's dive recovery: 220–250 KIAS.
  band(ctx, size, IAS_DIAL, 220, 250, '#2e8b57');
  // Figures every 100 kt, long ticks every 50: the window keeps the bottom clear.
  scale(ctx, size, IAS_DIAL, { major: 50, minor: 10, label: (v) => (v % 100 === 0 && v > 0 ? String(v) : '') });
  if (!frame) return offFlag(ctx, size);
  readoutBox(ctx, size, fmt(frame.ias_kt, 0), 0.62);
  needle(ctx, size, dialAngle(frame.ias_kt, IAS_DIAL));
}
