// The accelerometer: load factor in g, with the highest and lowest of the flight
// on their own (amber) needles as a real one keeps them — the pull-out's 2–2.5 g
// (Table A2 item 3) is read on the high one after the dive.
import { G_DIAL, dialAngle } from './geometry.js';
import { AMBER, band, face, needle, offFlag, readoutBox, scale } from './dial.js';
import { fmt } from '../../ui/format.js';

export function drawGMeter(ctx, size, frame, { gMax = null, gMin = null } = {}) {
  face(ctx, size, 'G', 0.36);
  band(ctx, size, G_DIAL, 2, 2.5, '#2e8b57');
  scale(ctx, size, G_DIAL, { major: 1, minor: 0.5 });
  if (!frame) return offFlag(ctx, size);
  readoutBox(ctx, size, fmt(frame.load_factor, 2), 0.62);
  if (gMax !== null) needle(ctx, size, dialAngle(gMax, G_DIAL), { length: 0.7, width: 2, colour: AMBER });
  if (gMin !== null) needle(ctx, size, dialAngle(gMin, G_DIAL), { length: 0.7, width: 2, colour: AMBER });
  needle(ctx, size, dialAngle(frame.load_factor, G_DIAL));
}
