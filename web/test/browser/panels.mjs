// Browser tests of the dataset view's panels that run.mjs does not cover, against
// a real rotaryd (npm run test:browser): the coefficient-vs-Ω̄ figure with its
// overlays, the component build-up, the recovery verdict, the two downloads, and
// the page used with the keyboard only. One daemon and one Chromium for the file.
// The world is loaded through the public API before the page opens: the GTM T2
// with its neutral, pro-spin and recovery tables, and the trainer's build-up
// measured on the simulated rig. Every test compares the page with what the API
// answers. The contract is web/README.md; sim_panel.mjs tests the 6-DOF panel.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import {
  openWorld, waitFor, screenshot, desktop, tid, showPanel, figureState, loadGtmControlTables, loadTrainerBuildup,
  PAGE_MS, requirePage, engineerPage, pageErrorLog, optionValues, choose, waitForFigure,
} from './harness.mjs';

// Conditions match as the server matches build-up conditions (openapi.json,
// GET /aircraft/{id}/buildup: α and β to 0.01°, Ω̄ to 0.0001), and as the page says
// it matches them (src/transforms.js).
const ANGLE_STEP_DEG = 0.01;
const OMEGA_STEP = 1e-4;
const near = (a, b) => Math.abs(a - b) <= ANGLE_STEP_DEG + 1e-9;

// The α, β with one Ω̄ more than the others (see before()).
const EXTRA = { alpha: 30, beta: 5 };

let world;
let op;
let eng;
let gtm; // the GTM T2: neutral, pro-spin-right and recovery-right datasets of "complete"
let trainer; // the trainer's build-up: B, BW, BWH, BWHV
let context;
let page;
const { errors: pageErrors, watch: watchErrors } = pageErrorLog();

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
  context = await world.browser.newContext({ viewport: desktop, acceptDownloads: true });
  page = await context.newPage();
  watchErrors(page, 'page');
});

after(async () => {
  await world?.close();
});

/** Show dataset `id` in the dataset view. */
async function showDataset(p, id) {
  await showPanel(p, 'dataset', 'dataset-select');
  const select = p.locator(tid('dataset-select'));
  if ((await select.inputValue()) !== String(id)) await choose(select, id, 'dataset-select');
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
  const p = await engineerPage(page, world.daemon);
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
  const p = await engineerPage(page, world.daemon);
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
  const p = await engineerPage(page, world.daemon);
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
  const p = await engineerPage(page, world.daemon);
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
  // The panel reads the recovery again (debounced) after each prediction event of
  // the configuration: the datasets' live predictions may still be landing when the
  // page opens, so it is waited for to catch up with the API's answer above.
  let last = null;
  await waitFor(`recovery-panel to show the API's ${r.directions.length} verdicts`, async () => {
    last = await shown();
    return last.verdicts.length === r.directions.length &&
      r.directions.every((d) => last.verdicts.some((v) => v.direction === d.direction && v.verdict === d.verdict));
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

test('download-dataset and download-buildup save what GET of the same path with the same token answers, under rotaryd\'s filename', async () => {
  const p = await engineerPage(page, world.daemon);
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
  requirePage(world.daemon);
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
  requirePage(world.daemon);
  assert.deepEqual(pageErrors, []);
});
