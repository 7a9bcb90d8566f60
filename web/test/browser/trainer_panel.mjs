// Browser tests of the Trainer and Instructor tabs against a real rotaryd (npm
// run test:browser): the TA-4J (data/trainers/ta4j.json) and its Table A2 card
// loaded through the API; a gamepad (a stubbed navigator.getGamepads) moving the
// controls the state frames echo; an error frame shown without ending the
// flight; an instructor (admin) watching a session, refused a reset before the
// departure, freezing, unfreezing and resetting it to the entry; and Table A2
// items 1-3 flown in real time from the keyboard by key_pilot.mjs, closed-loop on
// the readouts, with the phases the server reports, the card verdict and the
// results (screenshots: the cockpit mid-spin, the instructor, the results). The
// spin flies in real time: ~1.5 min for the file. One daemon and one Chromium.
// What the page sends and gets is read off its WebSockets (Playwright's frame
// events) and compared with the API. The contract is web/README.md.
import { test, before, after, afterEach } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import {
  openWorld, waitFor, screenshot, desktop, repoRoot, tid, showPanel, PAGE_MS, requirePage, pageErrorLog, signIn, choose,
} from './harness.mjs';
import { flyEntry, keyPilot, readCockpit } from './key_pilot.mjs';

const tableA2 = JSON.parse(readFileSync(path.join(repoRoot, 'data/cards/ta4j-table-a2.json'), 'utf8'));

let world;
let op;
let trainer; // {id, name}
let card; // {id, name}: Table A2, stored with the trainer
let pilot; // the student's page (engineer)
let pilotSockets;
// While `routeStream` (the error frame test) the pilot's stream goes through
// Playwright's WebSocket route: routed.server is its server side.
let routeStream = false;
const routed = { server: null };
const { errors: pageErrors, refusalsExpected, watch: watchErrors } = pageErrorLog();
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// The frames of the trainer WebSockets a page opens, by "stream-ID" or "watch-ID":
// received (state, error, end) and sent (control frames), parsed.
function recordSockets(p) {
  const sockets = new Map();
  p.on('websocket', (ws) => {
    const m = /\/trainer-sessions\/(\d+)\/(stream|watch)\?/.exec(ws.url());
    if (!m) return;
    const rec = { received: [], sent: [], closed: false };
    sockets.set(`${m[2]}-${m[1]}`, rec);
    const parse = (list) => (f) => {
      try {
        list.push(JSON.parse(f.payload));
      } catch {
        list.push({ unparsed: String(f.payload) });
      }
    };
    ws.on('framereceived', parse(rec.received));
    ws.on('framesent', parse(rec.sent));
    ws.on('close', () => { rec.closed = true; });
  });
  return sockets;
}

const states = (rec) => rec.received.filter((m) => m.type === 'state');
const lastState = (rec) => states(rec).at(-1) ?? null;
// The phases of the state frames, each once per stretch, in order.
const phasesOf = (rec) => states(rec).map((m) => m.phase).filter((ph, i, all) => i === 0 || all[i - 1] !== ph);

// A gamepad the page can poll: window.__setPad(axes, pressedButtons) plugs one in
// (or, with null, out). Chromium's own getGamepads is replaced before the page's
// scripts run.
function stubGamepads() {
  window.__pad = null;
  window.__setPad = (axes, pressed = []) => {
    window.__pad = axes === null ? null : {
      id: 'Rotary test pad (STANDARD GAMEPAD)', index: 0, connected: true, mapping: 'standard', timestamp: performance.now(),
      axes, buttons: Array.from({ length: 17 }, (_, i) => ({ pressed: pressed.includes(i), touched: false, value: pressed.includes(i) ? 1 : 0 })),
    };
  };
  Object.defineProperty(navigator, 'getGamepads', { configurable: true, value: () => [window.__pad, null, null, null] });
}

before(async () => {
  world = await openWorld();
  requirePage(world.daemon);
  op = world.daemon.api('operator');
  trainer = await op.post('/api/v1/trainers', JSON.parse(readFileSync(path.join(repoRoot, 'data/trainers/ta4j.json'), 'utf8')));
  card = await op.post(`/api/v1/trainers/${trainer.id}/cards`, tableA2);
  const context = await world.browser.newContext({ viewport: desktop });
  await context.addInitScript(stubGamepads);
  pilot = await context.newPage();
  watchErrors(pilot, 'pilot');
  pilotSockets = recordSockets(pilot);
  // Set before the page loads (Playwright routes the sockets of pages loaded
  // after it); it routes only while routeStream, and a routed socket gives no
  // 'websocket' event (which recordSockets reads).
  await pilot.routeWebSocket((url) => routeStream && /\/trainer-sessions\/\d+\/stream$/.test(url.pathname), (ws) => {
    routed.server = ws.connectToServer();
  });
  await pilot.goto(`${world.daemon.baseUrl}/#trainer`);
  await signIn(pilot, world.daemon.tokens.engineer, 'engineer');
});

after(async () => {
  await world?.close();
});

afterEach(() => (pilot ? endIfFlying(pilot) : undefined));

/** Start a flight from the form: Table A2 and `item` ('' for a free flight); resolves with POST's session once flying. */
async function startFlight(p, { item = '', seed = 1 } = {}) {
  await showPanel(p, 'trainer', 'trainer-panel');
  await choose(p.locator(tid('trainer-select')), trainer.id, 'trainer-select');
  if (item) {
    await choose(p.locator(tid('trainer-card')), card.id, 'trainer-card');
    await choose(p.locator(tid('trainer-item')), item, 'trainer-item');
  } else {
    await p.locator(tid('trainer-card')).selectOption('');
  }
  await p.locator(tid('trainer-seed')).fill(String(seed));
  const posted = p.waitForResponse((r) => r.request().method() === 'POST' && new URL(r.url()).pathname === '/api/v1/trainer-sessions',
    { timeout: PAGE_MS });
  await p.locator(tid('trainer-start')).click();
  const response = await posted;
  assert.equal(response.status(), 201, `POST /api/v1/trainer-sessions answered ${response.status()}: ${await response.text()}`);
  const session = await response.json();
  await waitFor(`session ${session.id} to be flying`, async () => (await p.locator(tid('trainer-status')).getAttribute('data-state')) === 'flying',
    { timeoutMs: PAGE_MS });
  if (!routeStream) assert.ok(pilotSockets.has(`stream-${session.id}`), 'the page did not open the session\'s stream');
  return session;
}

/** End the flight with the End button; resolves with the session as stored once the page shows its results. */
async function endFlight(p, session) {
  await p.locator(tid('trainer-end')).click();
  await waitFor('trainer-status to say ended', async () => (await p.locator(tid('trainer-status')).getAttribute('data-state')) === 'ended',
    { timeoutMs: PAGE_MS });
  await waitFor('trainer-result-status to name the simulation kept', async () =>
    (await p.locator(tid('trainer-result-status')).getAttribute('data-simulation-id')) !== null, { timeoutMs: 20_000 });
  return op.get(`/api/v1/trainer-sessions/${session.id}`);
}

/** After a failure: a flight still on is ended, so that the next test starts from the form. */
async function endIfFlying(p) {
  const end = p.locator(tid('trainer-end'));
  if (!(await end.isEnabled())) return;
  await end.click();
  await waitFor('the flight left on to end', async () => (await p.locator(tid('trainer-status')).getAttribute('data-state')) === 'ended',
    { timeoutMs: PAGE_MS });
}

const near = (a, b, tol) => Math.abs(a - b) <= tol;
const sameControls = (a, b, tol = 1e-9) => ['stick_longitudinal', 'stick_lateral', 'rudder'].every((k) => near(a[k], b[k], tol));

test('gamepad: its axes and trim buttons move the controls the state frames echo; the arrows in a select keep their use', async () => {
  const session = await startFlight(pilot);
  const rec = pilotSockets.get(`stream-${session.id}`);
  assert.match(await pilot.locator(tid('gamepad-status')).textContent(), /No gamepad/);
  const pad = (axes, pressed) => pilot.evaluate(([a, b]) => window.__setPad(a, b), [axes, pressed ?? []]);
  const echoed = (want, what) => waitFor(`a state frame whose controls are ${what}`, () => {
    const s = lastState(rec);
    return s && s.control_seq !== null && sameControls(s.controls, want) ? s : null;
  }, { timeoutMs: PAGE_MS });

  // Axis 0 lateral, axis 1 longitudinal with up (−) forward, axis 2 rudder.
  await pad([0.5, -0.4, 0.8, 0]);
  await echoed({ stick_lateral: 0.5, stick_longitudinal: -0.4, rudder: 0.8 }, 'the pad\'s axes');
  assert.match(await pilot.locator(tid('gamepad-status')).textContent(), /Rotary test pad/);
  assert.deepEqual(JSON.parse(await pilot.locator(tid('gamepad-axes')).getAttribute('data-axes')), [0.5, -0.4, 0.8, 0]);
  assert.match(await pilot.locator(tid('gamepad-mapping')).textContent(), /axis 1 → longitudinal stick \(up = forward\)/);

  // Button 5 held half a second: trim up 2°/s.
  const trim0 = lastState(rec).controls.trim_deg;
  await pad([0.5, -0.4, 0.8, 0], [5]);
  await sleep(500);
  await pad([0.5, -0.4, 0.8, 0]);
  await sleep(300);
  const trim1 = lastState(rec).controls.trim_deg;
  assert.ok(near(trim1 - trim0, 1, 0.2), `trim went from ${trim0} to ${trim1}: button 5 held 0.5 s at 2°/s is +1°`);

  // The rudder on axis 3, chosen with the arrow key in its select: the select
  // takes the key, the stick does not move.
  const before = (await readCockpit(pilot)).command;
  await pilot.locator(tid('gamepad-rudder-axis')).focus();
  await pilot.keyboard.press('ArrowDown');
  assert.equal(await pilot.locator(tid('gamepad-rudder-axis')).inputValue(), '3');
  await sleep(200);
  assert.deepEqual((await readCockpit(pilot)).command, before, 'the arrow key in the select moved the stick');
  await pad([0.5, -0.4, 0.8, -0.6]);
  await echoed({ stick_lateral: 0.5, stick_longitudinal: -0.4, rudder: -0.6 }, 'the rudder of axis 3');

  // Control frames: seq 1, 2, 3…, each with all four controls; the server refused none.
  const seqs = rec.sent.map((m) => m.seq);
  assert.deepEqual(seqs, seqs.map((_, i) => i + 1), `control frames' seq: ${seqs.join(', ')}`);
  assert.ok(rec.sent.every((m) => ['stick_longitudinal', 'stick_lateral', 'rudder', 'trim_deg'].every((k) => typeof m[k] === 'number')));
  assert.deepEqual(rec.received.filter((m) => m.type === 'error'), []);
  await pad(null);
  await pilot.locator(tid('gamepad-rudder-axis')).selectOption('2');
  await endFlight(pilot, session);
});

test('an error frame of the server is shown and the flight goes on', async () => {
  // The page sends only good control frames: the test sends a bad one on the
  // page's own connection (routed: Playwright forwards everything else both
  // ways), and rotaryd's answer reaches the page as any frame does.
  routeStream = true;
  routed.server = null;
  try {
    const session = await startFlight(pilot);
    await waitFor('the routed connection', () => routed.server !== null, { timeoutMs: PAGE_MS });
    routed.server.send(JSON.stringify({ rudder: 5, seq: 1000 }));
    const error = pilot.locator(tid('trainer-frame-error'));
    await waitFor('trainer-frame-error to show the refusal of rudder 5', async () => (await error.getAttribute('data-field')) === 'rudder',
      { timeoutMs: PAGE_MS });
    assert.match(await error.textContent(), /rudder/);
    const t = (await readCockpit(pilot)).t_s;
    await sleep(300);
    assert.ok((await readCockpit(pilot)).t_s > t, 'the flight stopped after the error frame');
    assert.equal(await pilot.locator(tid('trainer-status')).getAttribute('data-state'), 'flying');
    assert.equal((await readCockpit(pilot)).command.rudder, 0, 'the refused rudder reached the cockpit');
    await endFlight(pilot, session);
  } finally {
    routeStream = false;
  }
});

test('instructor: an admin watches the session, is refused a reset before the departure (409), freezes it (its clock stops), unfreezes it and resets it to the entry', async () => {
  const context = await world.browser.newContext({ viewport: desktop });
  try {
    const inst = await context.newPage();
    watchErrors(inst, 'instructor');
    const instSockets = recordSockets(inst);
    await inst.goto(`${world.daemon.baseUrl}/#instructor`);
    await signIn(inst, world.daemon.tokens.admin, 'admin');
    await showPanel(inst, 'instructor', 'instructor-panel');
    const session = await startFlight(pilot, { item: '1' });
    const flown = pilotSockets.get(`stream-${session.id}`);
    const row = inst.locator(`${tid('instructor-session')}[data-session-id="${session.id}"]`);
    await waitFor('the session in the instructor\'s list (refreshed every 2 s)', () => row.isVisible(), { timeoutMs: PAGE_MS });
    assert.equal(await row.getAttribute('data-state'), 'flying');
    await row.locator(tid('instructor-watch')).click();
    const watched = await waitFor('state frames on the instructor\'s read-only socket', () => {
      const w = instSockets.get(`watch-${session.id}`);
      return w && states(w).length > 0 ? w : null;
    }, { timeoutMs: PAGE_MS });
    await waitFor('watch-phase to show the session\'s phase', async () => (await readCockpit(inst, 'watch')).phase === 'normal',
      { timeoutMs: PAGE_MS });

    // Before the departure there is no entry to reset to.
    refusalsExpected.push({ path: `/api/v1/trainer-sessions/${session.id}/reset`, status: 409 });
    await inst.locator(tid('instructor-reset')).click();
    await waitFor('instructor-error to give the 409', async () => /HTTP 409/.test(await inst.locator(tid('instructor-error')).textContent()),
      { timeoutMs: PAGE_MS });

    const kp = keyPilot(pilot);
    await flyEntry(kp);
    await kp.waitUntil('the entry', (s) => s.phase === 'entry', { timeoutS: 5 });

    // Freeze: frames keep coming, frozen, at one t_s, on both screens.
    await inst.locator(tid('instructor-freeze')).click();
    await waitFor('watch-frozen', async () => (await readCockpit(inst, 'watch')).frozen === true, { timeoutMs: PAGE_MS });
    await waitFor('cockpit-frozen on the pilot\'s screen', async () => (await readCockpit(pilot)).frozen === true, { timeoutMs: PAGE_MS });
    const f0 = lastState(watched);
    const count0 = states(watched).length;
    await sleep(1000);
    const f1 = lastState(watched);
    assert.ok(f0.frozen && f1.frozen, 'frames not frozen');
    assert.equal(f1.t_s, f0.t_s, 't_s advanced while frozen');
    assert.ok(states(watched).length > count0 + 10, 'state frames stopped coming while frozen');
    assert.equal((await readCockpit(pilot)).t_s, f1.t_s, 'the pilot\'s clock is not the frozen one');
    assert.equal(await inst.locator(tid('instructor-freeze')).textContent(), 'Unfreeze');
    await inst.locator(tid('instructor-freeze')).click();
    await waitFor('the clock to go on after unfreezing', () => lastState(watched).t_s > f1.t_s + 0.5 && !lastState(watched).frozen,
      { timeoutMs: PAGE_MS });

    // Reset after a turn: back to the entry's state, the clock going on.
    await kp.waitUntil('a turn', (s) => Math.abs(s.turns) >= 1, { timeoutS: 20 });
    const before = lastState(watched);
    await inst.locator(tid('instructor-reset')).click();
    const after = await waitFor('a frame back at the spin\'s entry', () => {
      const s = lastState(watched);
      return s.t_s > before.t_s && Math.abs(s.turns) < 0.3 ? s : null;
    }, { timeoutMs: PAGE_MS });
    assert.equal(after.phase, 'entry');
    const times = states(watched).map((m) => m.t_s);
    assert.ok(times.every((t, i) => i === 0 || t >= times[i - 1]), 'the session\'s clock went back');
    // The pilot's cockpit takes the entry's controls the server reset to.
    await waitFor('the pilot\'s controls to be the reset ones', async () => {
      const applied = lastState(flown).controls;
      return sameControls((await readCockpit(pilot)).command, applied);
    }, { timeoutMs: PAGE_MS });
    await screenshot(inst, 'trainer-02-instructor');

    const stored = await endFlight(pilot, session);
    const { metrics } = await op.get(`/api/v1/simulations/${stored.simulation_id}`);
    assert.equal(metrics.session.resets, 1);
    assert.ok(metrics.session.frozen_s >= 0.9, `frozen_s ${metrics.session.frozen_s}`);
    await waitFor('the instructor\'s screen to say the session ended', async () =>
      /ended/.test(await inst.locator(tid('instructor-watch-title')).textContent()), { timeoutMs: PAGE_MS });
  } finally {
    await context.close();
  }
});

/**
 * Table A2 items 1-3 on their flight "classic-right" (the card's technique, its
 * steps' notes): the Appendix's entry, 1/3 left lateral, the recovery controls at
 * 6 turns (as the card's script: the developed spin has turns to be measured in),
 * lateral and rudder neutral once the turn stops, and the pull-out.
 */
async function flyTableA2(p) {
  const kp = keyPilot(p);
  // 1/3 left lateral held under a third of travel: the trainer's rules take
  // "against" beyond it, and Eq. 6's roll amplitude grows past item 2's ±20°.
  await flyEntry(kp, { lateral: -0.3 });
  await kp.waitUntil('the developed spin', (s) => s.phase === 'developed', { timeoutS: 40 });
  await kp.waitUntil('4 turns', (s) => Math.abs(s.turns) >= 4, { timeoutS: 30 });
  await screenshot(p, 'trainer-01-cockpit-spin');
  await kp.waitUntil('6 turns', (s) => Math.abs(s.turns) >= 6, { timeoutS: 30 });
  // Full left rudder, full right lateral, stick neutral: the three keys at once.
  const c = (await kp.read()).command;
  await kp.nudgeAll({ rudder: -1.05 - c.rudder, stick_lateral: 1.03 - c.stick_lateral, stick_longitudinal: -c.stick_longitudinal });
  await kp.setControls({ stick_longitudinal: 0 }, 0.02);
  const stopped = (s) => s.phase === 'normal' || (s.phase === 'recovery' && Math.abs(s.turn_needle) < 5 / 6);
  await kp.waitUntil('the turn to stop (under 5°/s)', stopped, { timeoutS: 30, ms: 50 });
  // Lateral (and rudder) to neutral at once: Space. The stick is neutral already,
  // the trim stays.
  const trim = (await kp.read()).command.trim_deg;
  await kp.center();
  const centred = await kp.waitUntil('Space to centre stick and rudder', (s) => s.command.rudder === 0, { timeoutS: 2, ms: 20 });
  assert.deepEqual(centred.command, { stick_longitudinal: 0, stick_lateral: 0, rudder: 0, trim_deg: trim },
    'Space did not centre stick and rudder, keeping the trim');
  await kp.waitUntil('normal flight', (s) => s.phase === 'normal', { timeoutS: 20, ms: 50 });
  const top = await kp.pullOut(2.0, { timeoutS: 40 });
  await kp.holdLevel((s) => s.t_s >= top.t_s + 1.5, { timeoutS: 10 });
}

test('keyboard: Table A2 items 1-3 flown with the keys go normal → entry → developed → recovery → normal and pass the card', async () => {
  const session = await startFlight(pilot, { item: '3', seed: 1 });
  const rec = pilotSockets.get(`stream-${session.id}`);
  // The brief before and during the flight: the flight's technique, the item's checks.
  assert.deepEqual(session.card.technique, tableA2.flights['classic-right'].steps.map((s) => s.note));
  assert.deepEqual(await pilot.locator(tid('brief-note')).allTextContents(), session.card.technique,
    'the brief does not show the flight\'s technique');
  assert.deepEqual(await pilot.locator(tid('brief-check')).evaluateAll((rows) => rows.map((r) => [r.dataset.quantity, r.dataset.max])),
    [['turns_to_recover', '1.5']]);
  const t0 = Date.now();
  try {
    await flyTableA2(pilot);
  } finally {
    console.log(`# flown in ${((Date.now() - t0) / 1000).toFixed(1)} s; phases ${phasesOf(rec).join(' → ')}`);
  }
  const stored = await endFlight(pilot, session);
  const verdictItems = stored.verdict.items.map((it) => ({ ...it, item: String(it.item ?? it.id) }));
  console.log(`# verdict: ${verdictItems.map((it) => `${it.item} ${it.passed ? 'pass' : 'FAIL'} (${it.checks.map((c) =>
    `${c.quantity} ${typeof c.measured === 'number' ? c.measured.toFixed(3) : c.measured}`).join(', ')})`).join('; ')}`);

  assert.deepEqual(phasesOf(rec), ['normal', 'entry', 'developed', 'recovery', 'normal'], 'the phases the server reported');
  assert.deepEqual(JSON.parse(await pilot.locator(tid('trainer-phases')).getAttribute('data-phases')), phasesOf(rec),
    'trainer-phases is not what the server reported');
  // Items 1-3 as the card checks them on their flight: 1, 1 (after the roll), 2,
  // 3, 3 (attitude), 3 (dive) — every item of "classic-right".
  const flown = tableA2.items.filter((it) => it.flight === 'classic-right').map((it) => it.id);
  assert.deepEqual(verdictItems.map((it) => it.item), flown, 'the verdict is not over the items of the flight');
  for (const it of verdictItems) assert.equal(it.passed, true, `item ${it.item} failed: ${JSON.stringify(it.checks)}`);
  assert.equal(stored.verdict.passed, true);

  // The page: the verdict's checks, the metrics and the history of the simulation kept.
  const verdictBox = pilot.locator(tid('trainer-verdict'));
  await waitFor('trainer-verdict to carry the verdict', async () => (await verdictBox.getAttribute('data-passed')) === 'true',
    { timeoutMs: PAGE_MS });
  const rows = await verdictBox.locator(tid('verdict-check')).evaluateAll((trs) => trs.map((r) => [r.dataset.item, r.dataset.quantity, r.dataset.passed]));
  assert.deepEqual(rows, verdictItems.flatMap((it) => it.checks.map((c) => [it.item, c.quantity, String(c.passed)])));
  const sim = await op.get(`/api/v1/simulations/${stored.simulation_id}`);
  assert.equal(sim.metrics.session.id, session.id);
  assert.equal(await pilot.locator(tid('trainer-result-status')).getAttribute('data-simulation-id'), String(stored.simulation_id));
  await waitFor('trainer-metrics to show a row per phase', async () =>
    (await pilot.locator(`${tid('trainer-metrics')} ${tid('sim-phase')}`).count()) === sim.metrics.phases.length, { timeoutMs: PAGE_MS });
  const shown = await pilot.locator(`${tid('trainer-metrics')} ${tid('sim-phase')}`).evaluateAll((trs) => trs.map((r) => r.dataset.phase));
  assert.deepEqual(shown, sim.metrics.phases.map((ph) => ph.name));
  for (const fig of ['trainer-fig-alpha', 'trainer-fig-altitude', 'trainer-fig-instruments']) {
    await waitFor(`${fig} to draw the ${sim.rows} rows`, async () => {
      const [series, points] = await pilot.locator(tid(fig)).evaluate((el) => [JSON.parse(el.dataset.series), Number(el.dataset.points)]);
      return series.length > 1 && points === sim.rows * (series.length - 1);
    }, { timeoutMs: PAGE_MS });
  }
  await pilot.locator(tid('trainer-results')).scrollIntoViewIfNeeded();
  await screenshot(pilot, 'trainer-03-results');
});

test('the pages raised no uncaught errors', () => {
  assert.deepEqual(pageErrors, []);
});
