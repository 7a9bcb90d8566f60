// Uncertainty bars (value ± u) drawn over a uPlot chart by a draw hook, and a y
// range that keeps the bars inside the plot. `getBars()` gives, per data series,
// {lo[], hi[]} aligned with the data, or null for a series without uncertainties.
import uPlot from 'uplot';

export function errorBarHook(getBars) {
  return (u) => {
    const bars = getBars();
    if (!bars) return;
    const { ctx } = u;
    const cap = 3 * devicePixelRatio;
    ctx.save();
    ctx.lineWidth = devicePixelRatio;
    bars.forEach((b, i) => {
      const s = u.series[i + 1];
      if (!b || !s.show) return;
      ctx.strokeStyle = s._stroke ?? s.stroke(u, i + 1);
      ctx.beginPath();
      b.lo.forEach((lo, j) => {
        if (lo == null) return;
        const x = u.valToPos(u.data[0][j], 'x', true);
        const y0 = u.valToPos(lo, s.scale, true);
        const y1 = u.valToPos(b.hi[j], s.scale, true);
        ctx.moveTo(x, y0);
        ctx.lineTo(x, y1);
        ctx.moveTo(x - cap, y0);
        ctx.lineTo(x + cap, y0);
        ctx.moveTo(x - cap, y1);
        ctx.lineTo(x + cap, y1);
      });
      ctx.stroke();
    });
    ctx.restore();
  };
}

// The y range of the data widened to the bars' ends, padded as uPlot pads.
export function rangeWithBars(getBars) {
  return (u, dataMin, dataMax) => {
    let lo = dataMin;
    let hi = dataMax;
    for (const b of getBars() ?? []) {
      if (!b) continue;
      for (let j = 0; j < b.lo.length; j++) {
        if (b.lo[j] == null) continue;
        lo = lo == null ? b.lo[j] : Math.min(lo, b.lo[j]);
        hi = hi == null ? b.hi[j] : Math.max(hi, b.hi[j]);
      }
    }
    if (lo == null || hi == null) return [-1, 1];
    return uPlot.rangeNum(lo, hi, 0.1, true);
  };
}
