// The data transforms on small hand-made inputs whose answers are worked out here.
import { test } from 'node:test';
import assert from 'node:assert/strict';

import {
  alignSeries,
  buildupPlot,
  coefficientPlot,
  conditionAlphas,
  conditionBetas,
  curveAlphas,
  directionsOf,
  equilibriumPlot,
  barCount,
  errorBarExtents,
  eventPoint,
  historyColumns,
  outsideStretches,
  sameValues,
  fig2Plot,
  fig3Plot,
  fig4Plot,
  inputOfField,
  interpolateAt,
  massCaseBody,
  plottedPoints,
  pointKey,
  selectCondition,
  uncertaintyOf,
  unseenPoints,
} from '../../src/transforms.js';

const close = (a, b, tol = 1e-12) => assert.ok(Math.abs(a - b) <= tol, `${a} is not ${b}`);

const emptyCurves = () => ({ fig2: [], fig3: [], fig4: [], equilibria: [] });

function prediction() {
  const right = emptyCurves();
  const left = emptyCurves();
  right.fig2 = [
    { alpha_deg: 30, beta_deg: 0, omega_b_2v: [0, 0.1, 0.2], cm_aero: [-0.5, -0.6, -0.7], cm_inertial: [0, -0.2, -0.8] },
    { alpha_deg: 40, beta_deg: 0, omega_b_2v: [0, 0.1], cm_aero: [-0.4, -0.5], cm_inertial: [0, -0.3] },
  ];
  left.fig2 = [{ alpha_deg: 30, beta_deg: 0, omega_b_2v: [-0.1, 0], cm_aero: [-0.55, -0.5], cm_inertial: [-0.25, 0] }];
  right.fig3 = [
    { beta_deg: -5, alpha_deg: [30, 40], omega_b_2v: [0.14, 0.15] },
    { beta_deg: 5, alpha_deg: [40, 50], omega_b_2v: [0.16, 0.17] },
  ];
  right.fig4 = [{ alpha_deg: 30, beta_deg: [-5, 0, 5], cl_aero: [0.01, 0, -0.01], cl_inertial: [-0.02, 0, 0.02] }];
  right.equilibria = [
    { alpha_deg: 40, beta_deg: -6, omega_b_2v: 0.15, cn_aero: 0.01, cn_inertial: 0.0 },
    { alpha_deg: 30, beta_deg: -4, omega_b_2v: 0.14, cn_aero: -0.01, cn_inertial: 0.0 },
  ];
  left.equilibria = [{ alpha_deg: 30, beta_deg: 4, omega_b_2v: -0.14, cn_aero: 0.01, cn_inertial: 0.0 }];
  return { modes: [], curves: { right, left } };
}

test('alignSeries puts each curve on the sorted union of x with null where it has no value', () => {
  const data = alignSeries([
    { x: [2, 0], y: [20, 0] },
    { x: [1, 2], y: [11, 12] },
  ]);
  assert.deepEqual(data, [
    [0, 1, 2],
    [0, null, 20],
    [null, 11, 12],
  ]);
});

test('plottedPoints counts the values of every series but x', () => {
  assert.equal(plottedPoints([[0, 1, 2], [1, null, 3], [null, null, 4]]), 3);
});

test('interpolateAt is linear between neighbours and null outside the curve', () => {
  close(interpolateAt([0, 10], [1, 3], 2.5), 1.5);
  assert.equal(interpolateAt([0, 10], [1, 3], 11), null);
  assert.equal(interpolateAt([0, 10], [1, null], 5), null);
});

test('directionsOf expands both', () => {
  assert.deepEqual(directionsOf('both'), ['right', 'left']);
  assert.deepEqual(directionsOf('left'), ['left']);
});

test('fig2Plot gives Cm aero and inertial of the chosen α for each direction on one Ω̄ axis', () => {
  const plot = fig2Plot(prediction(), ['right', 'left'], 30.004);
  assert.deepEqual(
    plot.series.map((s) => s.label),
    ['Ω̄', 'Cm aero right', 'Cm inertial right', 'Cm aero left', 'Cm inertial left'],
  );
  assert.deepEqual(plot.data[0], [-0.1, 0, 0.1, 0.2]);
  assert.deepEqual(plot.data[1], [null, -0.5, -0.6, -0.7]);
  assert.deepEqual(plot.data[4], [-0.25, 0, null, null]);
  assert.equal(plot.series[2].dashed, true);
});

test('fig2Plot keeps its series when a direction has no curve at that α', () => {
  const plot = fig2Plot(prediction(), ['right', 'left'], 40);
  assert.equal(plot.series.length, 5);
  assert.deepEqual(plot.data[3], [null, null]);
  assert.deepEqual(curveAlphas(prediction(), ['right', 'left'], 'fig2'), [30, 40]);
});

test('fig3Plot gives one Ω̄ curve per β against α, coloured from the lowest to the highest β', () => {
  const plot = fig3Plot(prediction(), ['right']);
  assert.deepEqual(plot.data, [
    [30, 40, 50],
    [0.14, 0.15, null],
    [null, 0.16, 0.17],
  ]);
  assert.deepEqual(
    plot.series.slice(1).map((s) => s.hue),
    [0, 1],
  );
});

test('fig4Plot gives Cl aero and inertial against β at the chosen α', () => {
  const plot = fig4Plot(prediction(), ['right'], 30);
  assert.deepEqual(plot.data, [
    [-5, 0, 5],
    [0.01, 0, -0.01],
    [-0.02, 0, 0.02],
  ]);
});

test('equilibriumPlot sorts the equilibria by α and marks stable modes as squares, unstable as circles', () => {
  const p = prediction();
  const modes = [
    { direction: 'right', alpha_deg: 35, beta_deg: -5, omega_b_2v: 0.145, stable: true },
    { direction: 'left', alpha_deg: 32, beta_deg: 5, omega_b_2v: -0.15, stable: false },
  ];
  const fig5 = equilibriumPlot(p, ['right'], modes, 5);
  assert.deepEqual(
    fig5.series.map((s) => s.label),
    ['α', 'β eq right', 'stable mode', 'unstable equilibrium'],
  );
  assert.deepEqual(fig5.data, [
    [30, 35, 40],
    [-4, null, -6],
    [null, -5, null],
    [null, null, null],
  ]);
  assert.equal(fig5.series[2].shape, 'square');
  assert.equal(fig5.series[3].shape, 'circle');

  // Fig. 7: the mode sits on the aerodynamic Cn curve, interpolated at its α.
  const fig7 = equilibriumPlot(p, ['right'], modes, 7);
  assert.deepEqual(fig7.data[0], [30, 35, 40]);
  close(fig7.data[3][1], 0);
  assert.deepEqual(fig7.data[2], [0, null, 0]);

  // Both directions: α 30, 32 (the left mode), 35, 40.
  const fig6 = equilibriumPlot(p, ['right', 'left'], modes, 6);
  assert.deepEqual(fig6.data[0], [30, 32, 35, 40]);
  assert.deepEqual(fig6.data[4], [null, -0.15, null, null]);
});

test('uncertaintyOf propagates CL and CD from the body axes', () => {
  const p = { alpha_deg: 90, beta_deg: 0, uncertainty: { CX: 0.3, CY: 0.2, CZ: 0.4, Cl: 1, Cm: 2, Cn: 3 } };
  // At α 90°, β 0: CL = CX, CD = −CZ.
  close(uncertaintyOf(p, 'CL'), 0.3);
  close(uncertaintyOf(p, 'CD'), 0.4);
  close(uncertaintyOf({ ...p, alpha_deg: 0 }, 'CL'), 0.4);
  assert.equal(uncertaintyOf(p, 'Cm'), 2);
  assert.equal(uncertaintyOf({ uncertainty: null }, 'Cm'), null);
});

test('errorBarExtents spans value ± u and leaves out points with no uncertainty', () => {
  assert.deepEqual(errorBarExtents([1, 2, null], [0.5, null, 1]), { lo: [0.5, null, null], hi: [1.5, null, null] });
});

const point = (alpha, beta, omega, cm, u = null) => ({
  alpha_deg: alpha,
  beta_deg: beta,
  omega_b_2v: omega,
  CX: 0,
  CY: 0,
  CZ: 0,
  Cl: 0,
  Cm: cm,
  Cn: 0,
  CL: 0,
  CD: 0,
  uncertainty: u == null ? null : { CX: u, CY: u, CZ: u, Cl: u, Cm: u, Cn: u },
});

test('selectCondition keeps the points within 0.01° of α and β and combines repeats', () => {
  const pts = [
    point(30, 0, 0.2, -0.4, 0.03),
    point(30.005, 0, 0.2, -0.6, 0.04),
    point(30, 0, 0.1, -0.2),
    point(30, 0, 0.1, -0.3),
    point(30.02, 0, 0.1, 9),
    point(30, 4, 0.1, 9),
    point(30, 0, 0.3, -0.9),
  ];
  const rows = selectCondition(pts, 30, 0, 'Cm');
  assert.deepEqual(
    rows.map((r) => r.omega_b_2v),
    [0.1, 0.2, 0.3],
  );
  close(rows[0].value, -0.25);
  // Repeats with no uncertainty: standard error of the scatter, sd 0.0707 / √2 = 0.05.
  close(rows[0].u, 0.05, 1e-12);
  // Repeats with uncertainties 0.03 and 0.04: √(0.03² + 0.04²) / 2 = 0.025.
  close(rows[1].value, -0.5);
  close(rows[1].u, 0.025);
  assert.equal(rows[2].u, null);
});

test('coefficientPlot overlays tables on one Ω̄ axis with bars only where there are uncertainties', () => {
  const plot = coefficientPlot(
    [
      { label: 'neutral', points: [point(30, 0, 0, -0.1, 0.01), point(30, 0, 0.1, -0.2, 0.02)] },
      { label: 'pro-spin', points: [point(30, 0, 0.2, -0.3)] },
    ],
    'Cm',
    30,
    0,
  );
  assert.deepEqual(plot.data, [
    [0, 0.1, 0.2],
    [-0.1, -0.2, null],
    [null, null, -0.3],
  ]);
  assert.equal(plot.bars[1], null);
  close(plot.bars[0].lo[1], -0.22);
  close(plot.bars[0].hi[0], -0.09);
  assert.equal(plot.bars[0].lo[2], null);
});

test('conditionAlphas and conditionBetas list the tested angles', () => {
  const pts = [point(30, 0, 0, 0), point(30, -4, 0, 0), point(40, 8, 0, 0), point(30.001, 0, 0.1, 0)];
  assert.deepEqual(conditionAlphas(pts), [30, 40]);
  assert.deepEqual(conditionBetas(pts, 30), [-4, 0]);
});

test('buildupPlot gives the base total then each increment, named by what it adds', () => {
  const member = (id, name, cm, increment = null, base = null, adds = null) => ({
    configuration_id: id,
    name,
    Cm: cm,
    uncertainty: null,
    increment,
    base_configuration_id: base,
    adds,
  });
  const buildup = {
    configurations: [
      { id: 1, name: 'B' },
      { id: 2, name: 'BW' },
    ],
    conditions: [0.2, 0].map((w) => ({
      alpha_deg: 30,
      beta_deg: 0,
      omega_b_2v: w,
      configurations: [
        member(1, 'B', -0.1 - w),
        member(2, 'BW', -0.3 - w, { Cm: -0.2, uncertainty: { Cm: 0.01 } }, 1, 'W'),
      ],
    })),
  };
  buildup.conditions.push({ alpha_deg: 40, beta_deg: 0, omega_b_2v: 0, configurations: [member(1, 'B', 5)] });
  const plot = buildupPlot(buildup, 'Cm', 30, 0);
  assert.deepEqual(
    plot.series.map((s) => s.label),
    ['Ω̄', 'Cm B', 'ΔCm W = BW − B'],
  );
  assert.deepEqual(plot.data[0], [0, 0.2]);
  close(plot.data[1][1], -0.3);
  assert.deepEqual(plot.data[2], [-0.2, -0.2]);
  assert.equal(plot.bars[0], null);
  close(plot.bars[1].hi[0], -0.19);
});

test('eventPoint reads the coefficients a point event carries and ignores points without them', () => {
  const ev = { run_id: 3, seq: 7, alpha_deg: 30, beta_deg: 0, omega_b_2v: 0.1, CX: 1, CY: 2, CZ: 3, Cl: 4, Cm: 5, Cn: 6, CL: 7, CD: 8, uncertainty: null };
  assert.deepEqual(eventPoint(ev), {
    alpha_deg: 30,
    beta_deg: 0,
    omega_b_2v: 0.1,
    uncertainty: null,
    CX: 1,
    CY: 2,
    CZ: 3,
    Cl: 4,
    Cm: 5,
    Cn: 6,
    CL: 7,
    CD: 8,
  });
  assert.equal(eventPoint({ run_id: 3, seq: 0, kind: 'zero' }), null);
});

test('unseenPoints keeps each new event point once and drops those the table already has', () => {
  const a = point(30, 0, 0.1, -0.2);
  const b = point(30, 0, 0.2, -0.3);
  const seen = new Set([pointKey(a)]);
  assert.deepEqual(unseenPoints(seen, [{ ...a }, b, { ...b }]), [b]);
  assert.equal(seen.size, 1);
  // A point read from the table and the same point from its event have one key.
  assert.equal(pointKey(eventPoint({ ...a, run_id: 1, seq: 4, kind: 'rotary' })), pointKey(a));
  assert.notEqual(pointKey(point(30, 0, 0.1, -0.21)), pointKey(a));
});

test('massCaseBody reads the editor into the predict body and names the input that is not a number', () => {
  const texts = {
    'mc-mass-kg': '26.2',
    'mc-ixx': '1.66',
    'mc-iyy': '6.31',
    'mc-izz': '7.57',
    'mc-ixz': '0.37',
    'mc-cg-x': '0.22',
    'mc-altitude-m': '1219.2',
  };
  assert.deepEqual(massCaseBody('edited', texts).body, {
    name: 'edited',
    mass_kg: 26.2,
    ixx_kg_m2: 1.66,
    iyy_kg_m2: 6.31,
    izz_kg_m2: 7.57,
    ixz_kg_m2: 0.37,
    cg_x_frac_chord: 0.22,
    altitude_m: 1219.2,
  });
  const bad = massCaseBody('edited', { ...texts, 'mc-iyy': 'six' });
  assert.equal(bad.error.input, 'mc-iyy');
  assert.match(bad.error.message, /iyy_kg_m2/);
  assert.equal(massCaseBody('edited', { ...texts, 'mc-cg-x': ' ' }).error.input, 'mc-cg-x');
});

test('inputOfField maps a problem field back to its input', () => {
  assert.equal(inputOfField('iyy_kg_m2'), 'mc-iyy');
  assert.equal(inputOfField('mass_case.altitude_m'), 'mc-altitude-m');
  assert.equal(inputOfField('name'), null);
});

test('sameValues compares plot data and bars member by member', () => {
  const data = [[0, 0.1, 0.2], [1, null, 3], [NaN, 2, 4]];
  assert.equal(sameValues(data, data.map((s) => [...s])), true, 'a copy');
  assert.equal(sameValues(data, [[0, 0.1, 0.2], [1, null, 3], [NaN, 2, 4.000000000000001]]), false, 'one ulp');
  assert.equal(sameValues(data, [[0, 0.1, 0.2], [1, undefined, 3], [NaN, 2, 4]]), false, 'null is not undefined');
  assert.equal(sameValues(data, data.slice(0, 2)), false, 'a series fewer');
  assert.equal(sameValues([[0, 1]], [[0, 1, 2]]), false, 'a point more');
  assert.equal(sameValues([0], [-0]), false);
  const bars = [{ lo: [1, null], hi: [2, null] }, null];
  assert.equal(sameValues(bars, [{ lo: [1, null], hi: [2, null] }, null]), true);
  assert.equal(sameValues(bars, [{ lo: [1, null], hi: [2, 0] }, null]), false);
  assert.equal(sameValues(bars, [{ lo: [1, null] }, null]), false, 'a member missing');
  assert.equal(sameValues(null, null), true);
  assert.equal(sameValues(null, []), false);
  assert.equal(sameValues({ a: [1] }, [[1]]), false, 'an object is not an array');
});

test('barCount counts the bars a plot draws: points with an uncertainty, over every series', () => {
  assert.equal(barCount(null), 0);
  assert.equal(barCount([null, null]), 0);
  const bars = [errorBarExtents([1, 2, null], [0.5, null, 1]), null, errorBarExtents([3, 4], [0.1, 0.2])];
  assert.equal(barCount(bars), 3);
});

test('a history of columns and rows becomes one array per column, nulls kept', () => {
  const columns = historyColumns({ columns: ['t_s', 'alpha_deg'], rows: [[0, 10], [0.05, null], [0.1, 12]] });
  assert.deepEqual(columns, { t_s: [0, 0.05, 0.1], alpha_deg: [10, null, 12] });
});

test('outsideStretches: runs of rows outside the data, each row counting until the next, with the tables left', () => {
  const columns = historyColumns({
    columns: ['t_s', 'outside_data', 'outside_tables'],
    rows: [[0, 0, ''], [1, 1, 'static'], [2, 1, 'static;rotary'], [3, 0, ''], [4, 1, 'yaw rate'], [5, 1, 'yaw rate']],
  });
  assert.deepEqual(outsideStretches(columns), [
    { from_s: 1, to_s: 3, tables: ['static', 'rotary'] },
    { from_s: 4, to_s: 5, tables: ['yaw rate'] }, // the last row counts for nothing
  ]);
  // A history stored before the envelope was tracked has no such column.
  assert.deepEqual(outsideStretches(historyColumns({ columns: ['t_s'], rows: [[0], [1]] })), []);
});
