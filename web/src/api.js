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
    // A file the browser saves: fetched with the token (a plain link could not
    // send it), then handed to an <a download> through an object URL.
    download: async (path, filename) => {
      const blob = await (await send('GET', path, { accept: '*/*' })).blob();
      const url = URL.createObjectURL(blob);
      const a = document.createElement('a');
      a.href = url;
      a.download = filename;
      a.style.display = 'none';
      document.body.append(a);
      a.click();
      a.remove();
      // The click starts the save synchronously; the URL can go on the next turn.
      setTimeout(() => URL.revokeObjectURL(url), 0);
    },
  };
}

// Shows an error next to the form control it is about: the control whose name is
// the longest leading part of the problem's field ("matrix.alpha_deg[3]" goes to
// name="matrix.alpha_deg"; data-field names a non-input place, like a summary).
// Anything else goes to the form's own [role=alert] line.
export function placeError(form, error) {
  const field = error.field ?? '';
  let best = null;
  for (const el of form.querySelectorAll('[name], [data-field]')) {
    const name = el.getAttribute('name') ?? el.dataset.field;
    const covers = field === name || field.startsWith(`${name}.`) || field.startsWith(`${name}[`);
    if (covers && (!best || name.length > best.name.length)) best = { el, name };
  }
  const message = error.detail ?? error.message;
  if (!best) {
    form.querySelector('[role=alert]').textContent = message;
    return;
  }
  const holder = best.el.closest('.field') ?? best.el.parentElement;
  let line = holder.querySelector(':scope > .field-error');
  if (!line) {
    line = document.createElement('p');
    line.className = 'field-error';
    line.dataset.testid = 'field-error';
    line.id = `${best.el.id || best.name.replace(/\W/g, '-')}-error`;
    line.dataset.errorFor = best.name;
    holder.append(line);
  }
  line.textContent = message;
  if (best.el.matches('input, select, textarea')) {
    best.el.setAttribute('aria-invalid', 'true');
    best.el.setAttribute('aria-describedby', line.id);
  }
}

export function clearErrors(form) {
  for (const line of form.querySelectorAll('.field-error')) line.remove();
  for (const el of form.querySelectorAll('[aria-invalid]')) {
    el.removeAttribute('aria-invalid');
    el.removeAttribute('aria-describedby');
  }
  for (const alert of form.querySelectorAll('[role=alert]')) alert.textContent = '';
}
