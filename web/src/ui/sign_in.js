// Signing in with an API token: the header's form, or the token this tab already
// signed in with (kept in sessionStorage, rotary.token), checked with GET
// /api/v1/session; signing out drops it and reloads the page.
import { createApi } from '../api.js';

const TOKEN_KEY = 'rotary.token';
const q = (testid) => document.querySelector(`[data-testid=${testid}]`);

function refused(e) {
  if (e.status === 401) return `This token is not accepted: ${e.detail}`;
  return `Signing in failed: ${e.message}`;
}

// Shows who is signed in in place of the form.
function showSession(session) {
  q('sign-in-form').hidden = true;
  q('session').hidden = false;
  q('role').textContent = session.role;
  q('session-name').textContent = session.name;
}

// onSignedIn(api, session) once, for the token the server accepted.
async function signIn(token, onSignedIn) {
  const api = createApi(token);
  const session = await api.get('/api/v1/session');
  sessionStorage.setItem(TOKEN_KEY, token);
  showSession(session);
  onSignedIn(api, session);
}

async function submit(e, onSignedIn) {
  e.preventDefault();
  const tokenInput = q('token-input');
  const error = q('sign-in-error');
  error.textContent = '';
  const token = tokenInput.value.trim();
  if (!token) {
    error.textContent = 'Give the API token (rotaryd writes one per role to DATA_DIR/tokens.json).';
    tokenInput.focus();
    return;
  }
  const button = q('sign-in');
  button.disabled = true;
  try {
    await signIn(token, onSignedIn);
    tokenInput.value = '';
  } catch (err) {
    error.textContent = refused(err);
    tokenInput.focus();
  } finally {
    button.disabled = false;
  }
}

export function mountSignIn(onSignedIn) {
  q('sign-in-form').addEventListener('submit', (e) => submit(e, onSignedIn));
  const stored = sessionStorage.getItem(TOKEN_KEY);
  if (!stored) return;
  signIn(stored, onSignedIn).catch((err) => {
    // A token rotaryd refuses is dropped; one it could not be asked about is kept.
    if (err.status === 401) sessionStorage.removeItem(TOKEN_KEY);
    q('sign-in-error').textContent = refused(err);
  });
}

// before(): what to stop first (the event stream).
export function mountSignOut(before) {
  q('sign-out').addEventListener('click', () => {
    before();
    sessionStorage.removeItem(TOKEN_KEY);
    // A fresh page: every panel, timer and stream of this session goes with it.
    location.reload();
  });
}
