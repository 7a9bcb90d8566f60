// GET /api/v1/events as a stream of typed events. EventSource cannot send the
// Authorization header, so the stream is read with fetch and parsed here.
// rotaryd sends "id:", "event:" (run, point, reduced, prediction, simulation, and
// "dropped" before it closes on a client that fell behind) and one-line JSON
// "data:", and a ": keep-alive" comment every 15 s.

// The text/event-stream format (WHATWG HTML, "Server-sent events"): lines end in
// CRLF, LF or CR; a blank line ends an event; ":" starts a comment; "field: value"
// (one space after the colon dropped); data lines are joined by "\n"; an event
// without data is not dispatched; "retry:" is not used (rotaryd sends none, and
// the backoff below decides). Text comes in arbitrary pieces, so a line, and
// a CR LF pair, may be split between two pushes.
export class SseParser {
  constructor(onEvent) {
    this.onEvent = onEvent;
    this.lastEventId = '';
    this.pending = '';
    this.afterCr = false;
    this.resetEvent();
  }

  resetEvent() {
    this.type = '';
    this.data = [];
    this.id = null;
    this.startedAt = null;
  }

  // `at` (optional): when this piece reached the page. An event is dispatched with
  // the `at` of the piece its first field came in, so a large event (a prediction
  // with its curves) split over several pieces is timed from its start.
  push(text, at) {
    this.at = at;
    let start = 0;
    if (this.afterCr && text.startsWith('\n')) start = 1;
    this.afterCr = false;
    // The line ends are found by the regular expression engine, not a loop over
    // characters in script: a prediction with its curves is ~50 kB on one line.
    const lineEnd = /\r\n?|\n/g;
    lineEnd.lastIndex = start;
    for (let m = lineEnd.exec(text); m; m = lineEnd.exec(text)) {
      this.line(this.pending + text.slice(start, m.index));
      this.pending = '';
      // A CR last in the piece may be the first half of a CR LF split between two.
      if (m[0] === '\r' && lineEnd.lastIndex === text.length) this.afterCr = true;
      start = lineEnd.lastIndex;
    }
    this.pending += text.slice(start);
  }

  line(line) {
    if (line === '') {
      this.dispatch();
      return;
    }
    if (line.startsWith(':')) return; // a comment, like the keep-alive
    this.startedAt ??= this.at ?? null;
    const colon = line.indexOf(':');
    const field = colon < 0 ? line : line.slice(0, colon);
    const value = colon < 0 ? '' : line.slice(line[colon + 1] === ' ' ? colon + 2 : colon + 1);
    if (field === 'event') this.type = value;
    else if (field === 'data') this.data.push(value);
    else if (field === 'id' && !value.includes('\0')) this.id = value;
  }

  dispatch() {
    if (this.id !== null) this.lastEventId = this.id;
    if (this.data.length > 0) {
      this.onEvent({ type: this.type || 'message', data: this.data.join('\n'), id: this.lastEventId, at: this.startedAt });
    }
    this.resetEvent();
  }
}

// Delay before reconnection attempt n (0-based): doubling from min up to max.
export function backoffMs(attempt, minMs = 500, maxMs = 15000) {
  return Math.min(maxMs, minMs * 2 ** Math.min(attempt, 30));
}

function parsed(data) {
  try {
    return JSON.parse(data);
  } catch {
    return data;
  }
}

// The listeners of each type; emit calls them all, one that throws does not keep
// the others from their event.
function createListeners(handlers) {
  const listeners = new Map();
  const on = (type, fn) => {
    if (!listeners.has(type)) listeners.set(type, new Set());
    listeners.get(type).add(fn);
    return () => listeners.get(type).delete(fn);
  };
  for (const [type, fn] of Object.entries(handlers)) on(type, fn);

  const emit = (type, data, arrivedAt, meta) => {
    for (const fn of listeners.get(type) ?? []) {
      try {
        fn(data, arrivedAt, meta);
      } catch (e) {
        console.error(`a handler of "${type}" events failed:`, e);
      }
    }
  };
  return { on, emit };
}

// The connection's state, `conn` below: openEvents' options, api, emit, and
// closed, controller, retryTimer, watchdog, attempt, lastEventId.

function feedWatchdog(conn) {
  clearTimeout(conn.watchdog);
  conn.watchdog = setTimeout(() => conn.controller.abort(new Error(`no data for ${conn.idleMs / 1000} s`)), conn.idleMs);
}

// Reads an open stream until it ends, each piece timed as it reaches the page.
async function readEvents(conn, body) {
  const parser = new SseParser((e) => {
    conn.lastEventId = e.id || conn.lastEventId;
    conn.emit(e.type, parsed(e.data), e.at, { type: e.type, id: e.id });
  });
  const reader = body.pipeThrough(new TextDecoderStream()).getReader();
  for (;;) {
    const { value, done } = await reader.read();
    if (done) break;
    feedWatchdog(conn);
    parser.push(value, performance.now());
  }
}

function retryLater(conn, why) {
  const delay = backoffMs(conn.attempt++, conn.minDelayMs, conn.maxDelayMs);
  conn.onStatus('retrying', `${why}; connecting again in ${Math.round(delay / 100) / 10} s`);
  conn.retryTimer = setTimeout(() => connect(conn), delay);
}

async function connect(conn) {
  conn.controller = new AbortController();
  const headers = conn.api.headers({ Accept: 'text/event-stream' });
  if (conn.lastEventId) headers['Last-Event-ID'] = conn.lastEventId;
  let why = 'the stream ended';
  conn.onStatus('connecting');
  try {
    feedWatchdog(conn);
    const response = await conn.fetchImpl(conn.path, { headers, signal: conn.controller.signal, cache: 'no-store' });
    if (response.status === 401 || response.status === 403) {
      clearTimeout(conn.watchdog);
      conn.closed = true;
      conn.onStatus('failed', `${conn.path} answered ${response.status}: the token is not accepted`);
      return;
    }
    if (!response.ok || !response.body) throw new Error(`${conn.path} answered ${response.status}`);
    conn.attempt = 0;
    conn.onStatus('open');
    conn.emit('open', null, performance.now(), { type: 'open', id: conn.lastEventId });
    await readEvents(conn, response.body);
  } catch (e) {
    const { signal } = conn.controller;
    // An abort of ours (the watchdog, close) says why better than the error it raises.
    why = signal.aborted && signal.reason ? String(signal.reason.message) : e.message;
  } finally {
    clearTimeout(conn.watchdog);
  }
  if (conn.closed) return;
  retryLater(conn, why);
}

// openEvents(api, handlers): handlers is {type: fn}; more can be added with
// on(type, fn), which returns a function that removes it. A handler is called as
// fn(data, arrivedAt, {type, id}) with data parsed from JSON and arrivedAt the
// performance.now() at which the piece of stream carrying the event's start
// reached the page (the redraw benchmark measures from there).
// Besides the server's types: "open" is called at every (re)connection (what
// happened while away may be missed: reload lists), and onStatus(state, detail)
// reports 'connecting' | 'open' | 'retrying' | 'failed' | 'closed'.
// A 401/403 is not retried: the token is wrong and will stay wrong.
export function openEvents(api, handlers = {}, options = {}) {
  const {
    onStatus = () => {},
    fetchImpl = (...args) => fetch(...args),
    minDelayMs = 500,
    maxDelayMs = 15000,
    // Three missed keep-alives: the connection is gone even if no error said so.
    idleMs = 45000,
    path = '/api/v1/events',
  } = options;
  const { on, emit } = createListeners(handlers);
  const conn = {
    api, emit, onStatus, fetchImpl, minDelayMs, maxDelayMs, idleMs, path,
    closed: false,
    controller: null,
    retryTimer: null,
    watchdog: null,
    attempt: 0,
    lastEventId: '',
  };

  connect(conn);
  return {
    on,
    close() {
      conn.closed = true;
      clearTimeout(conn.retryTimer);
      clearTimeout(conn.watchdog);
      conn.controller?.abort(new Error('closed'));
      onStatus('closed');
    },
  };
}
