// The HTTP/JSON API of rotaryd as seen from the page: every call carries the
// bearer token, and a failure becomes an ApiError carrying what the server's
// problem+json said (detail, and the field it is about when there is one).

export class ApiError extends Error {
  constructor(status, detail, field = null, problem = null) {
    super(detail);
    this.name = 'ApiError';
    this.status = status;
    this.detail = detail;
    this.field = field;
    this.problem = problem;
  }
}

// A problem+json body, or whatever the server (or a proxy in front of it) sent.
async function errorOf(method, path, response) {
  const text = await response.text().catch(() => '');
  let problem = null;
  try {
    problem = JSON.parse(text);
  } catch {
    // not JSON: quoted as text below
  }
  if (problem && typeof problem === 'object' && typeof problem.detail === 'string') {
    return new ApiError(response.status, problem.detail, problem.field ?? null, problem);
  }
  const said = text.trim().slice(0, 200) || response.statusText || 'no explanation';
  return new ApiError(response.status, `${method} ${path} answered ${response.status}: ${said}`);
}

export function createApi(token) {
  const headers = (extra = {}) => ({ Authorization: `Bearer ${token}`, ...extra });

  async function send(method, path, { body, contentType, accept = 'application/json' } = {}) {
    const init = { method, headers: headers({ Accept: accept }) };
    if (body !== undefined) {
      if (contentType) {
        init.body = body;
        init.headers['Content-Type'] = contentType;
      } else {
        init.body = JSON.stringify(body);
        init.headers['Content-Type'] = 'application/json';
      }
    }
    let response;
    try {
      response = await fetch(path, init);
    } catch (e) {
      throw new ApiError(0, `${method} ${path}: rotaryd cannot be reached (${e.message})`);
    }
    if (!response.ok) throw await errorOf(method, path, response);
    return response;
  }

  async function json(method, path, body) {
    const response = await send(method, path, { body });
    if (response.status === 204) return null;
    return response.json();
  }

  return {
    headers,
    get: (path) => json('GET', path),
    post: (path, body) => json('POST', path, body),
    put: (path, body) => json('PUT', path, body),
    del: (path) => json('DELETE', path),
    // A body that is already text (a CSV import, a card file) with its own type.
    postText: async (path, text, contentType) => {
      const response = await send('POST', path, { body: text, contentType });
      return response.status === 204 ? null : response.json();
    },
    getText: async (path) => (await send('GET', path, { accept: '*/*' })).text(),
    // A file to save (ui/save_file.js): fetched with the token, which a plain
    // link could not send.
    getBlob: async (path) => (await send('GET', path, { accept: '*/*' })).blob(),
  };
}
