// The AOA indicator in units (0 to the trainer's aoa_units_max: 30 on the TA-4J,
// where it pegs in the developed spin), the 20–21 units of the spin entry banded.
import { aoaDial, dialAngle } from './geometry.js';
import { AMBER, band, face, needle, offFlag, readoutBox, scale } from './dial.js';
import { fmt } from '../../ui/format.js';

export function drawAoa(ctx, size, frame, { aoaMax = 30 } = {}) {
  const dial = aoaDial(aoaMax);
  // The name in the scale's gap at the bottom.
  face(ctx, size, 'AOA UNITS', 0.84);
  band(ctx, size, dial, 20, 21, AMBER);
  scale(ctx, size, dial, { major: 5, minor: 1 });
  if (!frame) return offFlag(ctx, size);
  readoutBox(ctx, size, fmt(frame.aoa_units, 1), 0.64);
  needle(ctx, size, dialAngle(frame.aoa_units, dial));
}
