// The browser tests' and benchmark's world: a real rotaryd on a fresh data
// directory, serving web/dist-timings (the page as production builds it, plus the
// redraw timings hook window.__rotary: npm run build:timings, which npm run
// test:browser and bench:browser run first), the GTM T2 loaded through the public
// API, runs on rotaryd's own simulated rig, and Debian's Chromium driven by playwright-core.
// Nothing here downloads a browser: the executable is /usr/bin/chromium.
import assert from 'node:assert/strict';
import { spawn, execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, mkdirSync, readFileSync, rmSync, statSync, openSync, closeSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

// web/test/browser/harness.mjs → web/ → the repository.
export const webDir = fileURLToPath(new URL('../../', import.meta.url));
export const repoRoot = path.resolve(webDir, '..');
// WEB_DIST: serve another build (a snapshot, while web/dist-timings is being rebuilt).
export const distDir = process.env.WEB_DIST ? path.resolve(process.env.WEB_DIST) : path.join(webDir, 'dist-timings');
export const screenshotDir = fileURLToPath(new URL('./screenshots/', import.meta.url));
export const rotarydPath = process.env.ROTARYD
  ? path.resolve(process.env.ROTARYD)
  : path.resolve(webDir, '../build/default/server/daemon/rotaryd');
export const chromiumPath = process.env.CHROMIUM ?? '/usr/bin/chromium';

export const gtmAircraftJson = path.join(repoRoot, 'data/gtm-t2/aircraft.json');
export const gtmNeutralCsv = path.join(repoRoot, 'data/gtm-t2/rb_neutral.csv');
/** Rows of rb_neutral.csv: a prediction over the full table uses this many points. */
export const gtmNeutralRows = 4347;

export const desktop = { width: 1280, height: 800 };
export const tablet = { width: 768, height: 1024 };

/**
 * Poll `probe` until it returns a truthy value (which is returned), or fail after
 * `timeoutMs` with `what` naming the condition that never came true. A probe that
 * throws counts as "not yet" (an element not there yet, a request refused), its
 * last error quoted in the failure; but a failed assert inside a probe is a
 * verdict, not a "not yet", and fails at once.
 */
export async function waitFor(what, probe, { timeoutMs = 20_000, intervalMs = 50 } = {}) {
  const deadline = Date.now() + timeoutMs;
  let lastError;
  for (;;) {
    try {
      const v = await probe();
      if (v) return v;
    } catch (e) {
      if (e?.code === 'ERR_ASSERTION') throw e;
      lastError = e;
    }
    if (Date.now() > deadline) {
      const why = lastError ? ` (last error: ${lastError.message ?? lastError})` : '';
      throw new Error(`timed out after ${timeoutMs} ms waiting for ${what}${why}`);
    }
    await new Promise((r) => setTimeout(r, intervalMs));
  }
}

/** An error from the API, carrying the problem+json body. */
export class ApiError extends Error {
  constructor(method, url, status, problem) {
    super(`${method} ${url} → ${status}: ${problem?.detail ?? problem?.title ?? JSON.stringify(problem)}`);
    this.status = status;
    this.problem = problem;
  }
}

/** A small client of rotaryd's API for one bearer token. */
export function apiClient(baseUrl, token) {
  async function request(method, apiPath, { json, body, contentType, headers = {} } = {}) {
    const url = new URL(apiPath, baseUrl).href;
    const h = { ...headers };
    if (token) h.authorization = `Bearer ${token}`;
    let payload = body;
    if (json !== undefined) {
      payload = JSON.stringify(json);
      h['content-type'] = 'application/json';
    } else if (contentType) {
      h['content-type'] = contentType;
    }
    const res = await fetch(url, { method, headers: h, body: payload });
    const text = await res.text();
    const isJson = (res.headers.get('content-type') ?? '').includes('json');
    const value = isJson && text ? JSON.parse(text) : text;
    if (!res.ok) throw new ApiError(method, apiPath, res.status, isJson ? value : { detail: text });
    return value;
  }
  return {
    token,
    get: (p) => request('GET', p),
    post: (p, json) => request('POST', p, { json }),
    put: (p, json) => request('PUT', p, { json }),
    postCsv: (p, csv) => request('POST', p, { body: csv, contentType: 'text/csv' }),
  };
}

/** Whether this rotaryd build knows an option (its --help names it). */
function rotarydHasOption(option) {
  const help = execFileSync(rotarydPath, ['--help'], { encoding: 'utf8' });
  return help.includes(option);
}

/**
 * Start rotaryd on a fresh temporary data directory with any free HTTP and
 * acquisition ports, serving distDir. Resolves once it has written the port file
 * (which it does after it listens) and its tokens.
 */
export async function startDaemon({ webDist = distDir } = {}) {
  try {
    statSync(rotarydPath);
  } catch {
    throw new Error(`rotaryd not found at ${rotarydPath}: build it (cmake --build --preset default --target rotaryd) or set ROTARYD`);
  }
  const tmp = mkdtempSync(path.join(tmpdir(), 'rotary-browser-'));
  const dataDir = path.join(tmp, 'var');
  mkdirSync(dataDir);
  const args = ['--data-dir', dataDir, '--http', '127.0.0.1:0', '--acquisition', '127.0.0.1:0', '--console-log-level', 'warn'];
  // Until the lead's --web-dir lands, the API-only tests can still run.
  const servesWeb = rotarydHasOption('--web-dir');
  if (servesWeb) args.push('--web-dir', webDist);
  const logPath = path.join(tmp, 'console.log');
  const logFd = openSync(logPath, 'w');
  const child = spawn(rotarydPath, args, { stdio: ['ignore', logFd, logFd] });
  closeSync(logFd);
  let exited = null;
  const exitPromise = new Promise((resolve) => {
    child.on('exit', (code, signal) => {
      exited = { code, signal };
      resolve(exited);
    });
  });
  const consoleText = () => {
    try {
      return readFileSync(logPath, 'utf8');
    } catch {
      return '';
    }
  };

  const portFile = path.join(dataDir, 'rotaryd.port');
  try {
    await waitFor(`rotaryd to write ${portFile}`, () => {
      if (exited) throw new Error(`rotaryd exited (${JSON.stringify(exited)}): ${consoleText()}`);
      return statSync(portFile, { throwIfNoEntry: false })?.size > 0;
    }, { timeoutMs: 30_000 });
  } catch (e) {
    child.kill('SIGKILL');
    rmSync(tmp, { recursive: true, force: true });
    throw e;
  }
  const port = Number(readFileSync(portFile, 'utf8').trim());
  const baseUrl = `http://127.0.0.1:${port}`;
  const tokens = JSON.parse(readFileSync(path.join(dataDir, 'tokens.json'), 'utf8'));
  for (const role of ['admin', 'operator', 'engineer']) {
    if (typeof tokens[role] !== 'string') throw new Error(`tokens.json has no ${role} token`);
  }

  // If the process ends before stop() is awaited (node:test's own SIGINT/SIGTERM
  // handler calls process.exit at once), only synchronous work runs: kill rotaryd
  // outright (so it writes nothing more) and remove its directory.
  const onExit = () => {
    if (!exited) child.kill('SIGKILL');
    rmSync(tmp, { recursive: true, force: true });
  };
  process.on('exit', onExit);

  let stopped = false;
  async function stop() {
    if (stopped) return;
    stopped = true;
    process.off('exit', onExit);
    if (!exited) {
      child.kill('SIGTERM');
      // rotaryd drains in-flight requests for up to its grace period (10 s):
      // give it that and a margin, then stop it hard.
      const timer = setTimeout(() => child.kill('SIGKILL'), 15_000);
      await exitPromise;
      clearTimeout(timer);
    }
    rmSync(tmp, { recursive: true, force: true });
  }

  return {
    baseUrl,
    port,
    dataDir,
    tokens,
    servesWeb,
    consoleText,
    stop,
    api: (role) => apiClient(baseUrl, tokens[role]),
  };
}

/**
 * The GTM T2 as the README's "Using it" loads it, through the API: the aircraft,
 * its neutral rotary-balance table (4347 rows, configuration "complete" from the
 * CSV's config column) and the configuration "BWHV-rotary" that runs measure.
 */
export async function loadGtm(op, { configurationName = 'BWHV-rotary' } = {}) {
  const aircraft = await op.post('/api/v1/aircraft', JSON.parse(readFileSync(gtmAircraftJson, 'utf8')));
  const imported = await op.postCsv(`/api/v1/aircraft/${aircraft.id}/import`, readFileSync(gtmNeutralCsv, 'utf8'));
  const configuration = await op.post(`/api/v1/aircraft/${aircraft.id}/configurations`, {
    name: configurationName,
    components: ['B', 'W', 'H', 'V'],
  });
  const detail = await op.get(`/api/v1/aircraft/${aircraft.id}`);
  return {
    aircraftId: aircraft.id,
    massCase: detail.mass_cases?.[0],
    importedConfigurationId: imported.configuration_id,
    importedDatasetId: imported.datasets[0].id,
    importedPoints: imported.datasets[0].points,
    configurationId: configuration.id,
  };
}

/**
 * A test matrix for the simulated GTM rig. Fast pace runs the rig as fast as it
 * can reduce; each point's time is mostly its samples (revolutions / rate × sample
 * rate), so `revolutions` and `sample_rate_hz` set how long a run lasts.
 * The matrix is tools/demo.sh's: α finer about the GTM's spin (≈ 35–40°), β to ±10°
 * (the equilibria's β must lie inside the tested β), nine rates; 540 points. Points
 * go α by α, so the stable mode is bracketed once α = 40° is done: measured, the
 * first stable mode is predicted after 294 of the 541 points (54%).
 */
export function runBody(configurationId, overrides = {}) {
  return {
    configuration_id: configurationId,
    kind: 'wind_on',
    controls: { de_deg: 0, da_deg: 0, dr_deg: 0 },
    matrix: {
      alpha_deg: [0, 10, 20, 25, 30, 35, 40, 45, 50, 60, 70, 80],
      beta_deg: [-10, -5, 0, 5, 10],
      omega_b_2v: [-0.5, -0.3, -0.15, -0.05, 0, 0.05, 0.15, 0.3, 0.5],
    },
    revolutions: 8,
    pace: 'fast',
    seed: 1,
    ...overrides,
  };
}

/** Queue a run and return its record (with dataset_id). */
export async function startRun(op, body) {
  const { id } = await op.post('/api/v1/runs', body);
  return op.get(`/api/v1/runs/${id}`);
}

export const finishedStates = new Set(['completed', 'failed', 'aborted']);

/** Wait until a run reaches a final state; fail if it is not `completed`. */
export async function waitForRunCompleted(api, runId, { timeoutMs = 120_000 } = {}) {
  const run = await waitFor(`run ${runId} to finish`, async () => {
    const r = await api.get(`/api/v1/runs/${runId}`);
    return finishedStates.has(r.state) ? r : null;
  }, { timeoutMs, intervalMs: 200 });
  if (run.state !== 'completed') throw new Error(`run ${runId} ended ${run.state}: ${run.message}`);
  return run;
}

/**
 * The stored prediction once it is over every point of the dataset (call it after
 * the run that adds them has completed). Predictions are computed after points are
 * stored, coalesced, so the one read right after a run may be over fewer points;
 * and points_used counts distinct (α, β, Ω̄), repeats combined, so it cannot be
 * compared with the dataset's point count. The reference is the same mass case
 * predicted inline now, over all the points: the stored one is final when it is
 * the same prediction.
 */
export async function waitForFinalPrediction(api, datasetId, massCase, { timeoutMs = 30_000 } = {}) {
  const { id, aircraft_id, updated_at, ...fields } = massCase;
  const now = await api.post(`/api/v1/datasets/${datasetId}/predict`, fields);
  // The same points give the same modes up to the last bits (repeats are combined
  // in whatever order the points were read: 36.58773308416232 vs …2316 is seen), so
  // the numbers are compared to 1e-9 relative, far below any change one point makes.
  const key = (p) => JSON.stringify([p.points_used, p.modes.map((m) =>
    [m.direction, m.stable, m.alpha_deg.toPrecision(10), m.omega_b_2v.toPrecision(10)])]);
  let last = null;
  return waitFor(`the stored prediction of dataset ${datasetId} to be over all its points (${now.points_used} distinct)`,
    async () => {
      const p = await api.get(`/api/v1/datasets/${datasetId}/prediction?mass_case=${id}`);
      last = p;
      return key(p) === key(now) ? p : null;
    }, { timeoutMs, intervalMs: 100 }).catch((e) => {
    throw new Error(`${e.message}: stored ${last && key(last)} (computed ${last?.computed_at}), inline ${key(now)}`);
  });
}

/**
 * The rotating tare of a configuration: a wind-off run over the same matrix, so
 * that the wind-on points are corrected (without it they are stored flagged
 * no_tare, with the model's own rotating loads left in their coefficients).
 */
export async function runTare(op, configurationId, overrides = {}) {
  const body = runBody(configurationId, { kind: 'tare', seed: 100, ...overrides });
  delete body.controls; // a tare is wind-off: control deflections do not enter it
  const run = await startRun(op, body);
  return waitForRunCompleted(op, run.id);
}

/** Launch Debian's Chromium headless (never a downloaded browser). */
export async function launchBrowser() {
  let chromium;
  try {
    ({ chromium } = await import('playwright-core'));
  } catch (e) {
    throw new Error(`playwright-core is not installed in ${webDir}node_modules (cd web && npm ci): ${e.message}`);
  }
  try {
    statSync(chromiumPath);
  } catch {
    throw new Error(`${chromiumPath} is missing (apt-get install chromium)`);
  }
  return chromium.launch({ executablePath: chromiumPath, headless: true, args: ['--no-sandbox'] });
}

/**
 * Everything a test file needs, stopped in reverse order by `close()`, which is
 * also run on SIGINT/SIGTERM and on an uncaught failure so that no rotaryd or
 * Chromium outlives the tests.
 */
export async function openWorld({ browser: wantBrowser = true } = {}) {
  const closers = [];
  let closed = false;
  async function close() {
    if (closed) return;
    closed = true;
    for (const c of closers.reverse()) {
      try {
        await c();
      } catch (e) {
        console.error(`cleanup: ${e.message}`);
      }
    }
  }
  const onSignal = (sig) => {
    close().finally(() => process.exit(sig === 'SIGINT' ? 130 : 143));
  };
  process.once('SIGINT', onSignal);
  process.once('SIGTERM', onSignal);
  closers.push(() => {
    process.off('SIGINT', onSignal);
    process.off('SIGTERM', onSignal);
  });
  try {
    const daemon = await startDaemon();
    closers.push(() => daemon.stop());
    let browser = null;
    if (wantBrowser) {
      browser = await launchBrowser();
      closers.push(() => browser.close());
    }
    return { daemon, browser, close };
  } catch (e) {
    await close();
    throw e;
  }
}

/** The selector of a data-testid (web/README.md's contract). */
export const tid = (id) => `[data-testid="${id}"]`;

/** Sign in through the page's form and wait for the role it reports. */
export async function signIn(p, token, expectedRole) {
  await p.locator(tid('token-input')).fill(token);
  await p.locator(tid('sign-in')).click();
  await waitFor(`the role element to say "${expectedRole}"`, async () =>
    (await p.locator(tid('role')).textContent())?.trim() === expectedRole);
}

/**
 * Bring a panel to the front: the page shows one panel at a time behind tabs
 * (nav-runs, nav-dataset, nav-simulations; not in the README's contract).
 */
export async function showPanel(p, name, visibleTestid) {
  const target = p.locator(tid(visibleTestid));
  if (await target.isVisible()) return;
  const tab = p.locator(tid(`nav-${name}`));
  if (await tab.count()) await tab.click();
  await waitFor(`${visibleTestid} to be visible after choosing the ${name} panel`, () => target.isVisible());
}

/** Save a screenshot as screenshots/NAME.png. */
export async function screenshot(page, name) {
  mkdirSync(screenshotDir, { recursive: true });
  await page.screenshot({ path: path.join(screenshotDir, `${name}.png`), fullPage: true });
}

// ---- Helpers of panels.mjs (the dataset view's other panels) and sim_panel.mjs (the 6-DOF panel) ----

export const gtmDir = path.join(repoRoot, 'data/gtm-t2');
export const trainerAircraftJson = path.join(repoRoot, 'data/trainer/aircraft.json');

/** The attributes a figure container carries after each redraw (web/README.md's contract; run.mjs uses it too). */
export async function figureState(p, testid) {
  const s = await p.locator(tid(testid)).evaluate((el) => ({
    series: el.getAttribute('data-series'),
    points: el.getAttribute('data-points'),
    shaded: el.getAttribute('data-shaded'),
    redraws: el.getAttribute('data-redraws'),
  }));
  return {
    series: s.series === null ? null : JSON.parse(s.series),
    points: Number(s.points),
    shaded: Number(s.shaded),
    redraws: Number(s.redraws),
  };
}

/**
 * The GTM T2 with rotary-balance tables of one configuration at several control
 * settings, imported through the API as tools/demo.sh's `rotaryctl load` does. By
 * default the neutral, pro-spin-right (δe −20, δr −30) and recovery-right (δe 20,
 * δr 30) tables: their rows all name config "complete", so the three datasets are
 * of one configuration, which is what GET /configurations/{id}/recovery compares.
 * Returns the aircraft, its mass case, the configuration and a dataset id per table.
 */
export async function loadGtmControlTables(op, tables = ['rb_neutral', 'rb_prospin_right', 'rb_recovery_right']) {
  const aircraft = await op.post('/api/v1/aircraft', JSON.parse(readFileSync(gtmAircraftJson, 'utf8')));
  const datasets = {};
  let configurationId = null;
  for (const name of tables) {
    const imported = await op.postCsv(`/api/v1/aircraft/${aircraft.id}/import`,
      readFileSync(path.join(gtmDir, `${name}.csv`), 'utf8'));
    if (imported.datasets.length !== 1) throw new Error(`${name}.csv imported as ${imported.datasets.length} datasets, not one`);
    if (configurationId !== null && imported.configuration_id !== configurationId) {
      throw new Error(`${name}.csv went to configuration ${imported.configuration_id}, not ${configurationId}`);
    }
    configurationId = imported.configuration_id;
    datasets[name] = imported.datasets[0].id;
  }
  const detail = await op.get(`/api/v1/aircraft/${aircraft.id}`);
  return { aircraftId: aircraft.id, massCaseId: detail.mass_cases[0].id, configurationId, datasets };
}

/**
 * A component build-up of the trainer (data/trainer/README.md): configurations B,
 * BW, BWH and BWHV, each a tare run and a wind-on run on the simulated rig with the
 * analytic trainer as truth, on tools/demo.sh's build-up matrix (36 points a run,
 * ~0.2 s each at fast pace). `lastExtraRates` adds rates to the last
 * configuration's runs only: conditions measured on one configuration, which the
 * build-up leaves out. `extra` (a matrix) is measured on every configuration
 * after the main matrix, by a tare and a wind-on run of its own whose points join
 * the same dataset: conditions some α, β have and others not.
 * Returns {aircraftId, byName: {B: {id, datasetId, runIds}, …}}.
 */
export async function loadTrainerBuildup(op, {
  names = ['B', 'BW', 'BWH', 'BWHV'],
  matrix = { alpha_deg: [0, 10, 20, 30, 40, 50], beta_deg: [0, 5], omega_b_2v: [-0.3, 0, 0.3] },
  lastExtraRates = [],
  extra = null,
  seed = 200,
} = {}) {
  const aircraft = await op.post('/api/v1/aircraft', JSON.parse(readFileSync(trainerAircraftJson, 'utf8')));
  const byName = {};
  for (const [i, name] of names.entries()) {
    const configuration = await op.post(`/api/v1/aircraft/${aircraft.id}/configurations`, { name, components: [...name] });
    const main = i === names.length - 1 ? { ...matrix, omega_b_2v: [...matrix.omega_b_2v, ...lastExtraRates] } : matrix;
    const runIds = [];
    let datasetId = null;
    for (const m of extra ? [main, extra] : [main]) {
      const common = { configuration_id: configuration.id, matrix: m, revolutions: 8, pace: 'fast' };
      const tare = await startRun(op, { ...common, kind: 'tare', seed: seed++ });
      await waitForRunCompleted(op, tare.id, { timeoutMs: 30_000 });
      const windOn = await startRun(op, { ...common, kind: 'wind_on', truth: { model: 'trainer' }, seed: seed++ });
      const done = await waitForRunCompleted(op, windOn.id, { timeoutMs: 30_000 });
      if (datasetId !== null && done.dataset_id !== datasetId) {
        throw new Error(`run ${done.id} of ${name} went to dataset ${done.dataset_id}, not ${datasetId}`);
      }
      datasetId = done.dataset_id;
      runIds.push(done.id);
    }
    byName[name] = { id: configuration.id, datasetId, runIds };
  }
  return { aircraftId: aircraft.id, byName };
}

// How long the page may take to show what the API already has: a fetch or two
// from a local rotaryd (the largest, a GTM table's points, ~1.5 MB of JSON) and a
// redraw, ~100-300 ms when idle; 10 s leaves room for a loaded 2-core machine.
export const PAGE_MS = 10_000;

/** Fail the test unless this rotaryd serves the page and the test build is there. */
export function requirePage(daemon) {
  assert.ok(daemon.servesWeb, 'this rotaryd has no --web-dir option: rebuild it with the lead\'s web serving');
  assert.ok(existsSync(path.join(distDir, 'index.html')), `${distDir}/index.html is missing: run npm run build:timings first`);
}

/**
 * A record of the pages' uncaught errors and console errors: `watch(p, name)`
 * records page `p`'s, prefixed by `name`, in `errors`. `refusalsExpected` holds the
 * requests ({path, status}) a test makes the page send knowing the API refuses
 * them: Chromium logs each refused response as a console error, which is then
 * expected.
 */
export function pageErrorLog() {
  const errors = [];
  const refusalsExpected = [];
  function watch(p, name) {
    p.on('pageerror', (e) => errors.push(`${name}: ${e.message}`));
    p.on('console', (m) => {
      if (m.type() !== 'error') return;
      const status = Number(/^Failed to load resource: the server responded with a status of (\d+)/.exec(m.text())?.[1]);
      const at = m.location()?.url ? new URL(m.location().url).pathname : null;
      if (refusalsExpected.some((r) => r.path === at && r.status === status)) return;
      errors.push(`${name} console: ${m.text()}${at ? ` (${at})` : ''}`);
    });
  }
  return { errors, refusalsExpected, watch };
}

/** Page `page`, signed in to `daemon` as an engineer (once; later calls find it so). */
export async function engineerPage(page, daemon) {
  requirePage(daemon);
  const role = page.locator(tid('role'));
  if (page.url().startsWith(daemon.baseUrl) && (await role.isVisible()) && (await role.textContent())?.trim() === 'engineer') {
    return page;
  }
  await page.goto(daemon.baseUrl + '/');
  await signIn(page, daemon.tokens.engineer, 'engineer');
  return page;
}

/** The values of a select's options. */
export const optionValues = (select) => select.locator('option').evaluateAll((os) => os.map((o) => o.value));

/** Wait until a select offers `value`, then choose it. */
export async function choose(select, value, what) {
  await waitFor(`${what} to offer ${value}`, async () => {
    const values = await optionValues(select);
    if (!values.includes(String(value))) throw new Error(`offered [${values}]`);
    return true;
  }, { timeoutMs: PAGE_MS });
  await select.selectOption(String(value));
}

/** Wait for a figure's state to satisfy `ok`, failing with the last state seen. */
export async function waitForFigure(p, testid, what, ok) {
  let last = null;
  return waitFor(`${testid}: ${what}`, async () => {
    last = await figureState(p, testid);
    return ok(last) ? last : null;
  }, { timeoutMs: PAGE_MS }).catch((e) => {
    throw new Error(`${e.message}; last ${testid} state: ${JSON.stringify(last)}`);
  });
}
