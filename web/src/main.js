// The page's wiring: sign-in with an API token, the role the token has, the
// panels, and the one event stream they all listen to.
import { createApi } from './api.js';
import { mountDatasetView } from './dataset/view.js';
import { openEvents } from './events.js';
import { mountRuns } from './runs/panel.js';
import { mountSimulations } from './simulations/panel.js';
// uPlot's own rules first, so that the page's can refine them.
import 'uplot/dist/uPlot.min.css';
import './style.css';

// Filled by the dataset view ({event, ms} per redraw caused by an event) and read
// by the browser benchmark; here before any panel is mounted.
window.__rotary = { redraws: [] };

const TOKEN_KEY = 'rotary.token';
const PANELS = ['runs', 'dataset', 'simulations'];
const q = (testid) => document.querySelector(`[data-testid=${testid}]`);

const signInForm = q('sign-in-form');
const tokenInput = q('token-input');
const signInError = q('sign-in-error');
const streamStatus = q('stream-status');

function showPanel(name) {
  const panel = PANELS.includes(name) ? name : PANELS[0];
  for (const section of document.querySelectorAll('main > .panel')) section.hidden = section.dataset.panel !== panel;
  for (const button of document.querySelectorAll('nav.tabs button')) {
    if (button.dataset.panel === panel) button.setAttribute('aria-current', 'page');
    else button.removeAttribute('aria-current');
  }
}

const STREAM_TEXT = {
  connecting: 'live: connecting…',
  open: 'live',
  retrying: 'live: reconnecting',
  failed: 'live: refused',
  closed: 'live: off',
};

function showStream(state, detail) {
  streamStatus.dataset.state = state;
  streamStatus.textContent = STREAM_TEXT[state];
  streamStatus.title = detail ?? '';
}

function start(api, session) {
  signInForm.hidden = true;
  q('session').hidden = false;
  q('role').textContent = session.role;
  q('session-name').textContent = session.name;
  document.querySelector('nav.tabs').hidden = false;

  // Predictions with their curves: the figures redraw from the event, without a
  // fetch per prediction (which took most of the time from event to figure).
  const events = openEvents(api, {}, { onStatus: showStream, path: '/api/v1/events?detail=prediction' });
  const context = { api, events, role: session.role };
  mountRuns(q('runs-panel'), context);
  mountDatasetView(q('dataset-root'), context);
  mountSimulations(q('simulation-panel'), context);

  for (const button of document.querySelectorAll('nav.tabs button')) {
    button.addEventListener('click', () => {
      location.hash = button.dataset.panel;
    });
  }
  addEventListener('hashchange', () => showPanel(location.hash.slice(1)));
  showPanel(location.hash.slice(1));

  q('sign-out').addEventListener('click', () => {
    events.close();
    sessionStorage.removeItem(TOKEN_KEY);
    // A fresh page: every panel, timer and stream of this session goes with it.
    location.reload();
  });
}

async function signIn(token) {
  const api = createApi(token);
  const session = await api.get('/api/v1/session');
  sessionStorage.setItem(TOKEN_KEY, token);
  start(api, session);
}

function refused(e) {
  if (e.status === 401) return `This token is not accepted: ${e.detail}`;
  return `Signing in failed: ${e.message}`;
}

signInForm.addEventListener('submit', async (e) => {
  e.preventDefault();
  signInError.textContent = '';
  const token = tokenInput.value.trim();
  if (!token) {
    signInError.textContent = 'Give the API token (rotaryd writes one per role to DATA_DIR/tokens.json).';
    tokenInput.focus();
    return;
  }
  const button = q('sign-in');
  button.disabled = true;
  try {
    await signIn(token);
    tokenInput.value = '';
  } catch (err) {
    signInError.textContent = refused(err);
    tokenInput.focus();
  } finally {
    button.disabled = false;
  }
});

const stored = sessionStorage.getItem(TOKEN_KEY);
if (stored) {
  signIn(stored).catch((err) => {
    // A token rotaryd refuses is dropped; one it could not be asked about is kept.
    if (err.status === 401) sessionStorage.removeItem(TOKEN_KEY);
    signInError.textContent = refused(err);
  });
}
