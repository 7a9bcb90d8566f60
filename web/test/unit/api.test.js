// What the page sends to rotaryd and how it reads the answers: the API client on
// a recording fetch.
import assert from 'node:assert/strict';
import { afterEach, test } from 'node:test';
import { ApiError, createApi } from '../../src/api.js';

const realFetch = globalThis.fetch;
afterEach(() => {
  globalThis.fetch = realFetch;
});

function answer(status, body, type = 'application/json') {
  const calls = [];
  globalThis.fetch = async (path, init) => {
    calls.push({ path, init });
    if (status === 204) return new Response(null, { status });
    return new Response(typeof body === 'string' ? body : JSON.stringify(body), {
      status,
      headers: { 'content-type': type },
    });
  };
  return calls;
}

test('every call carries the bearer token; a JSON body goes as application/json', async () => {
  const calls = answer(202, { id: 4, state: 'queued' });
  const api = createApi('rty_abc');
  assert.deepEqual(await api.post('/api/v1/runs', { configuration_id: 2 }), { id: 4, state: 'queued' });
  const { path, init } = calls[0];
  assert.equal(path, '/api/v1/runs');
  assert.equal(init.method, 'POST');
  assert.equal(init.headers.Authorization, 'Bearer rty_abc');
  assert.equal(init.headers['Content-Type'], 'application/json');
  assert.equal(init.body, '{"configuration_id":2}');
});

test('get, put and del use their methods; a 204 answers null', async () => {
  const calls = answer(204);
  const api = createApi('t');
  assert.equal(await api.del('/api/v1/mass-cases/3'), null);
  await api.put('/api/v1/mass-cases/3', { name: 'x' });
  await api.get('/api/v1/runs');
  assert.deepEqual(calls.map((c) => c.init.method), ['DELETE', 'PUT', 'GET']);
  assert.equal(calls[0].init.body, undefined);
});

test('getText, getBlob and postText carry text as it is', async () => {
  const calls = answer(200, '{"passed":true}');
  const api = createApi('t');
  assert.equal(await api.getText('/api/v1/datasets/1/points?format=csv'), '{"passed":true}');
  assert.equal(await (await api.getBlob('/api/v1/aircraft/1/buildup?format=csv')).text(), '{"passed":true}');
  assert.deepEqual(await api.postText('/api/v1/simulations/1/card', '{ "name": "c" }', 'application/json'), {
    passed: true,
  });
  assert.equal(calls[2].init.body, '{ "name": "c" }');
  assert.equal(calls[2].init.headers['Content-Type'], 'application/json');
});

test('a problem+json answer becomes an ApiError with its status, detail and field', async () => {
  answer(
    422,
    {
      type: 'urn:rotary:problem:invalid-field',
      title: 'Invalid value',
      status: 422,
      detail: 'matrix.alpha_deg[3]: must be within [-90.000000, 90.000000]',
      field: 'matrix.alpha_deg[3]',
    },
    'application/problem+json',
  );
  const err = await createApi('t').post('/api/v1/runs', {}).catch((e) => e);
  assert.ok(err instanceof ApiError);
  assert.equal(err.status, 422);
  assert.equal(err.field, 'matrix.alpha_deg[3]');
  assert.equal(err.detail, 'matrix.alpha_deg[3]: must be within [-90.000000, 90.000000]');
  assert.equal(err.message, err.detail);
});

test('an answer that is not a problem still says what came back', async () => {
  answer(502, 'Bad Gateway', 'text/plain');
  const err = await createApi('t').get('/api/v1/runs').catch((e) => e);
  assert.equal(err.status, 502);
  assert.equal(err.field, null);
  assert.match(err.message, /GET \/api\/v1\/runs answered 502: Bad Gateway/);
});

test('a server that cannot be reached is an ApiError of status 0', async () => {
  globalThis.fetch = async () => {
    throw new TypeError('fetch failed');
  };
  const err = await createApi('t').get('/api/v1/session').catch((e) => e);
  assert.equal(err.status, 0);
  assert.match(err.message, /cannot be reached \(fetch failed\)/);
});
