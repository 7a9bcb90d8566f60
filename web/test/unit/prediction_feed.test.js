// The prediction feed's ordering: pushed predictions, fetches that race them, a
// change of mass case with a fetch in flight, inline hold, compact events and the
// retry when a fetch answers fewer points than an event announced. The API is a
// fake whose answers the test releases one by one.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { createPredictionFeed } from '../../src/dataset/prediction_feed.js';

const settle = () => new Promise((resolve) => setTimeout(resolve, 0));

function harness() {
  const loads = []; // {datasetId, massCaseId, resolve, reject}
  const shown = []; // {p, source, first}
  const modes = [];
  const records = [];
  const errors = [];
  const timers = [];
  const feed = createPredictionFeed({
    load: (datasetId, massCaseId) =>
      new Promise((resolve, reject) => loads.push({ datasetId, massCaseId, resolve, reject })),
    show: async (p, source, first) => shown.push({ p, source, first }),
    showModes: (list, source) => modes.push({ list, source }),
    onError: (e) => errors.push(e),
    record: (kind, since) => records.push({ kind, since }),
    setTimer: (fn, ms) => timers.push({ fn, ms }),
  });
  return { feed, loads, shown, modes, records, errors, timers };
}

const prediction = (datasetId, massCaseId, pointsUsed, extra = {}) => ({
  dataset_id: datasetId, mass_case_id: massCaseId, points_used: pointsUsed, modes: [{ alpha_deg: pointsUsed }], ...extra,
});
const pushed = (d, m, n) => prediction(d, m, n, { curves: { right: {}, left: {} }, source: 'live' });

test('a pushed prediction is drawn at once, without a fetch, timed from its arrival', async () => {
  const h = harness();
  h.feed.follow(3, 1);
  h.loads[0].resolve(prediction(3, 1, 10, { source: 'live' }));
  await settle();
  assert.equal(h.shown.length, 1);
  assert.equal(h.shown[0].first, true);
  assert.equal(h.feed.event(pushed(3, 1, 11), 100), true);
  await settle();
  assert.equal(h.loads.length, 1, 'no fetch for a prediction that came with its curves');
  assert.equal(h.shown.at(-1).p.points_used, 11);
  assert.equal(h.shown.at(-1).first, false);
  assert.match(h.shown.at(-1).source, /^live prediction, mass case 1/);
  assert.deepEqual(h.records, [{ kind: 'prediction', since: 100 }]);
  assert.equal(h.feed.shown().points_used, 11);
});

test('events of another dataset or mass case are not the followed one\'s', async () => {
  const h = harness();
  h.feed.follow(3, 1);
  assert.equal(h.feed.event(pushed(4, 1, 5), 1), false);
  assert.equal(h.feed.event(pushed(3, 2, 5), 1), false);
  await settle();
  assert.equal(h.shown.length, 0);
});

test('a fetch answered after a pushed prediction was drawn is dropped: the pushed one stays', async () => {
  const h = harness();
  h.feed.follow(3, 1);
  h.feed.event(pushed(3, 1, 20), 5);
  await settle();
  assert.equal(h.feed.shown().points_used, 20);
  // The follow's fetch comes back late with what was live when it was asked.
  h.loads[0].resolve(prediction(3, 1, 19, { source: 'live' }));
  await settle();
  assert.equal(h.feed.shown().points_used, 20, 'the older fetched answer replaced the pushed one');
  assert.equal(h.shown.length, 1);
});

test('a change of mass case with a fetch in flight never shows the old mass case\'s answer', async () => {
  const h = harness();
  h.feed.follow(3, 1);
  h.feed.follow(3, 2);
  assert.equal(h.loads.length, 1, 'one fetch at a time');
  h.loads[0].resolve(prediction(3, 1, 10)); // mass case 1's, asked before the change
  await settle();
  assert.equal(h.shown.length, 0, 'mass case 1 drawn after mass case 2 was chosen');
  // The coalesced fetch runs again for the current target.
  assert.equal(h.loads.length, 2);
  assert.deepEqual([h.loads[1].datasetId, h.loads[1].massCaseId], [3, 2]);
  h.loads[1].resolve(prediction(3, 2, 10));
  await settle();
  assert.equal(h.shown.length, 1);
  assert.equal(h.shown[0].p.mass_case_id, 2);
  assert.equal(h.shown[0].first, true, 'a new target draws its first again');
});

test('a compact event shows its modes at once, fetches the curves, and times the redraw from its arrival', async () => {
  const h = harness();
  h.feed.follow(3, 1);
  h.loads[0].resolve(prediction(3, 1, 10, { source: 'live' }));
  await settle();
  h.feed.event(prediction(3, 1, 11, { source: 'live' }), 40);
  h.feed.event(prediction(3, 1, 12, { source: 'live' }), 50);
  assert.deepEqual(h.modes.map((m) => m.list[0].alpha_deg), [11, 12]);
  await settle();
  assert.equal(h.loads.length, 2, 'two events, one fetch');
  h.loads[1].resolve(prediction(3, 1, 12, { source: 'live' }));
  await settle();
  assert.equal(h.feed.shown().points_used, 12);
  assert.deepEqual(h.records, [{ kind: 'prediction', since: 40 }], 'timed from the first event it covers');
});

test('an answer behind the points an event announced is fetched again shortly, the events still waiting', async () => {
  const h = harness();
  h.feed.follow(3, 1);
  h.loads[0].resolve(prediction(3, 1, 10));
  await settle();
  h.feed.event(prediction(3, 1, 11), 70);
  await settle();
  h.loads[1].resolve(prediction(3, 1, 10)); // stored, one point behind
  await settle();
  assert.equal(h.records.length, 0, 'recorded as redrawn before the announced points were shown');
  assert.equal(h.timers.length, 1);
  h.timers[0].fn();
  await settle();
  h.loads[2].resolve(prediction(3, 1, 11));
  await settle();
  assert.deepEqual(h.records, [{ kind: 'prediction', since: 70 }]);
});

test('while held for an inline prediction nothing is drawn; release fetches the latest', async () => {
  const h = harness();
  h.feed.follow(3, 1);
  h.feed.hold();
  h.loads[0].resolve(prediction(3, 1, 10));
  await settle();
  assert.equal(h.feed.event(pushed(3, 1, 11), 1), false);
  await settle();
  assert.equal(h.shown.length, 0);
  h.feed.release();
  await settle();
  assert.equal(h.loads.length, 2);
  h.loads[1].resolve(prediction(3, 1, 11));
  await settle();
  assert.equal(h.shown.length, 1);
  assert.equal(h.feed.shown().points_used, 11);
});

test('a failed fetch is reported and shows no prediction; 404 says there is none yet', async () => {
  const h = harness();
  h.feed.follow(3, 1);
  h.loads[0].reject(Object.assign(new Error('not found'), { status: 404 }));
  await settle();
  assert.equal(h.errors.length, 1);
  assert.equal(h.shown[0].p, null);
  assert.equal(h.shown[0].source, 'dataset 3 has no prediction yet');
});

test('following no mass case draws nothing and takes no events', async () => {
  const h = harness();
  h.feed.follow(3, null);
  await settle();
  assert.equal(h.loads.length, 0);
  assert.equal(h.feed.event(pushed(3, 1, 1), 1), false);
  assert.equal(h.feed.shown(), null);
});
