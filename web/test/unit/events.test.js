// The SSE parser and the event stream's dispatch, reconnection and close, on a
// fetch that serves text/event-stream from memory.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { SseParser, backoffMs, openEvents } from '../../src/events.js';

// The events without their arrival time (`at`, tested on its own below).
function parseAll(pieces) {
  const events = [];
  const p = new SseParser(({ at, ...e }) => events.push(e));
  for (const piece of pieces) p.push(piece);
  return { events, parser: p };
}

test('an event as rotaryd writes it: id, event, one data line, blank line', () => {
  const { events } = parseAll(['id: 7\nevent: point\ndata: {"run_id":3,"points_done":2}\n\n']);
  assert.deepEqual(events, [{ type: 'point', data: '{"run_id":3,"points_done":2}', id: '7' }]);
});

test('data lines join with newlines; no space after the colon is kept as is', () => {
  const { events } = parseAll(['data: first\ndata:second\ndata:  third\n\n']);
  assert.equal(events[0].data, 'first\nsecond\n third');
  assert.equal(events[0].type, 'message');
});

test('comments (the keep-alive) dispatch nothing and do not end an event', () => {
  const { events } = parseAll([': keep-alive\n\n:x\n\nevent: run\n: between\ndata: a\n\n']);
  assert.deepEqual(events, [{ type: 'run', data: 'a', id: '' }]);
});

test('CRLF, CR and LF all end lines, mixed in one stream', () => {
  const { events } = parseAll(['event: run\r\ndata: a\r\n\r\nevent: run\rdata: b\r\revent: run\ndata: c\n\n']);
  assert.deepEqual(events.map((e) => e.data), ['a', 'b', 'c']);
});

test('pieces split anywhere, CR LF pairs included, give the same events', () => {
  const text = 'id: 1\r\nevent: run\r\ndata: {"id":1}\r\n\r\n: keep-alive\r\n\r\nid: 2\r\nevent: point\r\ndata: x\r\n\r\n';
  const whole = parseAll([text]).events;
  assert.equal(whole.length, 2);
  for (let cut = 1; cut < text.length; cut++) {
    assert.deepEqual(parseAll([text.slice(0, cut), text.slice(cut)]).events, whole, `cut at ${cut}`);
  }
  assert.deepEqual(parseAll([...text]).events, whole, 'one character at a time');
});

test('an event without data is not dispatched, but its id still counts', () => {
  const { events, parser } = parseAll(['event: run\nid: 9\n\nevent: run\ndata: y\n\n']);
  assert.deepEqual(events, [{ type: 'run', data: 'y', id: '9' }]);
  assert.equal(parser.lastEventId, '9');
});

test('the type does not carry over to the next event, the last id does', () => {
  const { events } = parseAll(['id: 4\nevent: prediction\ndata: a\n\ndata: b\n\n']);
  assert.deepEqual(events, [
    { type: 'prediction', data: 'a', id: '4' },
    { type: 'message', data: 'b', id: '4' },
  ]);
});

test('a line without a colon is a field with an empty value; unknown fields are ignored', () => {
  const { events } = parseAll(['data\nfoo: bar\nretry: 2500\n\n']);
  assert.deepEqual(events, [{ type: 'message', data: '', id: '' }]);
});

test('an event split over pieces is timed from the piece its first field came in', () => {
  const times = [];
  const p = new SseParser((e) => times.push([e.data, e.at]));
  p.push(': keep-alive\n\nid: 1\nevent: prediction\nda', 10);
  p.push('ta: {"curves":', 20);
  p.push('{}}\n\nid: 2\nevent: point\ndata: x\n', 30);
  p.push('\n', 40);
  p.push('data: y\n\n');
  assert.deepEqual(times, [
    ['{"curves":{}}', 10],
    ['x', 30],
    ['y', null],
  ]);
});

test('an event not yet ended by a blank line waits for it', () => {
  const { events } = parseAll(['event: run\ndata: z\n']);
  assert.deepEqual(events, []);
});

test('backoff doubles from the minimum and stops at the maximum', () => {
  assert.deepEqual([0, 1, 2, 3, 4, 5, 6].map((n) => backoffMs(n, 500, 15000)), [500, 1000, 2000, 4000, 8000, 15000, 15000]);
  assert.equal(backoffMs(1e6, 500, 15000), 15000);
});

// A fetch answering from a list of scripted responses, recording each request.
function scriptedFetch(script) {
  const calls = [];
  const fetchImpl = async (path, init) => {
    calls.push({ path, headers: init.headers });
    const next = script.shift();
    if (!next) {
      // The last connection stays open until it is aborted, as fetch does.
      return new Promise((_, reject) => init.signal.addEventListener('abort', () => reject(init.signal.reason)));
    }
    if (next.status !== 200) return new Response('', { status: next.status });
    const body = new ReadableStream({
      start(controller) {
        const enc = new TextEncoder();
        for (const piece of next.pieces) controller.enqueue(enc.encode(piece));
        controller.close();
      },
    });
    return new Response(body, { status: 200, headers: { 'content-type': 'text/event-stream' } });
  };
  return { calls, fetchImpl };
}

const api = { headers: (extra) => ({ Authorization: 'Bearer t', ...extra }) };
const until = async (cond) => {
  for (let i = 0; i < 200 && !cond(); i++) await new Promise((r) => setTimeout(r, 5));
  assert.ok(cond(), 'condition not reached');
};

test('openEvents dispatches parsed JSON by type with the arrival time, and reconnects from the last id', async () => {
  const { calls, fetchImpl } = scriptedFetch([
    { status: 200, pieces: ['id: 1\nevent: run\ndata: {"id":5,"state":"running"}\n\n', 'id: 2\nevent: po', 'int\ndata: {"run_id":5}\n\n'] },
    { status: 200, pieces: ['id: 3\nevent: run\ndata: {"id":5,"state":"completed"}\n\n'] },
  ]);
  const seen = [];
  const opens = [];
  const statuses = [];
  const before = performance.now();
  const events = openEvents(
    api,
    { run: (data, at, meta) => seen.push(['run', data, at, meta.id]) },
    { fetchImpl, minDelayMs: 1, onStatus: (s) => statuses.push(s) },
  );
  events.on('point', (data, at, meta) => seen.push(['point', data, at, meta.id]));
  events.on('open', () => opens.push(true));
  await until(() => seen.length === 3);
  events.close();
  assert.deepEqual(seen.map(([type, data, , id]) => [type, data, id]), [
    ['run', { id: 5, state: 'running' }, '1'],
    ['point', { run_id: 5 }, '2'],
    ['run', { id: 5, state: 'completed' }, '3'],
  ]);
  for (const [, , at] of seen) assert.ok(at >= before && at <= performance.now());
  assert.equal(opens.length, 2);
  assert.equal(calls[0].path, '/api/v1/events');
  assert.equal(calls[0].headers.Authorization, 'Bearer t');
  assert.equal(calls[0].headers['Last-Event-ID'], undefined);
  assert.equal(calls[1].headers['Last-Event-ID'], '2');
  assert.deepEqual(statuses.slice(0, 4), ['connecting', 'open', 'retrying', 'connecting']);
  assert.equal(statuses[statuses.length - 1], 'closed');
});

test('a handler that throws does not stop the others or the stream', async () => {
  const { fetchImpl } = scriptedFetch([{ status: 200, pieces: ['event: run\ndata: 1\n\nevent: run\ndata: 2\n\n'] }]);
  const got = [];
  const errors = console.error;
  console.error = () => {};
  try {
    const events = openEvents(api, {}, { fetchImpl, minDelayMs: 1 });
    events.on('run', () => {
      throw new Error('boom');
    });
    events.on('run', (d) => got.push(d));
    await until(() => got.length === 2);
    events.close();
  } finally {
    console.error = errors;
  }
  assert.deepEqual(got, [1, 2]);
});

test('on() returns a function that removes the handler', async () => {
  const { fetchImpl } = scriptedFetch([{ status: 200, pieces: ['event: run\ndata: 1\n\n'] }]);
  const got = [];
  const events = openEvents(api, {}, { fetchImpl, minDelayMs: 1 });
  const off = events.on('run', (d) => got.push(['removed', d]));
  events.on('run', (d) => got.push(['kept', d]));
  off();
  await until(() => got.length === 1);
  events.close();
  assert.deepEqual(got, [['kept', 1]]);
});

test('a refused token (401) is not retried', async () => {
  const { calls, fetchImpl } = scriptedFetch([{ status: 401 }]);
  const statuses = [];
  openEvents(api, {}, { fetchImpl, minDelayMs: 1, onStatus: (s, detail) => statuses.push([s, detail]) });
  await until(() => statuses.some(([s]) => s === 'failed'));
  await new Promise((r) => setTimeout(r, 30));
  assert.equal(calls.length, 1);
  assert.match(statuses[statuses.length - 1][1], /401/);
});

test('a server error is retried; close() stops the retries', async () => {
  const { calls, fetchImpl } = scriptedFetch([{ status: 503 }, { status: 503 }]);
  const statuses = [];
  const events = openEvents(api, {}, { fetchImpl, minDelayMs: 1, onStatus: (s, d) => statuses.push([s, d]) });
  await until(() => calls.length === 3);
  events.close();
  const n = calls.length;
  await new Promise((r) => setTimeout(r, 30));
  assert.equal(calls.length, n);
  assert.ok(statuses.some(([s, d]) => s === 'retrying' && /503/.test(d)));
});

test('a stream silent for longer than the idle limit is dropped and opened again', async () => {
  const calls = [];
  const fetchImpl = (path, init) => {
    calls.push(init);
    // Headers come, then nothing: a connection that died without telling.
    const body = new ReadableStream({
      start(controller) {
        init.signal.addEventListener('abort', () => controller.error(init.signal.reason));
      },
    });
    return Promise.resolve(new Response(body, { status: 200 }));
  };
  const statuses = [];
  const events = openEvents(api, {}, { fetchImpl, minDelayMs: 1, idleMs: 20, onStatus: (s, d) => statuses.push([s, d]) });
  await until(() => calls.length >= 2);
  events.close();
  assert.ok(statuses.some(([s, d]) => s === 'retrying' && /no data for/.test(d)));
});
