// One figure: a container carrying the test id and the redraw attributes the
// browser tests read, a title, a row for its pickers, the uPlot chart and a note.
// Every figure of the page is one: the dataset view's against Ω̄ or α, and the
// 6-DOF panel's against time (several y axes, one per unit).
// The chart is made once and fed with setData while its series stay the same
// (recreating a uPlot costs far more than a redraw); it is rebuilt only when the
// set of series changes.
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import './chart.css';

import { barCount, plottedPoints, sameValues } from '../transforms.js';
import { el } from '../ui/dom.js';
import { errorBarHook, rangeWithBars } from './error_bars.js';
import { shadingHook } from './shading.js';
import { seriesOptions } from './series_style.js';

const fallbackWidth = 640;

function figureShell(testid, title) {
  const parts = {
    title: el('h3', { class: 'chart-title' }, title),
    controls: el('div', { class: 'chart-controls' }),
    plot: el('div', { class: 'chart-plot' }),
    note: el('p', { class: 'chart-note' }),
  };
  parts.root = el(
    'figure',
    {
      class: 'chart', 'data-testid': testid, 'data-series': '[]', 'data-points': 0, 'data-bars': 0, 'data-shaded': 0,
      'data-redraws': 0,
    },
    parts.title,
    parts.controls,
    parts.plot,
    parts.note,
  );
  return parts;
}

// The browser tests read what was drawn from these, never from the canvas.
function markDrawn(root, u, bars, shading, redraws) {
  root.dataset.series = JSON.stringify(u.series.map((s) => s.label));
  root.dataset.points = String(plottedPoints(u.data));
  root.dataset.bars = String(barCount(bars));
  root.dataset.shaded = String(shading?.length ?? 0);
  root.dataset.redraws = String(redraws);
}

// The y axes ({scale, label}): the first on the left with the grid, a second (a
// quantity of another unit) on the right, without grid lines of its own. Every
// y scale is ranged to include the error bars.
function yAxesOptions(yAxes, bars) {
  const axes = yAxes.map((a, i) => ({
    scale: a.scale,
    label: a.label,
    labelSize: 22,
    size: 62,
    side: i === 0 ? 3 : 1,
    grid: { show: i === 0 },
  }));
  const scales = Object.fromEntries(yAxes.map((a) => [a.scale, { range: rangeWithBars(bars) }]));
  return { axes, scales };
}

// bars() and shading() are read at each draw, not when the chart is made: setData
// keeps the chart and its hooks but brings new ones. `live`: the legend follows the cursor.
function chartOptions({ width, height, legend, live, xLabel, yAxes, series, bars, shading, drawn }) {
  const y = yAxesOptions(yAxes, bars);
  return {
    width,
    height,
    legend: { show: legend, live },
    scales: { x: { time: false }, ...y.scales },
    axes: [{ label: xLabel, labelSize: 22 }, ...y.axes],
    series: series.map((s, i) => (i === 0 ? { label: s.label } : seriesOptions(s, { symbols: legend }))),
    hooks: { drawClear: [shadingHook(shading)], draw: [errorBarHook(bars), drawn] },
  };
}

// Two plots with the same key can share a chart: only their values differ.
const seriesKeyOf = (plot, yLabel) =>
  JSON.stringify([plot.yLabel ?? yLabel, ...plot.series.map((s) => [s.label, s.shape, s.hue, s.scale, s.colour])]);

// `legend: false` for a family of many curves (Fig. 3's β's): then the note says
// what the colours are, and the curves are drawn without their point symbols.
// `yAxes` ([{scale, label}], series naming their `scale`) for quantities of more
// than one unit; else one axis, `yLabel`, on scale y, which a plot's yLabel renames.
export function createChart({ testid, title, xLabel, yLabel: initialYLabel, yAxes, legend = true, live = false, height = 300 }) {
  const fig = figureShell(testid, title);

  let chart = null;
  let yLabel = initialYLabel;
  let seriesKey = '';
  let bars = null;
  let shading = null;
  let redraws = 0;
  let waiting = [];

  const width = () => fig.plot.clientWidth || fallbackWidth;

  function drawn(u) {
    redraws += 1;
    markDrawn(fig.root, u, bars, shading, redraws);
    const done = waiting;
    waiting = [];
    for (const resolve of done) resolve();
  }

  function build(plot) {
    chart?.destroy();
    if (plot.yLabel) yLabel = plot.yLabel;
    const axes = yAxes ?? [{ scale: 'y', label: yLabel }];
    const options = chartOptions({
      width: width(), height, legend, live, xLabel, yAxes: axes, series: plot.series, bars: () => bars,
      shading: () => shading, drawn,
    });
    chart = new uPlot(options, plot.data, fig.plot);
  }

  new ResizeObserver(() => {
    if (chart && Math.abs(chart.width - width()) > 1) chart.setSize({ width: width(), height });
  }).observe(fig.plot);

  return {
    root: fig.root,
    controls: fig.controls,
    setTitle(text) {
      fig.title.textContent = text;
    },
    setNote(text) {
      fig.note.textContent = text;
    },
    // Draws `plot` ({series, data, bars?, shading?, yLabel?}; shading: x stretches
    // [{from_s, to_s}] shaded behind the curves); resolves once the chart has drawn
    // it. A new y label, like new series, needs a new chart.
    update(plot) {
      const key = seriesKeyOf(plot, yLabel);
      const sameShading = JSON.stringify(plot.shading ?? null) === JSON.stringify(shading);
      // Most events change a few figures only (a point at one α leaves the others'
      // curves as they were): a figure whose series and values are the ones drawn
      // costs nothing. The test attributes keep counting real redraws.
      if (chart && key === seriesKey && sameValues(plot.data, chart.data) && sameValues(plot.bars ?? null, bars) &&
          sameShading) {
        return Promise.resolve();
      }
      bars = plot.bars ?? null;
      shading = plot.shading ?? null;
      const done = new Promise((resolve) => waiting.push(resolve));
      if (chart && key === seriesKey) {
        // batch() commits now instead of on the next microtask: the redraw is over
        // when this returns, so its time is measured where it happens.
        chart.batch(() => chart.setData(plot.data));
      } else {
        seriesKey = key;
        build(plot);
      }
      return done;
    },
  };
}
