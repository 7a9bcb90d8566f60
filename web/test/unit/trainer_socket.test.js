// The session socket's pure parts: the stream URL of the page's host (ws or wss),
// the conflation of state frames to the newest, and the parsing of messages.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { latest, parseMessage, streamUrl } from '../../src/trainer/session_socket.js';

test('the stream path becomes a ws:// URL of the page\'s host, wss:// under https', () => {
  const path = '/api/v1/trainer-sessions/3/stream?ticket=abc';
  assert.equal(streamUrl({ protocol: 'http:', host: '127.0.0.1:8080' }, path), `ws://127.0.0.1:8080${path}`);
  assert.equal(streamUrl({ protocol: 'https:', host: 'tunnel.example' }, path), `wss://tunnel.example${path}`);
  assert.equal(streamUrl({ protocol: 'http:', host: 'h' }, 'wss://other/x'), 'wss://other/x');
});

test('of frames put between two takes, only the newest is taken, and only once', () => {
  const l = latest();
  assert.equal(l.take(), null);
  for (const frame of [1, 2, 3]) l.put({ frame });
  assert.deepEqual(l.take(), { frame: 3 });
  assert.equal(l.take(), null, 'the same frame is not drawn twice');
  assert.deepEqual(l.peek(), { frame: 3 });
  l.put({ frame: 4 });
  assert.deepEqual(l.take(), { frame: 4 });
});

test('a message that is not a JSON object is null', () => {
  assert.deepEqual(parseMessage('{"type":"state","t_s":1}'), { type: 'state', t_s: 1 });
  for (const bad of ['nope', '[1]', '3', 'null']) assert.equal(parseMessage(bad), null);
});
