// The dashboard's two budgets, measured in Chromium against a real rotaryd
// (npm run bench:browser):
//   - redraw latency: with the full GTM T2 neutral table on screen (4347 points, so
//     every prediction the page redraws covers 4347+), a fast run streams into that
//     same dataset; window.__rotary.redraws gives, per event, the time from its
//     arrival in the page to the end of the redraw of every figure it changed.
//     Goal: p99 ≤ 50 ms, for point and prediction events each.
//   - page weight: the bytes on the wire for loading the page (every static file it
//     fetches, gzip as Chromium asks for it), total and per file. Goal: ≤ 200 kB.
// It fails (exit 1) only when it cannot measure; a missed goal is reported, not fatal.
//   BENCH_REPEAT=1        fast runs streamed one after another into the dataset
//   BENCH_REVOLUTIONS=8   revolutions per point (the run's length: 540 points)
//   BENCH_PROFILE=1       also sample the page's main thread during the run (CDP
//                         Profiler) and print the functions with the most self time
import {
  openWorld, loadGtm, runBody, startRun, runTare, waitFor, waitForRunCompleted, screenshot, desktop, gtmNeutralRows,
  tid, signIn, showPanel, waitForFinalPrediction,
} from './harness.mjs';

const goalP99Ms = 50;
const goalPageBytes = 200 * 1000; // "200 kB": kilo as 1000, the stricter reading is 204 800
const repeat = Number(process.env.BENCH_REPEAT ?? 1);
const revolutions = Number(process.env.BENCH_REVOLUTIONS ?? 8);
const profile = process.env.BENCH_PROFILE === '1';

/** The functions of a CDP CPU profile with the most self time, as printable lines. */
function topSelfTime(cpuProfile, n = 15) {
  const byNode = new Map(cpuProfile.nodes.map((node) => [node.id, node]));
  const selfMs = new Map();
  const dt = cpuProfile.timeDeltas;
  for (let i = 0; i < cpuProfile.samples.length; i += 1) {
    const f = byNode.get(cpuProfile.samples[i]).callFrame;
    const key = `${f.functionName || '(anonymous)'} ${f.url.split('/').pop()}:${f.lineNumber + 1}`;
    selfMs.set(key, (selfMs.get(key) ?? 0) + (dt[i + 1] ?? 0) / 1000);
  }
  const total = [...selfMs.values()].reduce((a, b) => a + b, 0);
  return [...selfMs.entries()].sort((a, b) => b[1] - a[1]).slice(0, n)
    .map(([k, ms]) => `    ${fmt(ms).padStart(8)} ms ${fmt((100 * ms) / total).padStart(5)}%  ${k}`);
}

/** Nearest-rank quantile of sorted values: the smallest value ≥ q of them. */
function quantile(sorted, q) {
  if (sorted.length === 0) return NaN;
  return sorted[Math.min(sorted.length - 1, Math.max(0, Math.ceil(q * sorted.length) - 1))];
}

function summarise(entries, kind) {
  const ms = entries.filter((e) => e.event === kind).map((e) => e.ms).sort((a, b) => a - b);
  return { kind, count: ms.length, median: quantile(ms, 0.5), p99: quantile(ms, 0.99), max: ms.at(-1) ?? NaN };
}

const fmt = (x, d = 1) => (Number.isFinite(x) ? x.toFixed(d) : '—');
const kB = (b) => (b / 1000).toFixed(1);

/**
 * Load the page in a fresh context (empty cache) and count the encoded bytes of
 * every static file: Chromium's own Network events give the body bytes as they
 * arrived (Network.dataReceived's encodedDataLength) and the total with headers
 * (loadingFinished). The API's JSON and event stream are data, not page weight.
 */
async function measurePageWeight(browser, daemon) {
  const context = await browser.newContext({ viewport: desktop });
  const page = await context.newPage();
  const cdp = await context.newCDPSession(page);
  await cdp.send('Network.enable');
  await cdp.send('Network.setCacheDisabled', { cacheDisabled: true });
  const requests = new Map();
  cdp.on('Network.responseReceived', ({ requestId, response }) => {
    const h = Object.fromEntries(Object.entries(response.headers).map(([k, v]) => [k.toLowerCase(), v]));
    requests.set(requestId, {
      url: response.url, status: response.status, type: h['content-type'] ?? '', encoding: h['content-encoding'] ?? '',
      contentLength: h['content-length'] !== undefined ? Number(h['content-length']) : null, body: 0, wire: null,
    });
  });
  cdp.on('Network.dataReceived', ({ requestId, encodedDataLength }) => {
    const r = requests.get(requestId);
    if (r) r.body += encodedDataLength;
  });
  cdp.on('Network.loadingFinished', ({ requestId, encodedDataLength }) => {
    const r = requests.get(requestId);
    if (r) r.wire = encodedDataLength;
  });
  await page.goto(daemon.baseUrl + '/', { waitUntil: 'load' });
  // Signed in and a dataset chosen: whatever the page fetches to be of use (chunks
  // loaded on demand included) counts.
  await signIn(page, daemon.tokens.engineer, 'engineer');
  await showPanel(page, 'dataset', 'dataset-select');
  await waitFor('the static files to finish loading', () =>
    [...requests.values()].filter((r) => !new URL(r.url).pathname.startsWith('/api/')).every((r) => r.wire !== null));
  const files = [...requests.values()]
    .filter((r) => !new URL(r.url).pathname.startsWith('/api/'))
    .map((r) => ({ ...r, path: new URL(r.url).pathname, bytes: r.contentLength ?? r.body }));
  await context.close();
  return files;
}

async function main() {
  const world = await openWorld();
  let failed = false;
  try {
    const { daemon, browser } = world;
    if (!daemon.servesWeb) throw new Error('this rotaryd has no --web-dir: it cannot serve the page');
    const op = daemon.api('operator');
    const gtm = await loadGtm(op);
    if (gtm.importedPoints !== gtmNeutralRows) throw new Error(`the import stored ${gtm.importedPoints} points, not ${gtmNeutralRows}`);

    // ---- page weight ----
    const files = await measurePageWeight(browser, daemon);
    if (files.length === 0) throw new Error('no static file was fetched');

    // ---- redraw latency ----
    // The run goes to configuration "complete" at neutral controls: the imported
    // table's own dataset, as tests/bench/run_latency_bench.sh's "full" case. A tare
    // first, as in the tunnel (and so the points are corrected, not flagged).
    const body = runBody(gtm.importedConfigurationId, { revolutions });
    await runTare(op, gtm.importedConfigurationId, { matrix: body.matrix, revolutions: 4 });

    const context = await browser.newContext({ viewport: desktop });
    const page = await context.newPage();
    const pageErrors = [];
    page.on('pageerror', (e) => pageErrors.push(e.message));
    // Predictions come with their curves (?detail=prediction): the page fetches
    // GET /datasets/{id}/prediction only for an event without them (after a
    // reconnection). Counted, to show whether any redraw waited on one.
    let measuring = false;
    const predictionFetchMs = [];
    page.on('requestfinished', (req) => {
      if (measuring && /\/api\/v1\/datasets\/\d+\/prediction/.test(req.url())) {
        const t = req.timing();
        if (t.responseEnd >= 0) predictionFetchMs.push(t.responseEnd);
      }
    });
    // Main-thread tasks over 50 ms (drawing, parsing the curves' JSON): where a
    // redraw's time goes when it is not the network.
    await page.addInitScript(() => {
      window.__benchLongTasks = [];
      new PerformanceObserver((list) => {
        for (const e of list.getEntries()) window.__benchLongTasks.push({ at: e.startTime, ms: e.duration });
      }).observe({ type: 'longtask', buffered: true });
    });
    await page.goto(daemon.baseUrl + '/');
    await signIn(page, daemon.tokens.engineer, 'engineer');
    await showPanel(page, 'dataset', 'dataset-select');
    await waitFor(`dataset ${gtm.importedDatasetId} among dataset-select's options`, async () =>
      (await page.locator(`${tid('dataset-select')} option`).evaluateAll((os) => os.map((o) => o.value)))
        .includes(String(gtm.importedDatasetId)));
    await page.locator(tid('dataset-select')).selectOption(String(gtm.importedDatasetId));
    await waitFor('fig-2 … fig-7 to plot the full table and a mode to be listed', async () => {
      for (const f of ['fig-2', 'fig-3', 'fig-4', 'fig-5', 'fig-6', 'fig-7']) {
        if (!(Number(await page.locator(tid(f)).getAttribute('data-points')) > 0)) return false;
      }
      return (await page.locator(tid('mode-row')).count()) > 0;
    }, { timeoutMs: 30_000 });
    const pointsOnScreen = {};
    for (const f of ['fig-2', 'fig-3', 'fig-4', 'fig-5', 'fig-6', 'fig-7']) {
      pointsOnScreen[f] = Number(await page.locator(tid(f)).getAttribute('data-points'));
    }
    // Only what the run causes: entries from here on.
    const from = await page.evaluate(() => window.__rotary?.redraws?.length ?? -1);
    const longFrom = await page.evaluate(() => ({ n: window.__benchLongTasks.length, t: performance.now() }));
    if (from < 0) throw new Error('window.__rotary.redraws is not there');

    const cdp = profile ? await context.newCDPSession(page) : null;
    if (cdp) {
      await cdp.send('Profiler.enable');
      await cdp.send('Profiler.setSamplingInterval', { interval: 200 });
      await cdp.send('Profiler.start');
    }
    measuring = true;
    const runs = [];
    for (let i = 0; i < repeat; i += 1) {
      const t0 = Date.now();
      const run = await startRun(op, { ...body, seed: 10 + i });
      if (run.dataset_id !== gtm.importedDatasetId) {
        throw new Error(`run ${run.id} writes to dataset ${run.dataset_id}, not the imported ${gtm.importedDatasetId}`);
      }
      const done = await waitForRunCompleted(op, run.id);
      runs.push({ id: run.id, points: done.points_done, seconds: (Date.now() - t0) / 1000 });
    }
    // Until the page has drawn the last prediction: the one over every point.
    const final = await waitForFinalPrediction(op, gtm.importedDatasetId, gtm.massCase);
    await waitFor(`the page to draw the final prediction (${final.points_used} points)`, async () => {
      const rows = await page.locator(tid('mode-row')).evaluateAll((rs) => rs.map((r) => Number(r.getAttribute('data-alpha-deg'))));
      return rows.length === final.modes.length
        && final.modes.every((m) => rows.some((a) => Math.abs(a - m.alpha_deg) <= 1e-6 * Math.abs(m.alpha_deg)));
    }, { timeoutMs: 30_000 });
    const cpuProfile = cdp ? (await cdp.send('Profiler.stop')).profile : null;
    await screenshot(page, 'bench-full-dataset');
    const entries = await page.evaluate((n) => window.__rotary.redraws.slice(n), from);
    const longTasks = await page.evaluate(({ n, t }) => ({
      list: window.__benchLongTasks.slice(n).map((e) => e.ms),
      span: performance.now() - t,
    }), longFrom);
    await context.close();

    // ---- report ----
    const point = summarise(entries, 'point');
    const prediction = summarise(entries, 'prediction');
    const streamed = runs.reduce((s, r) => s + r.points - 1, 0); // each run's zero point is not stored
    console.log(`\nRedraw latency, Chromium ${browser.version()}, full GTM T2 dataset (${gtmNeutralRows} imported + ${streamed} streamed points; the final prediction over ${final.points_used} distinct conditions)`);
    console.log(`  runs: ${runs.map((r) => `#${r.id} ${r.points} points (with its zero) in ${r.seconds.toFixed(1)} s`).join(', ')}`);
    console.log(`  points plotted before the run: ${Object.entries(pointsOnScreen).map(([f, n]) => `${f} ${n}`).join(', ')}`);
    console.log('  event        count   median ms   p99 ms   max ms');
    for (const s of [point, prediction]) {
      console.log(`  ${s.kind.padEnd(11)} ${String(s.count).padStart(6)} ${fmt(s.median).padStart(11)} ${fmt(s.p99).padStart(8)} ${fmt(s.max).padStart(8)}`);
    }
    const fetches = predictionFetchMs.sort((a, b) => a - b);
    console.log(`  of which GET …/prediction (${fetches.length}): median ${fmt(quantile(fetches, 0.5))} ms, p99 ${fmt(quantile(fetches, 0.99))} ms`);
    const busy = longTasks.list.reduce((s, x) => s + x, 0);
    const sortedLong = longTasks.list.sort((a, b) => a - b);
    console.log(`  main-thread tasks > 50 ms meanwhile: ${sortedLong.length}, median ${fmt(quantile(sortedLong, 0.5))} ms, `
      + `max ${fmt(sortedLong.at(-1))} ms, ${fmt((100 * busy) / longTasks.span)}% of the ${fmt(longTasks.span / 1000)} s`);
    if (cpuProfile) {
      console.log('  main thread during the run, by self time (BENCH_PROFILE):');
      for (const line of topSelfTime(cpuProfile)) console.log(line);
    }
    if (point.count === 0 || prediction.count === 0) {
      failed = true;
      console.error(`  cannot measure: ${point.count} point and ${prediction.count} prediction redraws recorded`);
    }

    const total = files.reduce((s, f) => s + f.bytes, 0);
    const wire = files.reduce((s, f) => s + (f.wire ?? 0), 0);
    console.log('\nPage weight (encoded body bytes as served; with headers in the last column)');
    console.log('  file                                         type                     encoding     bytes     wire');
    for (const f of files.sort((a, b) => b.bytes - a.bytes)) {
      console.log(`  ${f.path.padEnd(44)} ${f.type.split(';')[0].padEnd(24)} ${(f.encoding || 'identity').padEnd(9)} ${String(f.bytes).padStart(8)} ${String(f.wire ?? '').padStart(8)}`);
    }
    console.log(`  total: ${kB(total)} kB in ${files.length} files (${kB(wire)} kB with headers)`);
    const notGzipped = files.filter((f) => f.encoding !== 'gzip' && /javascript|css|html/.test(f.type));
    if (notGzipped.length) console.log(`  not gzip-encoded: ${notGzipped.map((f) => f.path).join(', ')}`);
    if (pageErrors.length) console.log(`\n  page errors: ${pageErrors.join(' | ')}`);

    const p99Met = point.p99 <= goalP99Ms && prediction.p99 <= goalP99Ms;
    console.log('\nGoals');
    console.log(`  p99 ≤ ${goalP99Ms} ms: ${p99Met ? 'met' : 'NOT met'} (point ${fmt(point.p99)} ms, prediction ${fmt(prediction.p99)} ms)`);
    console.log(`  page ≤ ${kB(goalPageBytes)} kB gzipped: ${total <= goalPageBytes ? 'met' : 'NOT met'} (${kB(total)} kB)`);
  } catch (e) {
    failed = true;
    console.error(`bench: ${e.stack ?? e.message}`);
  } finally {
    await world.close();
  }
  process.exitCode = failed ? 1 : 0;
}

await main();
