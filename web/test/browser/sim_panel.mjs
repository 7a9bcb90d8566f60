// Browser tests of the dashboard's 6-DOF panel against a real rotaryd (npm run
// test:browser): a simulation started from the form (its request, metrics, time
// plots and test-card verdicts), the card result while a card is being checked,
// the aerodynamics and integration fields, and a bad duration. One daemon and one
// Chromium for the file. The world is loaded through the public API before the
// page opens: the GTM T2 with its neutral, pro-spin and recovery tables. Every test
// compares the page with what the API answers. The contract is web/README.md;
// panels.mjs tests the dataset view's panels.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import {
  openWorld, waitFor, screenshot, desktop, repoRoot, tid, showPanel, loadGtmControlTables,
  PAGE_MS, requirePage, engineerPage, pageErrorLog, choose, waitForFigure,
} from './harness.mjs';

let world;
let op;
let eng;
let gtm; // the GTM T2: neutral, pro-spin-right and recovery-right datasets of "complete"
let context;
let page;
let cardDir;
const { errors: pageErrors, refusalsExpected, watch: watchErrors } = pageErrorLog();

before(async () => {
  world = await openWorld();
  op = world.daemon.api('operator');
  eng = world.daemon.api('engineer');
  gtm = await loadGtmControlTables(op);
  cardDir = mkdtempSync(path.join(tmpdir(), 'rotary-cards-'));
  context = await world.browser.newContext({ viewport: desktop });
  page = await context.newPage();
  watchErrors(page, 'page');
});

after(async () => {
  if (cardDir) rmSync(cardDir, { recursive: true, force: true });
  await world?.close();
});

/** The simulation panel's form, shown, with the GTM and its neutral dataset chosen. */
async function simulationForm(p) {
  await showPanel(p, 'simulations', 'simulation-panel');
  // The form's fields, by the contract's test ids, within the panel.
  const form = p.locator(tid('simulation-panel'));
  await waitFor('sim-start to be visible for an engineer', () => form.locator(tid('sim-start')).isVisible(), { timeoutMs: PAGE_MS });
  const aircraftSelect = form.locator(tid('sim-aircraft'));
  if ((await aircraftSelect.inputValue()) !== String(gtm.aircraftId)) await choose(aircraftSelect, gtm.aircraftId, 'sim-aircraft');
  await choose(form.locator(tid('sim-dataset')), gtm.datasets.rb_neutral, 'sim-dataset');
  return form;
}

/** Press the form's sim-start, find the simulation it created and wait for it to complete. */
async function startSimulation(form) {
  const before = new Set((await eng.get('/api/v1/simulations')).simulations.map((s) => s.id));
  await form.locator(tid('sim-start')).click();
  const id = await waitFor('a new simulation in GET /api/v1/simulations after sim-start', async () =>
    (await eng.get('/api/v1/simulations')).simulations.find((s) => !before.has(s.id))?.id, { timeoutMs: PAGE_MS });
  // The simulation takes ~10 ms once it runs; 30 s covers a queue behind another.
  const sim = await waitFor(`simulation ${id} to finish`, async () => {
    const s = await eng.get(`/api/v1/simulations/${id}`);
    return ['completed', 'failed'].includes(s.state) ? s : null;
  }, { timeoutMs: 30_000, intervalMs: 100 });
  assert.equal(sim.state, 'completed', `simulation ${id} failed: ${sim.error}`);
  return sim;
}

// Numbers as the page prints them (ui/format.js: a real minus, an en dash for no
// value): each with the decimals it was printed with; an en dash that is not
// between two numbers (as in "From–to" 1.0–2.5) is a number the API gave as null.
function printedNumbers(text) {
  return [...text.replace(/\u2212/g, '-').matchAll(/(?<!\d)\u2013(?![\d-])|-?\d+(?:\.(\d+))?/g)].map((m) =>
    (m[0] === '\u2013' ? null : { value: Number(m[0]), decimals: m[1]?.length ?? 0 }));
}

// A printed number against the API's: within half a unit of its last printed
// digit (that is all the printing keeps), plus 1e-9 relative for the binary
// representation of both.
function printedAs(shown, value) {
  if (value === null || value === undefined) return shown === null;
  if (shown === null) return false;
  return Math.abs(shown.value - value) <= 0.5 * 10 ** -shown.decimals + 1e-9 * Math.max(1, Math.abs(value));
}

// The metrics table's columns (by the header the reader sees) and the API values each prints.
const metricColumns = [
  [/^from.*to/i, (ph) => [ph.start_s, ph.end_s]],
  [/^turns$/i, (ph) => [ph.turns]],
  [/^s \/ turn/i, (ph) => [ph.seconds_per_turn]],
  [/^m \/ turn/i, (ph) => [ph.height_loss_per_turn_m]],
  [/^turn rate/i, (ph) => [ph.turn_rate_deg_s]],
  [/^α mean/, (ph) => [ph.alpha_deg.mean, ph.alpha_deg.min, ph.alpha_deg.max]],
  [/^β mean/, (ph) => [ph.beta_deg.mean, ph.beta_deg.min, ph.beta_deg.max]],
  [/^θ mean/, (ph) => [ph.theta_deg.mean, ph.theta_deg.min, ph.theta_deg.max]],
  [/^φ amplitude/, (ph) => [ph.phi_deg.amplitude]],
  [/^V mean/, (ph) => [ph.velocity_m_s.mean, ph.velocity_m_s.min, ph.velocity_m_s.max]],
  [/^outside data/i, (ph) => [ph.outside_s]],
];

/** A 5 s simulation from the neutral dataset's predicted spin, started from the form; its request checked. */
async function startFiveSecondsFromForm(p) {
  const form = await simulationForm(p);
  assert.equal(await form.locator(tid('sim-initial-kind')).inputValue(), 'mode', 'the form does not start from the predicted spin by default');
  const direction = await form.locator(tid('sim-direction')).inputValue();
  await form.locator(tid('sim-duration')).fill('5');
  const sim = await startSimulation(form);
  assert.equal(sim.aircraft_id, gtm.aircraftId);
  assert.equal(sim.request.duration_s, 5);
  assert.deepEqual(
    { kind: sim.request.initial.kind, dataset_id: sim.request.initial.dataset_id, direction: sim.request.initial.direction },
    { kind: 'mode', dataset_id: gtm.datasets.rb_neutral, direction },
    'the simulation is not from the neutral dataset\'s predicted spin',
  );
  return sim;
}

/** sim-metrics: one row per phase, every number the API's to its printed digits. */
async function checkMetrics(p, sim) {
  const metrics = p.locator(tid('sim-metrics'));
  await waitFor(`sim-metrics to show the ${sim.metrics.phases.length} phase(s) of simulation ${sim.id}`, async () =>
    (await p.locator(tid('sim-select')).inputValue()) === String(sim.id)
    && (await metrics.locator('tbody tr').count()) === sim.metrics.phases.length, { timeoutMs: PAGE_MS });
  const table = await metrics.evaluate((root) => ({
    text: root.textContent,
    head: [...root.querySelectorAll('thead th')].map((th) => th.textContent.trim()),
    rows: [...root.querySelectorAll('tbody tr')].map((tr) => [...tr.cells].map((td) => td.textContent.trim())),
  }));
  assert.ok(table.text.includes(sim.metrics.kind), `sim-metrics does not say the spin is ${sim.metrics.kind}`);
  sim.metrics.phases.forEach((ph, i) => {
    const row = table.rows[i];
    assert.equal(row[0], ph.name, `phase ${i} shown is not the API's`);
    for (const [header, values] of metricColumns) {
      const col = table.head.findIndex((h) => header.test(h));
      assert.ok(col >= 0, `sim-metrics has no column ${header} (columns: ${table.head.join(' | ')})`);
      const shown = printedNumbers(row[col]);
      const expected = values(ph);
      assert.equal(shown.length, expected.length, `${ph.name} ${table.head[col]}: "${row[col]}" is not ${expected.length} number(s)`);
      expected.forEach((v, j) => assert.ok(printedAs(shown[j], v),
        `${ph.name} ${table.head[col]}: "${row[col]}" does not print ${v}`));
    }
  });
}

/** The time plots: every column they draw, every history row. */
async function checkTimePlots(p, sim) {
  const history = await eng.get(`/api/v1/simulations/${sim.id}/history?format=json`);
  assert.equal(history.rows.length, sim.rows, 'the history has not the simulation\'s rows');
  assert.ok(history.rows.every((row) => row.every((v) => v !== null)), 'the history has nulls: count them per column');
  for (const fig of ['sim-fig-alpha', 'sim-fig-rates', 'sim-fig-altitude']) {
    const s = await waitForFigure(p, fig, `${history.rows.length} points per series`,
      (st) => st.series?.length > 1 && st.points === history.rows.length * (st.series.length - 1));
    assert.match(s.series[0], /^t\b/, `${fig}'s x is not time`);
  }
  await screenshot(p, 'panels-04-simulation');
}

/**
 * Two cards: one written for this simulation (it starts in the developed spin
 * and has no recovery input, so its developed phase is the 5 s asked for; ±0.1 s
 * is two output intervals), which passes; and the repository's GTM card, written
 * for a 40 s entry–spin–recovery flight, which this one cannot pass. Each card's
 * verdict and checks shown are those of POST /simulations/{id}/card.
 */
async function checkCards(p, sim) {
  const fiveSeconds = {
    name: 'browser test: 5 s of developed spin',
    notes: 'the simulation starts on the predicted spin and is never recovered',
    items: [{
      id: '1', test_item: 'Developed spin from the predicted mode', phase: 'developed',
      control_input: 'the neutral dataset\'s controls held',
      checks: [{ quantity: 'duration_s', min: 4.9, max: 5.1 }],
    }],
  };
  const fivePath = path.join(cardDir, 'five-seconds.json');
  writeFileSync(fivePath, JSON.stringify(fiveSeconds, null, 2));
  const cardInput = p.locator(tid('sim-card-file'));
  await waitFor('sim-card-file to be enabled for a completed simulation', () => cardInput.isEnabled(), { timeoutMs: PAGE_MS });
  const result = p.locator(tid('sim-card-result'));
  const verdicts = [];
  for (const file of [fivePath, path.join(repoRoot, 'data/cards/gtm-t2-spin-right.json')]) {
    const card = JSON.parse(readFileSync(file, 'utf8'));
    const api = await eng.post(`/api/v1/simulations/${sim.id}/card`, card);
    await cardInput.setInputFiles(file);
    let last = null;
    // Read at once: the verdict and the text naming the card change together.
    await waitFor(`sim-card-result to show ${path.basename(file)}'s result`, async () => {
      last = await result.evaluate((el) => ({ passed: el.getAttribute('data-passed'), text: el.textContent }));
      return last.passed !== null && last.text.includes(api.name);
    }, { timeoutMs: PAGE_MS }).catch((e) => {
      throw new Error(`${e.message}; shown: ${JSON.stringify(last)}`);
    });
    assert.equal(last.passed, String(api.passed), `${path.basename(file)}: data-passed is not the API's passed`);
    const checks = await result.locator(tid('card-check')).evaluateAll((rows) => rows.map((r) => ({
      item: r.getAttribute('data-item'), quantity: r.getAttribute('data-quantity'), passed: r.getAttribute('data-passed'),
    })));
    const expected = api.items.flatMap((it) => it.checks.map((c) => ({ item: it.id, quantity: c.quantity, passed: String(c.passed) })));
    assert.deepEqual(checks, expected, `${path.basename(file)}: the checks shown are not the API's`);
    verdicts.push(api.passed);
  }
  assert.deepEqual(verdicts, [true, false], 'fixture: one card passes and one fails');
  await result.scrollIntoViewIfNeeded();
  await screenshot(p, 'panels-05-simulation-card');
}

let simulation = null; // the one started from the form, once completed

test('simulation-panel: a 5 s simulation from the neutral dataset\'s spin, started from the form, shows the API\'s metrics, history and card verdicts', async () => {
  const p = await engineerPage(page, world.daemon);
  const sim = await startFiveSecondsFromForm(p);
  simulation = sim;
  await checkMetrics(p, sim);
  await checkTimePlots(p, sim);
  await checkCards(p, sim);
});

test('simulation-panel: while a card is being checked, sim-card-result carries no verdict (not the previous card\'s)', async () => {
  const p = await engineerPage(page, world.daemon);
  assert.ok(simulation, 'no simulation from the form (the previous test failed)');
  await showPanel(p, 'simulations', 'simulation-panel');
  const result = p.locator(tid('sim-card-result'));
  const cardInput = p.locator(tid('sim-card-file'));
  await waitFor('sim-card-file to be enabled', () => cardInput.isEnabled(), { timeoutMs: PAGE_MS });
  assert.notEqual(await result.getAttribute('data-passed'), null, 'fixture: a card verdict is shown (the previous test)');
  // The check is held at the network until the page's state while it waits is read.
  let release;
  const held = new Promise((resolve) => {
    release = resolve;
  });
  let arrived;
  const arrival = new Promise((resolve) => {
    arrived = resolve;
  });
  const pattern = `**/api/v1/simulations/${simulation.id}/card`;
  await p.route(pattern, async (route) => {
    arrived();
    await held;
    await route.continue();
  });
  const answered = p.waitForResponse((r) => new URL(r.url()).pathname === `/api/v1/simulations/${simulation.id}/card`,
    { timeout: PAGE_MS });
  try {
    await cardInput.setInputFiles(path.join(repoRoot, 'data/cards/gtm-t2-spin-right.json'));
    await arrival;
    const during = await result.evaluate((el) => ({ passed: el.getAttribute('data-passed'), text: el.textContent }));
    assert.equal(during.passed, null, `while "${during.text}" is shown, data-passed still says ${during.passed}`);
  } finally {
    release();
    await answered.catch(() => {});
    await p.unroute(pattern);
  }
});

test('simulation-panel: the aerodynamics and integration fields reach the request, and the history is at the output interval', async () => {
  // The aircraft's forced-oscillation tables, imported before the page reads them.
  const tables = [];
  for (const axis of ['pitch', 'roll', 'yaw']) {
    tables.push((await op.postCsv(`/api/v1/aircraft/${gtm.aircraftId}/oscillation-tables?name=osc-${axis}`,
      readFileSync(path.join(repoRoot, `data/gtm-t2/osc_${axis}_rate_increment.csv`), 'utf8'))).id);
  }
  const p = await engineerPage(page, world.daemon);
  await p.reload();
  await waitFor('the role after the reload', async () => (await p.locator(tid('role')).textContent())?.trim() === 'engineer',
    { timeoutMs: PAGE_MS });
  const form = await simulationForm(p);
  await form.locator(tid('sim-aero')).selectOption('datasets');
  await choose(form.locator(tid('sim-aero-configuration')), gtm.configurationId, 'sim-aero-configuration');
  const tablesSelect = form.locator(tid('sim-oscillation-tables'));
  // All the aircraft's tables are chosen when loaded: without them the rotary data
  // alone do not damp the motion.
  await waitFor('sim-oscillation-tables to offer and choose the three tables', async () => {
    const chosen = await tablesSelect.evaluate((s) => [...s.selectedOptions].map((o) => Number(o.value)));
    return chosen.length === 3 && tables.every((t) => chosen.includes(t));
  }, { timeoutMs: PAGE_MS });
  await form.locator(tid('sim-stepper')).selectOption('dopri5');
  assert.ok(await form.locator(tid('sim-step')).isDisabled(), 'sim-step is not disabled for DOPRI5, which chooses its own steps');
  await form.locator(tid('sim-duration')).fill('2');
  await form.locator(tid('sim-output-interval')).fill('0.1');

  const sim = await startSimulation(form);
  assert.deepEqual(sim.request.aero, {
    model: 'datasets', configuration_id: gtm.configurationId, oscillation_table_ids: tables, oscillation_offsets: 'removed',
  });
  assert.equal(sim.request.stepper, 'dopri5');
  assert.equal(sim.request.step_s, undefined, 'a step was sent for DOPRI5');
  assert.equal(sim.request.output_interval_s, 0.1);
  // DOPRI5's dense output gives rows exactly at the interval: 0, 0.1, …, 2.
  const history = await eng.get(`/api/v1/simulations/${sim.id}/history?format=json`);
  const t = history.rows.map((row) => row[history.columns.indexOf('t_s')]);
  assert.equal(t.length, 21, `${t.length} rows for 2 s at 0.1 s`);
  t.forEach((ti, i) => assert.ok(Math.abs(ti - 0.1 * i) < 1e-9, `row ${i} at ${ti} s`));
  await waitForFigure(p, 'sim-fig-alpha', `${t.length} points per series`,
    (st) => st.series?.length > 1 && st.points === t.length * (st.series.length - 1));
});

test('simulation-panel: an empty duration is refused next to its field and creates nothing; one the API refuses shows the API\'s detail there', async () => {
  const p = await engineerPage(page, world.daemon);
  const form = await simulationForm(p);
  const duration = form.locator(tid('sim-duration'));
  const posts = [];
  const onRequest = (r) => {
    if (r.method() === 'POST' && new URL(r.url()).pathname === '/api/v1/simulations') posts.push(r);
  };
  p.on('request', onRequest);
  try {
    const count = async () => (await eng.get('/api/v1/simulations')).simulations.length;
    const before = await count();
    // The error the page shows for the field: the element the field is described by
    // (aria-describedby), as a screen reader finds it.
    const fieldError = async () => {
      if ((await duration.getAttribute('aria-invalid')) !== 'true') return null;
      const by = await duration.getAttribute('aria-describedby');
      return by ? ((await p.locator(`[id="${by}"]`).textContent())?.trim() || null) : null;
    };

    await duration.fill('');
    await form.locator(tid('sim-start')).click();
    const empty = await waitFor('a field error on sim-duration after starting with it empty', fieldError, { timeoutMs: PAGE_MS });
    assert.match(empty, /duration/i, `the error "${empty}" does not name the duration`);
    assert.equal(await p.evaluate(() => document.activeElement?.getAttribute('data-testid')), 'sim-duration',
      'the focus is not on the field in error');
    // The page refused it itself: the error is shown by the handler that would
    // have sent it, so nothing can have gone out after it.
    assert.equal(posts.length, 0, 'the page sent POST /api/v1/simulations with an empty duration');
    assert.equal(await count(), before, 'a simulation was created');
    await screenshot(p, 'panels-06-simulation-empty-duration');

    // Beyond what the API takes (at most 600 s): the page sends it, the API refuses
    // it with field duration_s, and the page shows that detail next to the field.
    await duration.fill('601');
    refusalsExpected.push({ path: '/api/v1/simulations', status: 422 });
    await form.locator(tid('sim-start')).click();
    await waitFor('the POST of duration 601', () => posts.length === 1, { timeoutMs: PAGE_MS });
    const sent = posts[0].postDataJSON();
    assert.equal(sent.duration_s, 601);
    const problem = await eng.post('/api/v1/simulations', sent).then(
      (s) => assert.fail(`the API accepted duration 601 (simulation ${s.id})`),
      (e) => e.problem,
    );
    assert.equal(problem.field, 'duration_s');
    const shown = await waitFor(`sim-duration's error to be the API's "${problem.detail}"`, async () => {
      const t = await fieldError();
      return t === problem.detail ? t : null;
    }, { timeoutMs: PAGE_MS }).catch(async (e) => {
      throw new Error(`${e.message}; shown: ${JSON.stringify(await fieldError())}`);
    });
    assert.equal(shown, problem.detail);
    assert.equal(await count(), before, 'a simulation was created');
  } finally {
    p.off('request', onRequest);
    await duration.fill('5');
  }
});

test('simulation-panel: the GTM\'s recovery from the pro-spin table\'s right spin leaves its data: the plots shade where, the tables say how long', async () => {
  // Issue 14's run: on the predicted right spin of rb_prospin_right, pro-spin held,
  // recovery controls from 10 s; the motion leaves the static and rotary tables
  // (α below −5°, |β| above 45°) soon after.
  const p = await engineerPage(page, world.daemon);
  const form = await simulationForm(p);
  await choose(form.locator(tid('sim-dataset')), gtm.datasets.rb_prospin_right, 'sim-dataset');
  await form.locator(tid('sim-direction')).selectOption('right');
  await form.locator(tid('sim-duration')).fill('25');
  await form.locator(tid('sim-recovery')).fill('10');
  await form.locator(tid('sim-controls')).fill('0:-20:0:-30,10:-20:0:-30,10.5:20:0:30');
  await form.locator(tid('sim-aero')).selectOption('gtm-t2');
  await form.locator(tid('sim-outside-data')).selectOption('continue');
  await form.locator(tid('sim-ground')).fill('-500');
  const sim = await startSimulation(form);
  assert.equal(sim.request.ground_altitude_m, -500, 'the ground altitude did not reach the request');
  assert.equal(sim.request.outside_data, undefined, 'continue (the default) was sent');
  const e = sim.metrics.envelope;
  assert.ok(e.first_exit_s !== null && e.outside_s > 0, `the run did not leave its data: ${JSON.stringify(e)}`);

  // The shaded stretches are the history's runs of outside_data rows.
  const history = await eng.get(`/api/v1/simulations/${sim.id}/history?format=json`);
  const t = history.columns.indexOf('t_s');
  const out = history.columns.indexOf('outside_data');
  let stretches = 0;
  history.rows.forEach((row, i) => { if (row[out] === 1 && (i === 0 || history.rows[i - 1][out] !== 1)) stretches += 1; });
  assert.ok(stretches > 0);
  const firstOutside = history.rows.find((row) => row[out] === 1)[t];
  assert.ok(Math.abs(firstOutside - e.first_exit_s) <= 0.05 + 1e-9, `first outside row at ${firstOutside} s, first exit ${e.first_exit_s} s`);
  for (const fig of ['sim-fig-alpha', 'sim-fig-rates', 'sim-fig-altitude']) {
    const st = await waitForFigure(p, fig, `${stretches} shaded stretches`, (x) => x.shaded === stretches);
    assert.equal(st.points, history.rows.length * (st.series.length - 1), `${fig} does not draw every row`);
    const note = await p.locator(`${tid(fig)} .chart-note`).textContent();
    for (const x of e.excursions) assert.ok(note.includes(x.table), `${fig}'s note does not name ${x.table}: "${note}"`);
  }
  // The metrics: each phase's time outside (checkMetrics), the envelope line.
  await checkMetrics(p, sim);
  const line = await p.locator(tid('sim-envelope')).textContent();
  assert.match(line, /outside the aerodynamic data/);
  assert.ok(printedNumbers(line).some((n) => printedAs(n, e.first_exit_s)), `the envelope line does not give the first exit ${e.first_exit_s}: "${line}"`);
  const developed = sim.metrics.phases.find((ph) => ph.name === 'developed');
  assert.equal(developed?.beyond_data, false, 'the developed spin (0–10 s, on the data) is beyond its data');
  const rows = p.locator(`${tid('sim-metrics')} tbody tr`);
  for (let i = 0; i < sim.metrics.phases.length; i += 1) {
    assert.equal(await rows.nth(i).getAttribute('data-beyond-data'), String(sim.metrics.phases[i].beyond_data));
  }
  await screenshot(p, 'panels-05-simulation-outside-data');
});

test('the pages raised no uncaught errors', () => {
  requirePage(world.daemon);
  assert.deepEqual(pageErrors, []);
});
