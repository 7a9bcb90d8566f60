// Pure functions from the API's JSON to what the figures plot. A plot is
// {series, data}: series[0] names x, series[i] describes data[i] (label, shape
// 'line' | 'square' | 'circle', direction, dashed, hue in [0, 1]); data is uPlot's
// aligned form [xs, ys1, ys2, ...] with null where a series has no value at that x.

export const COEFFICIENTS = ['CX', 'CY', 'CZ', 'Cl', 'Cm', 'Cn', 'CL', 'CD'];
// Angles match to 0.01° and Ω̄ to 0.0001, as the server matches build-up conditions.
const ANGLE_TOLERANCE_DEG = 0.01;
const OMEGA_STEP = 1e-4;

const rad = Math.PI / 180;
const near = (a, b) => Math.abs(a - b) <= ANGLE_TOLERANCE_DEG + 1e-9;

export function directionsOf(choice) {
  return choice === 'both' ? ['right', 'left'] : [choice];
}

// Curves {x[], y[]} on one x axis: the union of their x, sorted, each y at its own x.
export function alignSeries(curves) {
  const xs = [...new Set(curves.flatMap((c) => c.x))].sort((a, b) => a - b);
  const at = new Map(xs.map((x, i) => [x, i]));
  const ys = curves.map((c) => {
    const y = new Array(xs.length).fill(null);
    c.x.forEach((x, i) => {
      y[at.get(x)] = c.y[i] ?? null;
    });
    return y;
  });
  return [xs, ...ys];
}

function plotOf(xLabel, entries) {
  return {
    series: [{ label: xLabel }, ...entries.map((e) => e.series)],
    data: alignSeries(entries.map((e) => e.curve)),
  };
}

// Number of values drawn over all series (x excluded).
export function plottedPoints(data) {
  let n = 0;
  for (let s = 1; s < data.length; s++) for (const v of data[s]) if (v != null) n++;
  return n;
}

// Linear interpolation in a curve sorted by x; null outside it.
export function interpolateAt(xs, ys, x) {
  for (let i = 0; i + 1 < xs.length; i++) {
    if (x >= xs[i] && x <= xs[i + 1] && ys[i] != null && ys[i + 1] != null) {
      const t = xs[i + 1] === xs[i] ? 0 : (x - xs[i]) / (xs[i + 1] - xs[i]);
      return ys[i] + t * (ys[i + 1] - ys[i]);
    }
  }
  return xs.length === 1 && xs[0] === x ? ys[0] : null;
}

const uniqueSorted = (values) => [...new Set(values)].sort((a, b) => a - b);

// The α's one of Figs. 2 and 4 has for the directions shown.
export function curveAlphas(prediction, directions, fig) {
  return uniqueSorted(directions.flatMap((d) => prediction.curves[d][fig].map((f) => f.alpha_deg)));
}

// A moment's aerodynamic and inertial curves at one α, the slice `fig` of the
// curves keeps per α: Fig. 2 (Cm against Ω̄, β nearest 0) and Fig. 4 (Cl against β
// on the pitch equilibrium).
function momentSlicePlot(prediction, directions, alphaDeg, { fig, xLabel, xKey, name, aeroKey, inertialKey }) {
  return plotOf(
    xLabel,
    directions.flatMap((d) => {
      const f = prediction.curves[d][fig].find((c) => near(c.alpha_deg, alphaDeg));
      const x = f ? f[xKey] : [];
      return [
        { series: { label: `${name} aero ${d}`, shape: 'line', direction: d }, curve: { x, y: f ? f[aeroKey] : [] } },
        {
          series: { label: `${name} inertial ${d}`, shape: 'line', direction: d, dashed: true },
          curve: { x, y: f ? f[inertialKey] : [] },
        },
      ];
    }),
  );
}

// Fig. 2: Cm aerodynamic and inertial against Ω̄ at one α (β nearest 0).
export const fig2Plot = (prediction, directions, alphaDeg) =>
  momentSlicePlot(prediction, directions, alphaDeg,
    { fig: 'fig2', xLabel: 'Ω̄', xKey: 'omega_b_2v', name: 'Cm', aeroKey: 'cm_aero', inertialKey: 'cm_inertial' });

// Fig. 3: Ω̄ of pitch equilibrium against α, one curve per β (colour by β, left dashed).
export function fig3Plot(prediction, directions) {
  const betas = uniqueSorted(directions.flatMap((d) => prediction.curves[d].fig3.map((f) => f.beta_deg)));
  const hue = (b) => (betas.length > 1 ? betas.indexOf(b) / (betas.length - 1) : 0);
  return plotOf(
    'α',
    directions.flatMap((d) =>
      prediction.curves[d].fig3.map((f) => ({
        series: { label: `${d} β ${f.beta_deg}°`, shape: 'line', direction: d, dashed: d === 'left', hue: hue(f.beta_deg) },
        curve: { x: f.alpha_deg, y: f.omega_b_2v },
      })),
    ),
  );
}

// Fig. 4: Cl aerodynamic and inertial against β at one α, on the pitch equilibrium.
export const fig4Plot = (prediction, directions, alphaDeg) =>
  momentSlicePlot(prediction, directions, alphaDeg,
    { fig: 'fig4', xLabel: 'β', xKey: 'beta_deg', name: 'Cl', aeroKey: 'cl_aero', inertialKey: 'cl_inertial' });

const byAlpha = (eq) => [...eq].sort((a, b) => a.alpha_deg - b.alpha_deg);

// Figs. 5, 6 and 7 read the equilibria along α: `fig` is 5 (β_eq), 6 (Ω̄_eq) or 7
// (Cn aerodynamic and inertial). Modes are marked, stable as squares and unstable
// as circles; on Fig. 7 at the aerodynamic curve, where the two curves cross.
export function equilibriumPlot(prediction, directions, modes, fig) {
  const lines = {
    5: [['beta_deg', 'β eq']],
    6: [['omega_b_2v', 'Ω̄ eq']],
    7: [
      ['cn_aero', 'Cn aero'],
      ['cn_inertial', 'Cn inertial'],
    ],
  }[fig];
  const entries = directions.flatMap((d) => {
    const eq = byAlpha(prediction.curves[d].equilibria);
    return lines.map(([key, name], i) => ({
      series: { label: `${name} ${d}`, shape: 'line', direction: d, dashed: i === 1 },
      curve: { x: eq.map((e) => e.alpha_deg), y: eq.map((e) => e[key]) },
    }));
  });
  const markerValue = (m) => {
    if (fig === 5) return m.beta_deg;
    if (fig === 6) return m.omega_b_2v;
    const eq = byAlpha(prediction.curves[m.direction].equilibria);
    return interpolateAt(
      eq.map((e) => e.alpha_deg),
      eq.map((e) => e.cn_aero),
      m.alpha_deg,
    );
  };
  for (const stable of [true, false]) {
    const shown = modes.filter((m) => m.stable === stable && directions.includes(m.direction));
    entries.push({
      series: { label: stable ? 'stable mode' : 'unstable equilibrium', shape: stable ? 'square' : 'circle' },
      curve: { x: shown.map((m) => m.alpha_deg), y: shown.map(markerValue) },
    });
  }
  return plotOf('α', entries);
}

// One coefficient's standard uncertainty. CL and CD have none stored: they are
// propagated from CX, CY, CZ through the wind-axis transform (docs/DESIGN.md), taking
// the body-axis errors as independent.
export function uncertaintyOf(p, coef, alphaDeg = p.alpha_deg, betaDeg = p.beta_deg) {
  const u = p.uncertainty;
  if (!u) return null;
  if (coef !== 'CL' && coef !== 'CD') return u[coef] ?? null;
  const sa = Math.sin(alphaDeg * rad);
  const ca = Math.cos(alphaDeg * rad);
  const sb = Math.sin(betaDeg * rad);
  const cb = Math.cos(betaDeg * rad);
  const terms = coef === 'CL' ? [sa * u.CX, ca * u.CZ] : [ca * cb * u.CX, sb * u.CY, sa * cb * u.CZ];
  return Math.hypot(...terms);
}

// How many bars a plot's `bars` (per series {lo, hi} or null) draws.
export const barCount = (bars) => (bars ?? []).reduce((n, b) => n + (b ? b.lo.filter((v) => v != null).length : 0), 0);

// Bars from value − u to value + u; no bar where there is no uncertainty.
export function errorBarExtents(values, uncertainties) {
  const lo = values.map((v, i) => (v == null || uncertainties[i] == null ? null : v - uncertainties[i]));
  const hi = values.map((v, i) => (v == null || uncertainties[i] == null ? null : v + uncertainties[i]));
  return { lo, hi };
}

// The points of a table at one α and β, a coefficient against Ω̄: repeats at one
// Ω̄ are combined as the server combines them (mean; uncertainty √Σu²/n, or the
// scatter's standard error when a repeat has none).
export function selectCondition(points, alphaDeg, betaDeg, coef) {
  const groups = new Map();
  for (const p of points) {
    if (!near(p.alpha_deg, alphaDeg) || !near(p.beta_deg, betaDeg)) continue;
    const key = Math.round(p.omega_b_2v / OMEGA_STEP);
    if (!groups.has(key)) groups.set(key, []);
    groups.get(key).push(p);
  }
  return [...groups.values()]
    .map((g) => {
      const n = g.length;
      const value = g.reduce((s, p) => s + p[coef], 0) / n;
      const us = g.map((p) => uncertaintyOf(p, coef));
      let u = null;
      if (us.every((x) => x != null)) u = Math.hypot(...us) / n;
      else if (n > 1) u = Math.sqrt(g.reduce((s, p) => s + (p[coef] - value) ** 2, 0) / (n - 1) / n);
      return { omega_b_2v: g.reduce((s, p) => s + p.omega_b_2v, 0) / n, value, u };
    })
    .sort((a, b) => a.omega_b_2v - b.omega_b_2v);
}

// Curves of {omega_b_2v, value, u} as a plot with error bars aligned to its data.
function withBars(entries) {
  const n = entries.length;
  const data = alignSeries([
    ...entries.map((e) => ({ x: e.rows.map((r) => r.omega_b_2v), y: e.rows.map((r) => r.value) })),
    ...entries.map((e) => ({ x: e.rows.map((r) => r.omega_b_2v), y: e.rows.map((r) => r.u) })),
  ]);
  const bars = data.slice(1, n + 1).map((values, i) => {
    const us = data[n + 1 + i];
    return us.some((u) => u != null) ? errorBarExtents(values, us) : null;
  });
  return { series: [{ label: 'Ω̄' }, ...entries.map((e) => e.series)], data: data.slice(0, n + 1), bars };
}

// A coefficient against Ω̄ at one α and β for each table [{label, points}].
export function coefficientPlot(tables, coef, alphaDeg, betaDeg) {
  const hue = (i) => (tables.length > 1 ? i / (tables.length - 1) : 0);
  return withBars(
    tables.map((t, i) => ({
      series: { label: t.label, shape: 'line', hue: hue(i) },
      rows: selectCondition(t.points, alphaDeg, betaDeg, coef),
    })),
  );
}

// The α's of a table, and the β's tested at one of them (for the pickers).
export function conditionAlphas(rows) {
  return uniqueSorted(rows.map((p) => Math.round(p.alpha_deg * 100) / 100));
}

export function conditionBetas(rows, alphaDeg) {
  return uniqueSorted(rows.filter((p) => near(p.alpha_deg, alphaDeg)).map((p) => Math.round(p.beta_deg * 100) / 100));
}

// The component build-up at one α and β: the total of each configuration with no
// base, then each increment (what a component adds to its base), against Ω̄.
export function buildupPlot(buildup, coef, alphaDeg, betaDeg) {
  const members = new Map();
  for (const c of buildup.conditions) {
    if (!near(c.alpha_deg, alphaDeg) || !near(c.beta_deg, betaDeg)) continue;
    for (const m of c.configurations) {
      const row = m.increment ?? m;
      if (!members.has(m.configuration_id)) members.set(m.configuration_id, { m, rows: [] });
      members.get(m.configuration_id).rows.push({
        omega_b_2v: c.omega_b_2v,
        value: row[coef],
        u: uncertaintyOf(row, coef, c.alpha_deg, c.beta_deg),
      });
    }
  }
  const names = new Map(buildup.configurations.map((c) => [c.id, c.name]));
  const list = [...members.values()];
  return withBars(
    list.map(({ m, rows }, i) => ({
      series: {
        label: m.increment ? `Δ${coef} ${m.adds} = ${m.name} − ${names.get(m.base_configuration_id)}` : `${coef} ${m.name}`,
        shape: 'line',
        hue: list.length > 1 ? i / (list.length - 1) : 0,
        dashed: !m.increment,
      },
      rows: rows.sort((a, b) => a.omega_b_2v - b.omega_b_2v),
    })),
  );
}

// A `point` event as a row of the points table, or null when it carries no
// coefficients (a zero or tare point).
export function eventPoint(ev) {
  if (typeof ev.CX !== 'number') return null;
  const p = { alpha_deg: ev.alpha_deg, beta_deg: ev.beta_deg, omega_b_2v: ev.omega_b_2v, uncertainty: ev.uncertainty };
  for (const c of COEFFICIENTS) p[c] = ev[c];
  return p;
}

// The same stored point read from the table and from its event has the same
// condition and coefficients to the last bit.
export const pointKey = (p) => `${p.alpha_deg}|${p.beta_deg}|${p.omega_b_2v}|${p.CX}|${p.CY}|${p.Cm}|${p.Cn}`;

// The incoming points whose keys are not among `seen` (the table's) nor repeated
// among themselves: an event that raced the table's fetch is not counted twice.
export function unseenPoints(seen, incoming) {
  const mine = new Set();
  return incoming.filter((p) => {
    const k = pointKey(p);
    if (seen.has(k) || mine.has(k)) return false;
    mine.add(k);
    return true;
  });
}

const massFields = [
  ['mc-mass-kg', 'mass_kg'],
  ['mc-ixx', 'ixx_kg_m2'],
  ['mc-iyy', 'iyy_kg_m2'],
  ['mc-izz', 'izz_kg_m2'],
  ['mc-ixz', 'ixz_kg_m2'],
  ['mc-cg-x', 'cg_x_frac_chord'],
  ['mc-altitude-m', 'altitude_m'],
];
export const MASS_CASE_INPUTS = massFields;

// The editor's texts (by input test id) as the body of POST …/predict, or the
// first input that is not a number.
export function massCaseBody(name, texts) {
  const body = { name };
  for (const [input, key] of massFields) {
    const text = String(texts[input] ?? '').trim();
    const v = Number(text);
    if (text === '' || !Number.isFinite(v)) return { error: { input, message: `${key} must be a number, not '${text}'` } };
    body[key] = v;
  }
  return { body };
}

// The input showing a field the server named in a problem (e.g. "iyy_kg_m2").
export function inputOfField(field) {
  const hit = massFields.find(([, key]) => field === key || String(field).endsWith(`.${key}`));
  return hit ? hit[0] : null;
}

// Whether two plots' values are the same: arrays and plain objects compared member
// by member, numbers with Object.is (so NaN is NaN, and 0 is not -0, which draws
// the same but is a different value), null and undefined as themselves.
export function sameValues(a, b) {
  if (Object.is(a, b)) return true;
  if (typeof a !== 'object' || typeof b !== 'object' || a === null || b === null) return false;
  if (Array.isArray(a) !== Array.isArray(b)) return false;
  if (Array.isArray(a)) {
    if (a.length !== b.length) return false;
    for (let i = 0; i < a.length; i++) if (!sameValues(a[i], b[i])) return false;
    return true;
  }
  const keys = Object.keys(a);
  if (keys.length !== Object.keys(b).length) return false;
  return keys.every((k) => Object.hasOwn(b, k) && sameValues(a[k], b[k]));
}

// {columns, rows} of GET …/history?format=json as one array per column.
export function historyColumns(history) {
  const out = {};
  history.columns.forEach((name, k) => {
    out[name] = history.rows.map((row) => row[k]);
  });
  return out;
}

// The stretches of a history (historyColumns' form) outside the aerodynamic data:
// runs of rows with outside_data 1, each row counting until the next (as the
// server counts outside_s), with the tables they left ("static;rotary" per row).
// [{from_s, to_s, tables: [names]}], in time order; none for a history without
// the column (stored before it was tracked).
export function outsideStretches(columns) {
  const t = columns.t_s ?? [];
  const out = columns.outside_data ?? [];
  const names = columns.outside_tables ?? [];
  const stretches = [];
  let open = null;
  for (let i = 0; i < t.length; i += 1) {
    if (out[i] === 1) {
      if (!open) {
        open = { from_s: t[i], to_s: t[i], tables: new Set() };
        stretches.push(open);
      }
      open.to_s = t[Math.min(i + 1, t.length - 1)];
      for (const n of String(names[i] ?? '').split(';')) if (n) open.tables.add(n);
    } else {
      open = null;
    }
  }
  return stretches.map((s) => ({ ...s, tables: [...s.tables] }));
}
