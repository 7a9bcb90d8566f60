// A trainer session's WebSocket (docs/TRAINER_SESSIONS.md): the pilot's, which
// sends control frames, or an instructor's read-only one. Browsers cannot set
// Authorization on a WebSocket, so the one-time ticket the API gave rides in the
// stream path's query. State frames are conflated here: the page draws on the
// next animation frame from the newest one only, however many came meanwhile.

// `stream` (a path with its ticket) as a ws:// or wss:// URL of the page's host:
// wss wherever the page itself came over TLS.
export function streamUrl(location, stream) {
  if (/^wss?:\/\//.test(stream)) return stream;
  const scheme = location.protocol === 'https:' ? 'wss:' : 'ws:';
  return `${scheme}//${location.host}${stream.startsWith('/') ? '' : '/'}${stream}`;
}

// The newest of a run of values: put() overwrites, take() hands it over once
// (null when nothing came since the last take).
export function latest() {
  let value = null;
  let fresh = false;
  return {
    put(v) {
      value = v;
      fresh = true;
    },
    take() {
      if (!fresh) return null;
      fresh = false;
      return value;
    },
    peek: () => value,
  };
}

// A message of the server, parsed; null for one that is not a JSON object.
export function parseMessage(text) {
  try {
    const m = JSON.parse(text);
    return m && typeof m === 'object' && !Array.isArray(m) ? m : null;
  } catch {
    return null;
  }
}

// handlers: onOpen(), onEnd({reason, simulation_id}), onError({field, detail})
// (an error frame: shown, not fatal), onClose({code, reason, ended}). State
// frames go to `frames` (latest()), for the animation frame to take.
export function openSessionSocket(url, handlers = {}) {
  const frames = latest();
  const socket = new WebSocket(url);
  let ended = false;
  socket.addEventListener('open', () => handlers.onOpen?.());
  socket.addEventListener('message', (e) => {
    const m = parseMessage(e.data);
    if (!m) return handlers.onError?.({ field: null, detail: `the server sent what is not a JSON object: ${String(e.data).slice(0, 80)}` });
    if (m.type === 'state') frames.put(m);
    else if (m.type === 'end') {
      ended = true;
      handlers.onEnd?.(m);
    } else if (m.type === 'error') handlers.onError?.(m);
  });
  socket.addEventListener('close', (e) => handlers.onClose?.({ code: e.code, reason: e.reason, ended }));
  return {
    frames,
    // A control frame, when the socket is open; false when it could not go.
    send(message) {
      if (socket.readyState !== WebSocket.OPEN) return false;
      socket.send(JSON.stringify(message));
      return true;
    },
    close: () => socket.close(1000),
    get open() {
      return socket.readyState === WebSocket.OPEN;
    },
  };
}
