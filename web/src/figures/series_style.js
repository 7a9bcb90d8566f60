// uPlot series options from the transforms' series descriptions: right spins blue,
// left orange, a hue ramp (blue → red) where curves are one family (β, datasets),
// inertial terms dashed, modes as markers: stable squares, unstable circles; a
// series of its own quantity (a time history's α, β…) has its `colour`, from
// QUANTITY_COLOURS, and may be on its own `scale` (the y axis of its unit).

const directionColour = { right: '#1f5fbf', left: '#d0612a' };
const markerColour = '#111';

// Distinct colours for the quantities of one figure, in order.
export const QUANTITY_COLOURS = ['#1f5fbf', '#c0392b', '#27864a', '#8e44ad', '#b9770e'];

function colourOf(s) {
  if (s.colour) return s.colour;
  if (s.hue != null) return `hsl(${Math.round(225 - 225 * s.hue)} 70% 42%)`;
  return directionColour[s.direction] ?? '#333';
}

// Filled squares of `size` CSS pixels at every value of the series.
function squares(u, seriesIdx, idx0, idx1) {
  const size = u.series[seriesIdx].points.size * devicePixelRatio;
  const xs = u.data[0];
  const ys = u.data[seriesIdx];
  const scale = u.series[seriesIdx].scale;
  const path = new Path2D();
  for (let i = idx0; i <= idx1; i++) {
    if (ys[i] == null) continue;
    const x = u.valToPos(xs[i], 'x', true);
    const y = u.valToPos(ys[i], scale, true);
    path.rect(x - size / 2, y - size / 2, size, size);
  }
  return { stroke: path, fill: path };
}

const noLine = () => null;

// A mode's marker without a line: stable filled squares, unstable open circles
// (made afresh per series: uPlot keeps the objects it is given).
const markers = {
  square: () => ({
    fill: markerColour,
    points: { show: true, size: 9, width: 1, paths: squares, fill: markerColour, stroke: markerColour },
  }),
  circle: () => ({ points: { show: true, size: 10, width: 2, fill: '#fff', stroke: markerColour } }),
};

// `symbols: false` leaves the tested points of a line unmarked.
export function seriesOptions(s, { symbols = true } = {}) {
  const base = { label: s.label, scale: s.scale ?? 'y' };
  const marker = markers[s.shape];
  if (marker) return { ...base, stroke: markerColour, paths: noLine, ...marker() };
  return {
    ...base,
    stroke: colourOf(s),
    width: 1.5,
    dash: s.dashed ? [6, 4] : undefined,
    points: symbols ? { size: 5 } : { show: false },
  };
}
