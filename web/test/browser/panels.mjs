// Browser tests of the dashboard's panels that run.mjs does not cover, against a
// real rotaryd (npm run test:browser): the coefficient-vs-Ω̄ figure with its
// overlays, the component build-up, the recovery verdict, the 6-DOF panel (start,
// metrics, time plots, test card, a bad field), the two downloads, and the page
// used with the keyboard only. One daemon and one Chromium for the file. The world
// is loaded through the public API before the page opens: the GTM T2 with its
// neutral, pro-spin and recovery tables, and the trainer's build-up measured on
// the simulated rig. Every test compares the page with what the API answers.
// The contract is web/README.md.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import {
  openWorld, waitFor, screenshot, desktop, distDir, repoRoot, tid, signIn, showPanel, figureState,
  loadGtmControlTables, loadTrainerBuildup,
} from './harness.mjs';

// Conditions match as the server matches build-up conditions (openapi.json,
// GET /aircraft/{id}/buildup: α and β to 0.01°, Ω̄ to 0.0001), and as the page says
// it matches them (src/transforms.js).
const ANGLE_STEP_DEG = 0.01;
const OMEGA_STEP = 1e-4;
const near = (a, b) => Math.abs(a - b) <= ANGLE_STEP_DEG + 1e-9;

// How long the page may take to show what the API already has: a fetch or two
// from a local rotaryd (the largest, a GTM table's points, ~1.5 MB of JSON) and a
// redraw, ~100-300 ms when idle; 10 s leaves room for a loaded 2-core machine.
const PAGE_MS = 10_000;

// The α, β with one Ω̄ more than the others (see before()).
const EXTRA = { alpha: 30, beta: 5 };

let world;
let op;
let eng;
let gtm; // the GTM T2: neutral, pro-spin-right and recovery-right datasets of "complete"
let trainer; // the trainer's build-up: B, BW, BWH, BWHV
let context;
let page;
let cardDir;
const pageErrors = [];

before(async () => {
  world = await openWorld();
  op = world.daemon.api('operator');
  eng = world.daemon.api('engineer');
  gtm = await loadGtmControlTables(op);
  // BWHV is also measured at Ω̄ 0.5, which the others are not: the build-up leaves
  // those conditions out, while the BWHV dataset has them (4 Ω̄ at each α, β
  // against 3), so a figure counting the wrong table shows it. And every
  // configuration is measured at Ω̄ 0.15 at α 30°, β 5° only, so that one α, β
  // has one Ω̄ more than the others: a figure drawing another α or β shows it.
  trainer = await loadTrainerBuildup(op, {
    lastExtraRates: [0.5],
    extra: { alpha_deg: [EXTRA.alpha], beta_deg: [EXTRA.beta], omega_b_2v: [0.15] },
  });
  cardDir = mkdtempSync(path.join(tmpdir(), 'rotary-cards-'));
  context = await world.browser.newContext({ viewport: desktop, acceptDownloads: true });
  page = await context.newPage();
  watchErrors(page, 'page');
});

after(async () => {
  if (cardDir) rmSync(cardDir, { recursive: true, force: true });
  await world?.close();
});

// Requests a test makes the page send knowing the API refuses them ({path, status}):
// Chromium logs each refused response as a console error, which is then expected.
const refusalsExpected = [];

function watchErrors(p, name) {
  p.on('pageerror', (e) => pageErrors.push(`${name}: ${e.message}`));
  p.on('console', (m) => {
    if (m.type() !== 'error') return;
    const status = Number(/^Failed to load resource: the server responded with a status of (\d+)/.exec(m.text())?.[1]);
    const at = m.location()?.url ? new URL(m.location().url).pathname : null;
    if (refusalsExpected.some((r) => r.path === at && r.status === status)) return;
    pageErrors.push(`${name} console: ${m.text()}${at ? ` (${at})` : ''}`);
  });
}

function requirePage() {
  assert.ok(world.daemon.servesWeb, 'this rotaryd has no --web-dir option: rebuild it with the lead\'s web serving');
  assert.ok(existsSync(path.join(distDir, 'index.html')), `${distDir}/index.html is missing: run npm run build first`);
}

/** The shared page, signed in as an engineer (once; the later tests find it so). */
async function engineerPage() {
  requirePage();
  const role = page.locator(tid('role'));
  if (page.url().startsWith(world.daemon.baseUrl) && (await role.isVisible()) && (await role.textContent())?.trim() === 'engineer') {
    return page;
  }
  await page.goto(world.daemon.baseUrl + '/');
  await signIn(page, world.daemon.tokens.engineer, 'engineer');
  return page;
}

const optionValues = (select) => select.locator('option').evaluateAll((os) => os.map((o) => o.value));

/** Wait until a select offers `value`, then choose it. */
async function choose(select, value, what) {
  await waitFor(`${what} to offer ${value}`, async () => {
    const values = await optionValues(select);
    if (!values.includes(String(value))) throw new Error(`offered [${values}]`);
    return true;
  }, { timeoutMs: PAGE_MS });
  await select.selectOption(String(value));
}

/** Show dataset `id` in the dataset view. */
async function showDataset(p, id) {
  await showPanel(p, 'dataset', 'dataset-select');
  const select = p.locator(tid('dataset-select'));
  if ((await select.inputValue()) !== String(id)) await choose(select, id, 'dataset-select');
}

/** Wait for a figure's state to satisfy `ok`, failing with the last state seen. */
async function waitForFigure(p, testid, what, ok) {
  let last = null;
  return waitFor(`${testid}: ${what}`, async () => {
    last = await figureState(p, testid);
    return ok(last) ? last : null;
  }, { timeoutMs: PAGE_MS }).catch((e) => {
    throw new Error(`${e.message}; last ${testid} state: ${JSON.stringify(last)}`);
  });
}

/** Distinct Ω̄ (to the server's 0.0001) among `points` at α, β that carry `coef`. */
function omegasAt(points, alphaDeg, betaDeg, coef) {
  return new Set(points
    .filter((p) => near(p.alpha_deg, alphaDeg) && near(p.beta_deg, betaDeg) && Number.isFinite(p[coef]))
    .map((p) => Math.round(p.omega_b_2v / OMEGA_STEP)));
}

/** Distinct Ω̄ at α, β whose combined value has an uncertainty (every repeat has one, or there are repeats). */
function omegasWithBarsAt(points, alphaDeg, betaDeg, coef) {
  const groups = new Map();
  for (const p of points) {
    if (!near(p.alpha_deg, alphaDeg) || !near(p.beta_deg, betaDeg) || !Number.isFinite(p[coef])) continue;
    const k = Math.round(p.omega_b_2v / OMEGA_STEP);
    groups.set(k, [...(groups.get(k) ?? []), p]);
  }
  const hasU = (p) => (coef === 'CL' || coef === 'CD' ? p.uncertainty != null : p.uncertainty?.[coef] != null);
  return [...groups.values()].filter((g) => g.every(hasU) || g.length > 1).length;
}

/** The CSV filename rotaryd gives a download (Content-Disposition). */
function dispositionName(headers) {
  const cd = headers.get('content-disposition') ?? '';
  return /filename="([^"]+)"/.exec(cd)?.[1] ?? null;
}

/** GET with a bearer token: status, headers and the body's bytes. */
async function getBytes(apiPath, token) {
  const res = await fetch(new URL(apiPath, world.daemon.baseUrl), { headers: { authorization: `Bearer ${token}` } });
  return { status: res.status, headers: res.headers, body: Buffer.from(await res.arrayBuffer()) };
}

/**
 * Click (or press Enter on) a download button and compare what the browser saved
 * with GET of the same path with the same token: the same bytes, and the filename
 * rotaryd's Content-Disposition gives.
 */
async function checkDownload(p, testid, expectedPath, activate) {
  const requested = p.waitForRequest((r) => new URL(r.url()).pathname.startsWith('/api/v1/') && r.url().includes('format=csv'),
    { timeout: PAGE_MS });
  const downloaded = p.waitForEvent('download', { timeout: PAGE_MS });
  await activate();
  const request = await requested;
  const download = await downloaded;
  const url = new URL(request.url());
  assert.equal(url.pathname + url.search, expectedPath, `${testid} fetched another path than the one it stands for`);
  const token = request.headers().authorization?.replace(/^Bearer /, '');
  assert.equal(token, world.daemon.tokens.engineer, `${testid} did not send the signed-in token`);
  const saved = readFileSync(await download.path());
  const api = await getBytes(expectedPath, token);
  assert.equal(api.status, 200);
  assert.ok(saved.equals(api.body),
    `${testid}: the saved file (${saved.length} B) is not GET ${expectedPath} (${api.body.length} B)`);
  assert.ok(saved.length > 0);
  const name = dispositionName(api.headers);
  assert.ok(name, `GET ${expectedPath} names no file in Content-Disposition`);
  assert.equal(download.suggestedFilename(), name, `${testid}'s filename is not rotaryd's Content-Disposition`);
  return { saved, name };
}

test('fig-coefficient: the chosen coefficient at the chosen α and β has one point per Ω̄ the API has there; an overlay adds its dataset', async () => {
  const p = await engineerPage();
  const shown = trainer.byName.BWHV.datasetId;
  const overlay = trainer.byName.BW.datasetId;
  await showDataset(p, shown);
  const fig = p.locator(tid('fig-coefficient'));
  const shownPoints = (await eng.get(`/api/v1/datasets/${shown}/points?format=json`)).points;
  // Not the page's first coefficient (Cn) nor β (0); α first 20°, then the α with
  // one Ω̄ more: the count follows each pick, so what is drawn is what was picked.
  const coef = 'Cl';
  const { beta } = EXTRA;
  await choose(fig.locator(tid('coef-select')), coef, 'coef-select');
  const counts = {};
  for (const alpha of [20, EXTRA.alpha]) {
    await choose(fig.locator(tid('coef-alpha')), alpha, 'coef-alpha');
    await choose(fig.locator(tid('coef-beta')), beta, 'coef-beta');
    const n = omegasAt(shownPoints, alpha, beta, coef).size;
    counts[alpha] = n;
    const s = await waitForFigure(p, 'fig-coefficient', `one series of ${n} points (dataset ${shown}'s Ω̄ at α ${alpha}, β ${beta})`,
      (st) => st.series?.length === 2 && st.points === n);
    assert.equal(s.series[0], 'Ω̄', 'x is not Ω̄');
    assert.match(s.series[1], new RegExp(`#${shown}\\b`), `the series does not name the shown dataset #${shown}`);
  }
  assert.notEqual(counts[20], counts[EXTRA.alpha], `fixture: α 20 and α ${EXTRA.alpha} should differ in Ω̄ count`);
  const alpha = EXTRA.alpha;
  const n = counts[alpha];
  const alone = await figureState(p, 'fig-coefficient');
  // The points carry uncertainties (a measured run): the figure says it draws ±1σ bars.
  assert.ok(shownPoints.every((q) => q.uncertainty), 'fixture: the run\'s points have no uncertainties');
  await waitFor('fig-coefficient to say its bars are ±1σ', () => fig.getByText(/±\s*1\s*σ/).count(), { timeoutMs: PAGE_MS });

  // The overlay: another dataset of the build-up (without BWHV's Ω̄ 0.5).
  const overlaySelect = fig.locator(tid('coef-overlay'));
  await choose(overlaySelect, overlay, 'coef-overlay');
  const overlayLabel = (await overlaySelect.locator(`option[value="${overlay}"]`).textContent()).trim();
  const overlayPoints = (await eng.get(`/api/v1/datasets/${overlay}/points?format=json`)).points;
  const m = omegasAt(overlayPoints, alpha, beta, coef).size;
  assert.ok(m > 0 && m !== n, `fixture: BW has ${m} Ω̄ at α ${alpha}, β ${beta}, BWHV ${n}`);
  const both = await waitForFigure(p, 'fig-coefficient', `a second series "${overlayLabel}" and ${n} + ${m} points`,
    (st) => st.series?.length === 3 && st.points === n + m);
  assert.equal(both.series[1], alone.series[1], 'the shown dataset\'s series changed its label');
  assert.equal(both.series[2], overlayLabel, 'the overlay\'s series is not named as the overlay option picked');
  assert.match(both.series[2], new RegExp(`#${overlay}\\b`));
  await screenshot(p, 'panels-01-coefficient-overlay');

  // Taken out again: back to the shown dataset alone.
  await overlaySelect.selectOption([]);
  await waitForFigure(p, 'fig-coefficient', 'the overlay gone again', (st) => st.series?.length === 2 && st.points === n);
});

test('fig-coefficient: the ±1σ bars are as many as the points with an uncertainty', async () => {
  const p = await engineerPage();
  const shown = trainer.byName.BWHV.datasetId;
  await showDataset(p, shown);
  const fig = p.locator(tid('fig-coefficient'));
  await choose(fig.locator(tid('coef-select')), 'Cl', 'coef-select');
  await choose(fig.locator(tid('coef-alpha')), EXTRA.alpha, 'coef-alpha');
  await choose(fig.locator(tid('coef-beta')), EXTRA.beta, 'coef-beta');
  const points = (await eng.get(`/api/v1/datasets/${shown}/points?format=json`)).points;
  const bars = omegasWithBarsAt(points, EXTRA.alpha, EXTRA.beta, 'Cl');
  // The figure has drawn these points already (the test above): an attribute set
  // at the redraw is there at once.
  await waitForFigure(p, 'fig-coefficient', `${omegasAt(points, EXTRA.alpha, EXTRA.beta, 'Cl').size} points`,
    (st) => st.points === omegasAt(points, EXTRA.alpha, EXTRA.beta, 'Cl').size);
  await waitFor(`fig-coefficient data-bars to be ${bars}`, async () =>
    Number(await fig.getAttribute('data-bars')) === bars, { timeoutMs: 2_000 });
});

test('fig-buildup: one series per configuration of the API\'s build-up at the chosen α and β, and its point count', async () => {
  const p = await engineerPage();
  const shown = trainer.byName.BWHV.datasetId;
  await showDataset(p, shown);
  const fig = p.locator(tid('fig-buildup'));
  const coef = 'Cn'; // what the vertical tail adds in sideslip
  await choose(fig.locator(tid('buildup-coef')), 'CY', 'buildup-coef'); // away from the default Cn and back
  await choose(fig.locator(tid('buildup-coef')), coef, 'buildup-coef');

  // The build-up at the shown dataset's control setting, as the figure is said to be.
  const { controls: k } = await eng.get(`/api/v1/datasets/${shown}`);
  const b = await eng.get(`/api/v1/aircraft/${trainer.aircraftId}/buildup?format=json&de_deg=${k.de_deg}&da_deg=${k.da_deg}&dr_deg=${k.dr_deg}`);
  assert.ok(b.conditions_left_out > 0, 'fixture: BWHV\'s Ω̄ 0.5 should be left out of the build-up');
  const expectedAt = (alpha, beta) => {
    const at = b.conditions.filter((c) => near(c.alpha_deg, alpha) && near(c.beta_deg, beta));
    const members = new Map();
    let points = 0;
    for (const c of at) {
      for (const mem of c.configurations) {
        members.set(mem.configuration_id, mem);
        if (Number.isFinite((mem.increment ?? mem)[coef])) points += 1;
      }
    }
    return { members, points, conditions: at.length };
  };

  // α 20° first, then the α with one condition more, at β 5° (not the default 0):
  // a figure ignoring the α picked, or the β, shows the wrong count at one of them.
  const { alpha, beta } = EXTRA;
  let e = null;
  let s = null;
  const seen = [];
  for (const a of [20, alpha]) {
    await choose(fig.locator(tid('buildup-alpha')), a, 'buildup-alpha');
    await choose(fig.locator(tid('buildup-beta')), beta, 'buildup-beta');
    e = expectedAt(a, beta);
    assert.equal(e.members.size, 4, `fixture: 4 configurations at α ${a}, β ${beta} (API has ${e.members.size})`);
    s = await waitForFigure(p, 'fig-buildup', `${e.members.size} series and ${e.points} points (the API's build-up at α ${a}, β ${beta})`,
      (st) => st.series?.length === e.members.size + 1 && st.points === e.points);
    assert.equal(s.series[0], 'Ω̄');
    seen.push(e.points);
  }
  assert.notEqual(seen[0], seen[1], `fixture: α 20 and α ${alpha} should differ in conditions`);
  // Fewer than the shown dataset has there: the figure is of the common conditions.
  const shownPoints = (await eng.get(`/api/v1/datasets/${shown}/points?format=json`)).points;
  assert.ok(e.conditions < omegasAt(shownPoints, alpha, beta, coef).size, 'fixture: BWHV has conditions left out here');

  // Each configuration is one series: the base as itself, every other as what its
  // component adds (named by the component, Δ).
  const tokens = (label) => label.split(/[^A-Za-z0-9_]+/).filter(Boolean);
  const labels = s.series.slice(1);
  for (const mem of e.members.values()) {
    const hit = labels.filter((l) => tokens(l).includes(mem.name)
      && (mem.adds ? l.includes('Δ') && tokens(l).includes(mem.adds) : !l.includes('Δ')));
    assert.equal(hit.length, 1, `configuration ${mem.name}${mem.adds ? ` (adds ${mem.adds})` : ' (base)'} is not one series of ${JSON.stringify(labels)}`);
  }
  await screenshot(p, 'panels-02-buildup');
});

test('recovery-panel: the verdict and each control setting\'s spin are those of GET /configurations/{id}/recovery', async () => {
  const p = await engineerPage();
  await showDataset(p, gtm.datasets.rb_neutral);
  const r = await eng.get(`/api/v1/configurations/${gtm.configurationId}/recovery?mass_case=${gtm.massCaseId}`);
  const right = r.directions.find((d) => d.direction === 'right');
  assert.ok(right, 'the API gives no right-spin verdict');
  // The fixture gives the right direction all three settings.
  assert.equal(right.controls.neutral?.dataset_id, gtm.datasets.rb_neutral);
  assert.equal(right.controls.pro_spin?.dataset_id, gtm.datasets.rb_prospin_right);
  assert.equal(right.controls.recovery?.dataset_id, gtm.datasets.rb_recovery_right);

  const panel = p.locator(tid('recovery-panel'));
  await waitFor('recovery-panel to be visible', () => panel.isVisible(), { timeoutMs: PAGE_MS });
  const shown = async () => panel.evaluate((root) => ({
    verdicts: [...root.querySelectorAll('[data-testid="recovery-verdict"]')].map((v) => ({
      direction: v.getAttribute('data-direction'),
      verdict: v.getAttribute('data-verdict'),
      text: v.textContent.trim(),
    })),
    rows: [...root.querySelectorAll('[data-testid="recovery-row"]')].map((row) => ({
      direction: row.getAttribute('data-direction'),
      role: row.getAttribute('data-role'),
      spin: row.getAttribute('data-spin'),
      text: row.textContent,
    })),
  }));
  let last = null;
  await waitFor(`recovery-panel to show ${r.directions.length} verdicts`, async () => {
    last = await shown();
    return last.verdicts.length === r.directions.length;
  }, { timeoutMs: PAGE_MS }).catch((e) => {
    throw new Error(`${e.message}; shown: ${JSON.stringify(last)}`);
  });
  for (const d of r.directions) {
    const v = last.verdicts.filter((x) => x.direction === d.direction);
    assert.equal(v.length, 1, `no single recovery-verdict for the ${d.direction} spin`);
    // "right spin: recoverable with recovery controls": the verdict is what follows
    // the colon, whole ("recoverable" is also the end of "not recoverable").
    assert.equal(v[0].verdict, d.verdict, `the ${d.direction} verdict's data-verdict is not the API's`);
    assert.equal(/:\s*(.+)$/.exec(v[0].text)?.[1], d.verdict, `the ${d.direction} verdict shown is not the API's`);
    for (const role of ['pro_spin', 'neutral', 'recovery']) {
      const row = last.rows.find((x) => x.direction === d.direction && x.role === role);
      assert.ok(row, `no recovery-row for ${d.direction} ${role}`);
      const entry = d.controls[role];
      assert.equal(row.spin, entry ? String(entry.spin) : 'unknown', `${d.direction} ${role}: data-spin is not the API's`);
      if (entry) assert.match(row.text, new RegExp(`#${entry.dataset_id}\\b`), `${d.direction} ${role}: not dataset #${entry.dataset_id}`);
    }
  }
  await panel.scrollIntoViewIfNeeded();
  await screenshot(p, 'panels-03-recovery');
});

// Numbers as the page prints them: each with the decimals it was printed with; an
// em dash is a number the API gave as null.
function printedNumbers(text) {
  return [...text.replace(/\u2212/g, '-').matchAll(/—|-?\d+(?:\.(\d+))?/g)].map((m) =>
    (m[0] === '—' ? null : { value: Number(m[0]), decimals: m[1]?.length ?? 0 }));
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
];

let simulation = null; // the one started from the form, once completed

test('simulation-panel: a 5 s simulation from the neutral dataset\'s spin, started from the form, shows the API\'s metrics, history and card verdicts', async () => {
  const p = await engineerPage();
  await showPanel(p, 'simulations', 'simulation-panel');
  // The form's fields, by the contract's test ids, within the panel.
  const form = p.locator(tid('simulation-panel'));
  await waitFor('sim-start to be visible for an engineer', () => form.locator(tid('sim-start')).isVisible(), { timeoutMs: PAGE_MS });
  const aircraftSelect = form.locator(tid('sim-aircraft'));
  if ((await aircraftSelect.inputValue()) !== String(gtm.aircraftId)) await choose(aircraftSelect, gtm.aircraftId, 'sim-aircraft');
  await choose(form.locator(tid('sim-dataset')), gtm.datasets.rb_neutral, 'sim-dataset');
  assert.equal(await form.locator(tid('sim-initial-kind')).inputValue(), 'mode', 'the form does not start from the predicted spin by default');
  const direction = await form.locator(tid('sim-direction')).inputValue();
  await form.locator(tid('sim-duration')).fill('5');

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
  assert.equal(sim.aircraft_id, gtm.aircraftId);
  assert.equal(sim.request.duration_s, 5);
  assert.deepEqual(
    { kind: sim.request.initial.kind, dataset_id: sim.request.initial.dataset_id, direction: sim.request.initial.direction },
    { kind: 'mode', dataset_id: gtm.datasets.rb_neutral, direction },
    'the simulation is not from the neutral dataset\'s predicted spin',
  );
  simulation = sim;

  // sim-metrics: one row per phase, every number the API's to its printed digits.
  const metrics = p.locator(tid('sim-metrics'));
  await waitFor(`sim-metrics to show the ${sim.metrics.phases.length} phase(s) of simulation ${id}`, async () =>
    (await p.locator(tid('sim-select')).inputValue()) === String(id)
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

  // The time plots: every column they draw, every history row.
  const history = await eng.get(`/api/v1/simulations/${id}/history?format=json`);
  assert.equal(history.rows.length, sim.rows, 'the history has not the simulation\'s rows');
  assert.ok(history.rows.every((row) => row.every((v) => v !== null)), 'the history has nulls: count them per column');
  for (const fig of ['sim-fig-alpha', 'sim-fig-rates', 'sim-fig-altitude']) {
    const s = await waitForFigure(p, fig, `${history.rows.length} points per series`,
      (st) => st.series?.length > 1 && st.points === history.rows.length * (st.series.length - 1));
    assert.match(s.series[0], /^t\b/, `${fig}'s x is not time`);
  }
  await screenshot(p, 'panels-04-simulation');

  // Two cards: one written for this simulation (it starts in the developed spin
  // and has no recovery input, so its developed phase is the 5 s asked for; ±0.1 s
  // is two output intervals), which passes; and the repository's GTM card, written
  // for a 40 s entry–spin–recovery flight, which this one cannot pass.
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
    const api = await eng.post(`/api/v1/simulations/${id}/card`, card);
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
});

test('simulation-panel: while a card is being checked, sim-card-result carries no verdict (not the previous card\'s)', async () => {
  const p = await engineerPage();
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
  const p = await engineerPage();
  await p.reload();
  await waitFor('the role after the reload', async () => (await p.locator(tid('role')).textContent())?.trim() === 'engineer',
    { timeoutMs: PAGE_MS });
  await showPanel(p, 'simulations', 'simulation-panel');
  const form = p.locator(tid('simulation-panel'));
  await choose(form.locator(tid('sim-aircraft')), gtm.aircraftId, 'sim-aircraft');
  await choose(form.locator(tid('sim-dataset')), gtm.datasets.rb_neutral, 'sim-dataset');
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

  const before = new Set((await eng.get('/api/v1/simulations')).simulations.map((s) => s.id));
  await form.locator(tid('sim-start')).click();
  const id = await waitFor('a new simulation after sim-start', async () =>
    (await eng.get('/api/v1/simulations')).simulations.find((s) => !before.has(s.id))?.id, { timeoutMs: PAGE_MS });
  const sim = await waitFor(`simulation ${id} to finish`, async () => {
    const s = await eng.get(`/api/v1/simulations/${id}`);
    return ['completed', 'failed'].includes(s.state) ? s : null;
  }, { timeoutMs: 30_000, intervalMs: 100 });
  assert.equal(sim.state, 'completed', `simulation ${id} failed: ${sim.error}`);
  assert.deepEqual(sim.request.aero, {
    model: 'datasets', configuration_id: gtm.configurationId, oscillation_table_ids: tables, oscillation_offsets: 'removed',
  });
  assert.equal(sim.request.stepper, 'dopri5');
  assert.equal(sim.request.step_s, undefined, 'a step was sent for DOPRI5');
  assert.equal(sim.request.output_interval_s, 0.1);
  // DOPRI5's dense output gives rows exactly at the interval: 0, 0.1, …, 2.
  const history = await eng.get(`/api/v1/simulations/${id}/history?format=json`);
  const t = history.rows.map((row) => row[history.columns.indexOf('t_s')]);
  assert.equal(t.length, 21, `${t.length} rows for 2 s at 0.1 s`);
  t.forEach((ti, i) => assert.ok(Math.abs(ti - 0.1 * i) < 1e-9, `row ${i} at ${ti} s`));
  await waitForFigure(p, 'sim-fig-alpha', `${t.length} points per series`,
    (st) => st.series?.length > 1 && st.points === t.length * (st.series.length - 1));
});

test('simulation-panel: an empty duration is refused next to its field and creates nothing; one the API refuses shows the API\'s detail there', async () => {
  const p = await engineerPage();
  await showPanel(p, 'simulations', 'simulation-panel');
  // The form's fields, by the contract's test ids, within the panel.
  const form = p.locator(tid('simulation-panel'));
  await waitFor('sim-start to be visible for an engineer', () => form.locator(tid('sim-start')).isVisible(), { timeoutMs: PAGE_MS });
  const aircraftSelect = form.locator(tid('sim-aircraft'));
  if ((await aircraftSelect.inputValue()) !== String(gtm.aircraftId)) await choose(aircraftSelect, gtm.aircraftId, 'sim-aircraft');
  await choose(form.locator(tid('sim-dataset')), gtm.datasets.rb_neutral, 'sim-dataset');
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

test('download-dataset and download-buildup save what GET of the same path with the same token answers, under rotaryd\'s filename', async () => {
  const p = await engineerPage();
  const shown = trainer.byName.BWHV.datasetId;
  await showDataset(p, shown);
  const dataset = await checkDownload(p, 'download-dataset', `/api/v1/datasets/${shown}/points?format=csv`,
    () => p.locator(tid('download-dataset')).click());
  assert.equal(dataset.name, `dataset-${shown}.csv`);
  assert.match(dataset.saved.toString('utf8'), /^#|alpha_deg/, 'the dataset download is not a coefficient-table CSV');
  const buildup = await checkDownload(p, 'download-buildup', `/api/v1/aircraft/${trainer.aircraftId}/buildup?format=csv`,
    () => p.locator(tid('download-buildup')).click());
  assert.equal(buildup.name, `buildup-aircraft-${trainer.aircraftId}.csv`);
  assert.match(buildup.saved.toString('utf8'), /^# component build-up/, 'the build-up download is not the build-up CSV');
});

test('keyboard only: sign in with Tab and Enter, open the dataset tab, choose a dataset with the arrow keys and download it', async () => {
  requirePage();
  const kb = await world.browser.newContext({ viewport: desktop, acceptDownloads: true });
  try {
    const k = await kb.newPage();
    watchErrors(k, 'keyboard page');
    await k.goto(world.daemon.baseUrl + '/');
    const focused = () => k.evaluate(() => {
      const a = document.activeElement;
      return {
        testid: a?.getAttribute('data-testid') ?? null,
        visibleRing: a ? a.matches(':focus-visible') && getComputedStyle(a).outlineStyle !== 'none' : false,
      };
    });
    // Tab until `testid` has the focus, failing if it takes more than `max` presses.
    const tabTo = async (testid, max) => {
      const seen = [];
      for (let i = 0; i < max; i += 1) {
        await k.keyboard.press('Tab');
        const f = await focused();
        seen.push(f.testid);
        if (f.testid === testid) {
          assert.ok(f.visibleRing, `${testid} has the keyboard focus but shows no focus ring`);
          return i + 1;
        }
      }
      throw new assert.AssertionError({ message: `${testid} not reached in ${max} Tabs (focus went: ${seen.join(' → ')})` });
    };

    // The token input is the first stop (the header's form is the first thing on the page).
    assert.equal(await tabTo('token-input', 3), 1, 'the token input is not the first Tab stop');
    await k.keyboard.press('Enter');
    await waitFor('sign-in-error for an empty token submitted with Enter', async () =>
      ((await k.locator(tid('sign-in-error')).textContent()) ?? '').trim().length > 0, { timeoutMs: PAGE_MS });
    assert.equal((await focused()).testid, 'token-input', 'the focus left the token input after the error');
    await k.keyboard.type(world.daemon.tokens.engineer);
    await k.keyboard.press('Enter');
    await waitFor('role to say engineer after Enter', async () =>
      ((await k.locator(tid('role')).textContent()) ?? '').trim() === 'engineer', { timeoutMs: PAGE_MS });

    // The tabs come after the session line (name, role, stream, sign-out).
    await tabTo('nav-dataset', 6);
    await k.keyboard.press('Enter');
    const select = k.locator(tid('dataset-select'));
    await waitFor('dataset-select to be visible after Enter on nav-dataset', () => select.isVisible(), { timeoutMs: PAGE_MS });
    await tabTo('dataset-select', 6);
    const all = (await eng.get('/api/v1/datasets')).datasets.map((d) => String(d.id));
    const values = await waitFor(`dataset-select to list the ${all.length} datasets`, async () => {
      const v = await optionValues(select);
      return all.every((x) => v.includes(x)) ? v : null;
    }, { timeoutMs: PAGE_MS });
    // The page shows the newest dataset; the GTM neutral one is the first: up the list.
    const target = String(gtm.datasets.rb_neutral);
    assert.notEqual(await select.inputValue(), target, 'fixture: the neutral dataset is not already the one shown');
    for (let i = 0; i < values.length && (await select.inputValue()) !== target; i += 1) {
      await k.keyboard.press('ArrowUp');
    }
    assert.equal(await select.inputValue(), target, 'the arrow keys did not reach the neutral dataset');
    assert.equal((await focused()).testid, 'dataset-select', 'the select lost the focus while choosing');
    // The page took the keyboard's choice: the download (by keyboard) is of it.
    await tabTo('download-dataset', 2);
    const saved = await checkDownload(k, 'download-dataset', `/api/v1/datasets/${target}/points?format=csv`,
      () => k.keyboard.press('Enter'));
    assert.equal(saved.name, `dataset-${target}.csv`);
    await screenshot(k, 'panels-07-keyboard');
  } finally {
    await kb.close();
  }
});

test('the pages raised no uncaught errors', () => {
  requirePage();
  assert.deepEqual(pageErrors, []);
});
