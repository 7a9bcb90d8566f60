// Browser tests of the dashboard against a real rotaryd (npm run test:browser).
// One daemon and one Chromium for the file; the tests run in order and share the
// page as an operator would use it: sign in, start a run from the form, watch the
// figures and the modes fill in live, move the mass case, then an engineer's view,
// and the static files rotaryd serves. The contract is web/README.md.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import http from 'node:http';
import { gunzipSync } from 'node:zlib';
import { existsSync, readFileSync } from 'node:fs';
import path from 'node:path';
import {
  openWorld, loadGtm, runBody, startRun, runTare, waitFor, waitForRunCompleted, screenshot,
  desktop, tablet, distDir, repoRoot, finishedStates, tid, signIn, showPanel, waitForFinalPrediction,
  figureState, requirePage,
} from './harness.mjs';

const figures = ['fig-2', 'fig-3', 'fig-4', 'fig-5', 'fig-6', 'fig-7'];
// Figs. 2, 4 and 7 set the aerodynamic moment against the inertial one (Cm, Cl, Cn);
// Figs. 3, 5 and 6 are the equilibria read along α (Ω̄, β_eq, Ω̄_eq).
const aeroVsInertial = ['fig-2', 'fig-4', 'fig-7'];
// Figs. 3, 5, 6 and 7 run along α, so they gain points with every α the run adds.
// Figs. 2 and 4 are slices at one α (picked near the spin): complete as soon as
// that α is measured, so they are held to being redrawn, not to growing.
const alongAlpha = ['fig-3', 'fig-5', 'fig-6', 'fig-7'];
// The page shows the API's numbers, parsed from JSON and written back as text: a
// double printed by JS round-trips, so anything but rounding in the page's own
// formatting is a bug. 1e-6 relative allows a page that rounds to 7 digits.
const sameNumberRel = 1e-6;

let world;
let op;
let eng;
let gtm;
let context;
let page;
const pageErrors = [];
// Shared between the tests that follow one run started from the form.
let formRun;

before(async () => {
  world = await openWorld();
  op = world.daemon.api('operator');
  eng = world.daemon.api('engineer');
  gtm = await loadGtm(op);
  context = await world.browser.newContext({ viewport: desktop });
  page = await context.newPage();
  page.on('pageerror', (e) => pageErrors.push(e.message));
  page.on('console', (m) => {
    if (m.type() === 'error') pageErrors.push(`console: ${m.text()}`);
  });
});

after(async () => {
  await world?.close();
});

async function modeRows(p) {
  return p.locator(tid('mode-row')).evaluateAll((rows) => rows.map((r) => ({
    direction: r.getAttribute('data-direction'),
    stable: r.getAttribute('data-stable') === 'true',
    alphaDeg: Number(r.getAttribute('data-alpha-deg')),
    omegaB2v: Number(r.getAttribute('data-omega-b-2v')),
  })));
}

/**
 * A mark in the page's window: gone if the document was reloaded or replaced
 * (a tab's hash change or pushState keeps it, as it should).
 */
async function markDocument(p) {
  const mark = `mark-${Math.random()}`;
  await p.evaluate((m) => { window.__browserTestMark = m; }, mark);
  return async () => (await p.evaluate(() => window.__browserTestMark)) === mark;
}

/** Sign out: the page's sign-out if it has one, else forget the stored token. */
async function signOut(p) {
  const button = p.locator(tid('sign-out'));
  if (await button.count()) {
    await button.click();
  } else {
    await p.evaluate(() => sessionStorage.removeItem('rotary.token'));
    await p.reload();
  }
  await waitFor('the token input to be shown again after signing out', () => p.locator(tid('token-input')).isVisible());
}

/** "0:80:10", "-0.3:0.3:0.1", "0,10,20" or a mix, as the form's list fields may hold them. */
function parseList(text) {
  const out = [];
  for (const item of text.split(/[,\s]+/).filter(Boolean)) {
    const parts = item.split(':').map(Number);
    if (parts.length === 3) {
      const [from, to, step] = parts;
      const n = Math.round((to - from) / step);
      for (let i = 0; i <= n; i += 1) out.push(Number((from + i * step).toFixed(10)));
    } else {
      out.push(parts[0]);
    }
  }
  return out;
}

/** A run's progress cell, "12 / 40", as numbers (null while it reads otherwise). */
async function progressOf(p, runId) {
  const text = await p.locator(`${tid('run-row')}[data-run-id="${runId}"] ${tid('run-progress')}`).textContent();
  const m = /(\d+)\s*\/\s*(\d+)/.exec(text ?? '');
  return m ? { done: Number(m[1]), total: Number(m[2]) } : null;
}

test('the static files: html, hashed assets cached for ever, gzip, nothing outside web/dist', async () => {
  requirePage(world.daemon);
  const index = await rawGet('/');
  assert.equal(index.status, 200);
  assert.match(index.headers['content-type'] ?? '', /^text\/html/);
  // index.html names the hashed assets: it must be revalidated, or a new build never reaches a browser.
  assert.doesNotMatch(index.headers['cache-control'] ?? '', /immutable/, 'index.html must not be cached as immutable');
  const html = index.body.toString('utf8');
  const scripts = [...html.matchAll(/(?:src|href)="(\/assets\/[^"]+\.js)"/g)].map((m) => m[1]);
  const styles = [...html.matchAll(/href="(\/assets\/[^"]+\.css)"/g)].map((m) => m[1]);
  assert.ok(scripts.length > 0, 'index.html names no /assets/*.js');

  const year = 365 * 24 * 3600;
  const assets = [...scripts.map((u) => [u, /^(application|text)\/javascript/]), ...styles.map((u) => [u, /^text\/css/])];
  for (const [url, type] of assets) {
    const r = await rawGet(url);
    assert.equal(r.status, 200, `${url}`);
    assert.match(r.headers['content-type'] ?? '', type, `${url} content type`);
    const cc = r.headers['cache-control'] ?? '';
    assert.match(cc, /immutable/, `${url} cache-control "${cc}" is not immutable`);
    // "Long": a hashed name never changes content, so a year (the usual maximum) is right;
    // anything under 30 days would make returning clients refetch for nothing.
    const maxAge = Number(/max-age=(\d+)/.exec(cc)?.[1] ?? 0);
    assert.ok(maxAge >= 30 * 24 * 3600, `${url} max-age ${maxAge} s is short (a year is ${year})`);

    const gz = await rawGet(url, { 'accept-encoding': 'gzip' });
    assert.equal(gz.status, 200);
    assert.equal(gz.headers['content-encoding'], 'gzip', `${url} with Accept-Encoding: gzip is not gzip-encoded`
      + (existsSync(path.join(distDir, `${url}.gz`)) ? '' : ` (no ${url}.gz in ${distDir}: built by npm run build:timings?)`));
    assert.deepEqual(gunzipSync(gz.body), r.body, `${url}: the gzip body does not inflate to the file`);
    assert.ok(gz.body.length < r.body.length, `${url}: gzip (${gz.body.length} B) is not smaller than ${r.body.length} B`);
    assert.notEqual(r.headers['content-encoding'], 'gzip', `${url} is gzip-encoded for a client that did not ask`);
    if (!/accept-encoding/i.test(gz.headers.vary ?? '')) {
      console.log(`# note: ${url} has no "Vary: Accept-Encoding" (a shared cache could hand gzip to a client without it)`);
    }
  }

  // Escapes from web/dist, sent byte for byte (fetch would normalise the dots away).
  const cmake = readFileSync(path.join(repoRoot, 'CMakeLists.txt'), 'utf8').slice(0, 60);
  const readme = readFileSync(path.join(repoRoot, 'README.md'), 'utf8').slice(0, 60);
  for (const [target, secret] of [
    ['/../CMakeLists.txt', cmake],
    ['/%2e%2e/CMakeLists.txt', cmake],
    ['/%2E%2E/CMakeLists.txt', cmake],
    ['/assets/../../README.md', readme],
    ['/assets/%2e%2e/%2e%2e/README.md', readme],
    ['/..%2fCMakeLists.txt', cmake],
  ]) {
    const r = await rawGet(target);
    assert.ok(!r.body.toString('utf8').includes(secret), `${target} returned the file outside web/dist`);
    assert.equal(r.status, 404, `${target} → ${r.status}`);
  }
});

test('an operator signs in through the page and gets the run controls', async () => {
  requirePage(world.daemon);
  await page.goto(world.daemon.baseUrl + '/');
  await screenshot(page, '01-signed-out');
  await signIn(page, world.daemon.tokens.operator, 'operator');
  assert.equal(await page.evaluate(() => sessionStorage.getItem('rotary.token')), world.daemon.tokens.operator);
  await waitFor('run-controls to be visible for an operator', () => page.locator(tid('run-controls')).isVisible());
  assert.ok(await page.locator(tid('runs-panel')).isVisible(), 'runs-panel is not visible');
  await screenshot(page, '02-operator-signed-in');
});

test('a fast run started from the form appears and its progress advances live', async () => {
  requirePage(world.daemon);
  const sameDocument = await markDocument(page);
  const controls = page.locator(tid('run-controls'));
  await waitFor(`configuration ${gtm.configurationId} (BWHV-rotary) among run-configuration's options`, async () =>
    (await controls.locator(`${tid('run-configuration')} option`).evaluateAll((os) => os.map((o) => o.value)))
      .includes(String(gtm.configurationId)));
  await controls.locator(tid('run-configuration')).selectOption(String(gtm.configurationId));

  const presets = await controls.locator(`${tid('run-preset')} option`).evaluateAll((os) =>
    os.map((o) => ({ value: o.value, label: o.textContent.trim() })).filter((o) => o.value !== ''));
  assert.ok(presets.length > 0, 'run-preset offers no preset');
  // The GTM spin matrix if offered (α through the spin, β to ±10°: a stable mode
  // shows part-way through), else the first preset.
  const preset = presets.find((p) => /spin/i.test(p.label)) ?? presets[0];
  await controls.locator(tid('run-preset')).selectOption(preset.value);
  await controls.locator(tid('run-kind')).selectOption('wind_on').catch(async () => {
    await controls.locator(tid('run-kind')).fill('wind_on'); // if it is an input, not a select
  });
  await controls.locator(tid('run-pace')).selectOption('fast');

  const alpha = parseList(await controls.locator(tid('run-alpha')).inputValue());
  const beta = parseList(await controls.locator(tid('run-beta')).inputValue());
  const rate = parseList(await controls.locator(tid('run-rate')).inputValue());
  assert.ok(alpha.length && beta.length && rate.length, `preset "${preset.label}" leaves the matrix empty`);
  // The rotating tare for the preset's attitudes (through the API: it is not what is
  // tested here), so the wind-on points are corrected, as in a real campaign.
  await runTare(op, gtm.configurationId, {
    matrix: { alpha_deg: alpha, beta_deg: beta, omega_b_2v: rate },
    revolutions: 4,
  });

  // Long enough to watch: the simulated rig at fast pace spends ≈ 1.9 ms per point and
  // revolution on this class of machine (540 points × 8 revolutions ≈ 8 s), so aim at
  // ≈ 20 s; the figures test below needs the run still going when the mode appears.
  const points = alpha.length * beta.length * rate.length;
  const revolutions = Math.max(4, Math.min(200, Math.round(20_000 / (points * 1.9))));
  await controls.locator(tid('run-revolutions')).fill(String(revolutions));

  const runsBefore = new Set((await op.get('/api/v1/runs')).runs.map((r) => r.id));
  await controls.locator(tid('run-start')).click();
  const runId = await waitFor('a new run in GET /api/v1/runs after run-start', async () =>
    (await op.get('/api/v1/runs')).runs.find((r) => !runsBefore.has(r.id))?.id);
  formRun = await op.get(`/api/v1/runs/${runId}`);
  assert.equal(formRun.configuration_id, gtm.configurationId, 'the run is not on the configuration selected');
  assert.equal(formRun.kind, 'wind_on');
  assert.equal(formRun.spec.pace, 'fast');
  assert.equal(formRun.spec.revolutions, revolutions);
  assert.deepEqual(formRun.spec.matrix.alpha_deg, alpha, 'the run\'s α are not the form\'s');
  assert.equal(formRun.points_total, points + 2, 'points_total is not the matrix with its opening and closing zero points');

  const row = page.locator(`${tid('run-row')}[data-run-id="${runId}"]`);
  await waitFor(`run-row ${runId} in runs-table`, () => row.count());
  const first = await waitFor(`run-progress of run ${runId} to show a point done`, async () => {
    const p = await progressOf(page, runId);
    return p?.done > 0 ? p : null;
  });
  assert.equal(first.total, formRun.points_total, 'run-progress total is not the run\'s points_total');
  const later = await waitFor(`run-progress of run ${runId} to advance past ${first.done} without a reload`, async () => {
    const p = await progressOf(page, runId);
    return p?.done > first.done ? p : null;
  });
  assert.ok(later.done > first.done);
  assert.equal(await row.getAttribute('data-state'), 'running', 'run-row data-state is not running while it advances');
  assert.ok(await sameDocument(), 'the page reloaded while the run progressed');
  await screenshot(page, '03-run-started-from-form');
});

test('the run\'s dataset: Figs. 2–7 redraw live, those along α grow, and a stable mode appears while the run is going', async () => {
  requirePage(world.daemon);
  assert.ok(formRun, 'no run from the form (the previous test failed)');
  const sameDocument = await markDocument(page);
  const datasetId = formRun.dataset_id;
  assert.ok(datasetId, 'the run has no dataset_id');
  await showPanel(page, 'dataset', 'dataset-select');
  const select = page.locator(tid('dataset-select'));
  await waitFor(`dataset ${datasetId} (the run's) among dataset-select's options`, async () =>
    (await select.locator('option').evaluateAll((os) => os.map((o) => o.value))).includes(String(datasetId)));
  await select.selectOption(String(datasetId));

  const firstSeen = {};
  const grew = new Set();
  const redrawn = new Set();
  let stableAt = null;
  const everyFigure = await waitFor('a stable mode-row in modes-table while the run is running, and every figure redrawn with growing points', async () => {
    for (const f of figures) {
      const s = await figureState(page, f);
      if (s.series === null) continue;
      firstSeen[f] ??= s;
      if (s.points > firstSeen[f].points && s.points > 0) grew.add(f);
      if (s.redraws > firstSeen[f].redraws) redrawn.add(f);
    }
    if (!stableAt) {
      const stable = (await modeRows(page)).filter((m) => m.stable);
      if (stable.length) {
        // The moment it is seen, is the run still going? (Asked of the API, not the page.)
        const run = await op.get(`/api/v1/runs/${formRun.id}`);
        assert.ok(!finishedStates.has(run.state),
          `the first stable mode showed only once run ${formRun.id} was ${run.state} (${run.points_done}/${run.points_total})`);
        stableAt = { run, stable };
        await screenshot(page, '04-stable-mode-while-running');
      }
    }
    return stableAt && alongAlpha.every((f) => grew.has(f)) && figures.every((f) => redrawn.has(f)) ? true : null;
  }, { timeoutMs: 90_000, intervalMs: 100 }).catch((e) => {
    throw new Error(`${e.message}; grew: [${[...grew]}], redrawn: [${[...redrawn]}], stable seen: ${!!stableAt}`);
  });
  assert.ok(everyFigure);
  assert.equal(stableAt.run.state, 'running');
  assert.ok(stableAt.run.points_done < stableAt.run.points_total);

  for (const f of figures) {
    const s = await figureState(page, f);
    assert.ok(Array.isArray(s.series) && s.series.length >= 2, `${f} data-series ${JSON.stringify(s.series)} has no series besides x`);
    assert.ok(s.points > 0, `${f} plots no points`);
  }
  for (const f of aeroVsInertial) {
    const labels = (await figureState(page, f)).series.slice(1).join(' | ');
    assert.match(labels, /aero/i, `${f} has no aerodynamic curve: ${labels}`);
    assert.match(labels, /inertial/i, `${f} has no inertial curve: ${labels}`);
  }
  const redraws = await page.evaluate(() => window.__rotary?.redraws ?? null);
  assert.ok(Array.isArray(redraws), 'window.__rotary.redraws is not an array');
  for (const kind of ['point', 'prediction']) {
    const of = redraws.filter((r) => r.event === kind);
    assert.ok(of.length > 0, `window.__rotary.redraws has no ${kind} entry`);
    assert.ok(of.every((r) => Number.isFinite(r.ms) && r.ms >= 0), `a ${kind} redraw has no time`);
  }
  assert.ok(await sameDocument(), 'the page reloaded while the figures filled in');

  // At the end of the run the page shows the stored prediction's stable modes.
  const done = await waitForRunCompleted(op, formRun.id);
  const stored = await waitForFinalPrediction(op, datasetId, gtm.massCase);
  // The dataset is this run's alone, its conditions distinct: every wind-on point of
  // the run (all but its opening and closing zero points) is in the prediction.
  assert.equal(stored.points_used, done.points_done - 2, 'the prediction does not use every wind-on point');
  await waitFor('modes-table to show the final stored prediction', async () => sameModes(await modeRows(page), stored.modes));
  await waitFor(`run-row ${formRun.id} data-state completed`, async () =>
    (await page.locator(`${tid('run-row')}[data-run-id="${formRun.id}"]`).getAttribute('data-state')) === 'completed');
  await screenshot(page, '05-run-completed');
});

/** The page's mode rows against the API's modes: same count, order-free, 1e-6 relative. */
function sameModes(rows, modes) {
  if (rows.length !== modes.length) return false;
  const close = (a, b) => Math.abs(a - b) <= sameNumberRel * Math.max(Math.abs(a), Math.abs(b), 1e-12);
  return modes.every((m) => rows.some((r) => r.direction === m.direction && r.stable === m.stable
    && close(r.alphaDeg, m.alpha_deg) && close(r.omegaB2v, m.omega_b_2v)));
}

test('editing the mass case re-predicts inline and moves the stable mode as the API does', async () => {
  requirePage(world.daemon);
  assert.ok(formRun, 'no run from the form (an earlier test failed)');
  const datasetId = formRun.dataset_id;
  const editor = page.locator(tid('mass-case-editor'));
  await waitFor('mass-case-editor to be visible', () => editor.isVisible());
  assert.equal((await page.locator(tid('mass-case-status')).textContent())?.trim(), 'stored',
    'mass-case-status is not "stored" before any edit');
  const storedModes = (await op.get(`/api/v1/datasets/${datasetId}/prediction`)).modes;
  assert.ok(sameModes(await modeRows(page), storedModes), 'modes-table is not the stored prediction before the edit');

  // The cg aft from 22% to 30% of the chord. Through the API, on the full neutral
  // table and on a run like this one, the GTM keeps both its stable spins and they
  // slow by ΔΩ̄ ≈ 0.013–0.014 (α moves 0.2–0.5°). A cg forward to 15% is the larger
  // change in α but can lose the left mode on a measured dataset.
  const cg = 0.3;
  await editor.locator(tid('mc-cg-x')).fill(String(cg));
  await waitFor('mass-case-status to say "inline" after editing mc-cg-x', async () =>
    (await page.locator(tid('mass-case-status')).textContent())?.trim() === 'inline');

  // The same mass case as the page now holds, field by field, predicted by the API.
  const field = async (id) => Number(await editor.locator(tid(id)).inputValue());
  const massCase = {
    name: 'browser test inline',
    mass_kg: await field('mc-mass-kg'),
    ixx_kg_m2: await field('mc-ixx'),
    iyy_kg_m2: await field('mc-iyy'),
    izz_kg_m2: await field('mc-izz'),
    ixz_kg_m2: await field('mc-ixz'),
    cg_x_frac_chord: await field('mc-cg-x'),
    altitude_m: await field('mc-altitude-m'),
  };
  assert.equal(massCase.cg_x_frac_chord, cg);
  const stored = gtm.massCase;
  for (const [k, v] of Object.entries(massCase)) {
    if (k === 'name' || k === 'cg_x_frac_chord') continue;
    assert.ok(Math.abs(v - stored[k]) <= sameNumberRel * Math.abs(stored[k]),
      `mass-case-editor ${k} = ${v} is not the stored mass case's ${stored[k]}`);
  }
  const expected = (await eng.post(`/api/v1/datasets/${datasetId}/predict`, massCase)).modes;
  await waitFor('modes-table to show the API\'s inline prediction for the edited mass case (1e-6 relative)',
    async () => sameModes(await modeRows(page), expected), { timeoutMs: 10_000 });

  // And it moved. The page equals the API to 1e-6 relative before and after, so the
  // move it shows is the API's; what is left to show is that the edit took effect,
  // not a rounding: ΔΩ̄ > 1e-3, a tenth of the shift this cg gives (≈ 0.013) and
  // ~10⁴ times the comparison tolerance on Ω̄ ≈ 0.15, for every direction that
  // spins stably both before and after (at least one must).
  const rows = await modeRows(page);
  let compared = 0;
  for (const before of storedModes.filter((m) => m.stable)) {
    const now = rows.find((r) => r.stable && r.direction === before.direction);
    if (!now) continue;
    compared += 1;
    const dOmega = Math.abs(now.omegaB2v - before.omega_b_2v);
    assert.ok(dOmega > 1e-3, `the stable ${before.direction} mode barely moved: ΔΩ̄ ${dOmega} `
      + `(α ${before.alpha_deg} → ${now.alphaDeg}°)`);
  }
  assert.ok(compared > 0, `no direction spins stably both with the stored mass case and with the cg at ${cg}`);
  await screenshot(page, '06-mass-case-inline');
});

test('an operator can abort a run from its row, and resume it', async () => {
  requirePage(world.daemon);
  await waitForRunCompleted(op, formRun.id); // one rig: this run would queue behind it
  // Long enough that it is still going when the button is pressed; at pro-spin
  // controls, so its points go to another dataset than the one tested above.
  const run = await startRun(op, runBody(gtm.configurationId, {
    controls: { de_deg: -20, da_deg: 0, dr_deg: -30 }, revolutions: 100, seed: 7,
  }));
  await waitFor(`run ${run.id} to be running`, async () => (await op.get(`/api/v1/runs/${run.id}`)).state === 'running');
  await showPanel(page, 'runs', 'runs-table');
  const row = page.locator(`${tid('run-row')}[data-run-id="${run.id}"]`);
  await waitFor(`run-row ${run.id} to say running`, async () => (await row.getAttribute('data-state')) === 'running');
  assert.ok(await row.locator(tid('run-abort')).isEnabled(), 'run-abort is disabled on a running run');
  assert.ok(!(await row.locator(tid('run-resume')).isEnabled()), 'run-resume is enabled on a running run');
  await row.locator(tid('run-abort')).click();
  await waitFor(`run ${run.id} to be aborted after run-abort`, async () => (await op.get(`/api/v1/runs/${run.id}`)).state === 'aborted');
  await waitFor(`run-row ${run.id} to say aborted`, async () => (await row.getAttribute('data-state')) === 'aborted');
  await waitFor(`run-resume enabled on aborted run ${run.id}`, () => row.locator(tid('run-resume')).isEnabled());
  assert.ok(!(await row.locator(tid('run-abort')).isEnabled()), 'run-abort is still enabled on an aborted run');
  await screenshot(page, '07-run-aborted');
  await row.locator(tid('run-resume')).click();
  await waitFor(`run ${run.id} to be queued or running again after run-resume`, async () =>
    ['queued', 'running'].includes((await op.get(`/api/v1/runs/${run.id}`)).state));
  await waitFor(`run-row ${run.id} to say running again`, async () => (await row.getAttribute('data-state')) === 'running');
  // Aborted again (through the API) and left so: the engineer's view below must offer
  // no resume button on it.
  await op.post(`/api/v1/runs/${run.id}/abort`);
  await waitFor(`run-row ${run.id} to say aborted again`, async () => (await row.getAttribute('data-state')) === 'aborted');
});

test('an engineer sees the figures but no run controls, abort or resume', async () => {
  requirePage(world.daemon);
  await signOut(page);
  await signIn(page, world.daemon.tokens.engineer, 'engineer');
  await showPanel(page, 'runs', 'runs-table');
  await waitFor('runs-table to list the runs for an engineer', () => page.locator(tid('run-row')).count());
  assert.equal(await page.locator(tid('run-controls')).count(), 0, 'run-controls is rendered for an engineer');
  assert.equal(await page.locator(tid('run-abort')).count(), 0, 'an engineer sees run-abort');
  assert.equal(await page.locator(tid('run-resume')).count(), 0, 'an engineer sees run-resume (on the aborted run)');

  const datasetId = formRun?.dataset_id ?? gtm.importedDatasetId;
  await showPanel(page, 'dataset', 'dataset-select');
  const select = page.locator(tid('dataset-select'));
  await waitFor(`dataset ${datasetId} among dataset-select's options`, async () =>
    (await select.locator('option').evaluateAll((os) => os.map((o) => o.value))).includes(String(datasetId)));
  await select.selectOption(String(datasetId));
  for (const f of figures) {
    await waitFor(`${f} to plot points for an engineer`, async () => (await figureState(page, f)).points > 0);
    assert.ok(await page.locator(tid(f)).isVisible(), `${f} is not visible`);
  }
  await waitFor('a stable mode-row for an engineer', async () => (await modeRows(page)).some((m) => m.stable));
  await screenshot(page, '08-engineer');

  await page.setViewportSize(tablet);
  await waitFor('fig-2 to fit the tablet width', async () =>
    (await page.locator(tid('fig-2')).boundingBox())?.width <= tablet.width);
  await screenshot(page, '09-engineer-tablet-768x1024');
  await page.setViewportSize(desktop);
});

test('the page raised no uncaught errors', () => {
  requirePage(world.daemon);
  assert.deepEqual(pageErrors, []);
});

/** GET with node:http so the path goes out byte for byte and the body stays encoded. */
function rawGet(target, headers = {}) {
  return new Promise((resolve, reject) => {
    const req = http.request({ host: '127.0.0.1', port: world.daemon.port, path: target, method: 'GET', headers }, (res) => {
      const chunks = [];
      res.on('data', (c) => chunks.push(c));
      res.on('end', () => resolve({ status: res.statusCode, headers: res.headers, body: Buffer.concat(chunks) }));
      res.on('error', reject);
    });
    req.on('error', reject);
    req.end();
  });
}
