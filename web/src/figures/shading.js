// Stretches of the x axis shaded behind a chart's curves: where a 6-DOF history is
// outside its aerodynamic data (the tables held at their edges), so that no curve
// there reads like one flown on data.
export const SHADE_FILL = 'rgba(214, 96, 77, 0.16)';

// A uPlot drawClear hook drawing `bands()` ([{from_s, to_s}] in x units) over the
// plotting area, before the grid and the series.
export function shadingHook(bands) {
  return (u) => {
    const list = bands();
    if (!list?.length) return;
    const { ctx, bbox } = u;
    const left = bbox.left;
    const right = bbox.left + bbox.width;
    ctx.save();
    ctx.fillStyle = SHADE_FILL;
    for (const b of list) {
      const x0 = Math.max(left, u.valToPos(b.from_s, 'x', true));
      const x1 = Math.min(right, u.valToPos(b.to_s, 'x', true));
      // A stretch of one row is still drawn a pixel wide: it happened.
      if (x1 >= x0) ctx.fillRect(x0, bbox.top, Math.max(1, x1 - x0), bbox.height);
    }
    ctx.restore();
  };
}
