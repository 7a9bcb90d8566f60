// The 6-DOF panel's figures against time (the contract's sim-fig-alpha,
// sim-fig-rates, sim-fig-altitude): charts of figures/chart.js, one y axis per
// unit, fed with a simulation's history. The Trainer tab draws a trainer
// flight's history on the same figures under its own test ids (trainer-fig-…),
// with a figure of its cockpit instruments added.
import { createChart } from '../figures/chart.js';
import { QUANTITY_COLOURS } from '../figures/series_style.js';
import { fmt } from '../ui/format.js';
import { historyColumns, outsideStretches } from '../transforms.js';

// Each figure's y axes [scale, label] (a second one, of another unit, on the
// right) and its series [history column, label with unit, scale].
const FIGURES = [
  { id: 'alpha', title: 'Angle of attack and sideslip', axes: [['deg', 'angle (deg)']],
    series: [['alpha_deg', 'α (deg)', 'deg'], ['beta_deg', 'β (deg)', 'deg']] },
  { id: 'rates', title: 'Body rates and spin rate', axes: [['rad/s', 'body rate (rad/s)'], ['nd', 'Ω̄ = Ωb/2V (–)']],
    series: [['p_rad_s', 'p (rad/s)', 'rad/s'], ['q_rad_s', 'q (rad/s)', 'rad/s'], ['r_rad_s', 'r (rad/s)', 'rad/s'],
      ['omega_b_2v', 'Ω̄ (–)', 'nd']] },
  { id: 'altitude', title: 'Altitude and attitude', axes: [['m', 'altitude (m)'], ['deg', 'attitude (deg)']],
    series: [['altitude_m', 'h (m)', 'm'], ['theta_deg', 'θ (deg)', 'deg'], ['phi_deg', 'φ (deg)', 'deg']] },
];

const TIME = 't (s)';

// What the shading means, and which tables were left: the hover-free legend.
function outsideNote(stretches) {
  if (!stretches.length) return '';
  const tables = [...new Set(stretches.flatMap((s) => s.tables))];
  const seconds = stretches.reduce((sum, s) => sum + (s.to_s - s.from_s), 0);
  const first = stretches[0].from_s;
  return `Shaded: outside the aerodynamic data, the tables held at their edges (${fmt(seconds, 1)} s from ` +
    `${fmt(first, 1)} s): ${tables.join(', ')}.`;
}

function timeChart(spec, prefix) {
  const chart = createChart({
    testid: `${prefix}-fig-${spec.id}`,
    title: spec.title,
    xLabel: TIME,
    yAxes: spec.axes.map(([scale, label]) => ({ scale, label })),
    // A time history is read at the cursor: the legend says the values there.
    live: true,
    height: 260,
  });
  const series = [
    { label: TIME },
    ...spec.series.map(([, label, scale], i) => ({ label, scale, colour: QUANTITY_COLOURS[i] })),
  ];
  // columns: historyColumns' (t_s and the figure's columns; a missing one plots
  // nothing); stretches: outsideStretches', shaded, and said in the note.
  const draw = (columns, stretches) => {
    chart.setNote(outsideNote(stretches));
    return chart.update({
      series,
      data: [columns.t_s, ...spec.series.map(([column]) => columns[column] ?? [])],
      shading: stretches.map(({ from_s, to_s }) => ({ from_s, to_s })),
    });
  };
  return { root: chart.root, draw };
}

// The three figures, put in `slot`, with test ids `${prefix}-fig-alpha` … and any
// `extra` figures (specs as FIGURES') after them; draw(history) draws a GET
// …/history?format=json answer on all of them, clear() an empty one.
export function createTimeFigures(slot, { prefix = 'sim', extra = [] } = {}) {
  const charts = [...FIGURES, ...extra].map((spec) => timeChart(spec, prefix));
  slot.append(...charts.map((c) => c.root));
  const drawAll = (columns) => {
    const stretches = outsideStretches(columns);
    return Promise.all(charts.map((c) => c.draw(columns, stretches)));
  };
  return {
    draw: (history) => drawAll(historyColumns(history)),
    clear: () => drawAll({ t_s: [] }),
  };
}
