// The runs panel: the list of runs with live progress, and for operators (and
// admins) the start form and the abort / resume buttons. An engineer gets the
// list only: the controls are not rendered at all, not merely hidden.
// The parts: table.js (the rows), form.js (the start form), request.js (the
// form's request, unit-tested); here, keeping the rows as new as the latest of
// what the list, the reads and the event stream say.
import { mountRunForm } from './form.js';
import { createRunsTable } from './table.js';

const NO_RUNS = 'No runs yet.';

// A panel's state, passed to the functions below: api, status (the status line),
// configurations (id → {name, aircraft}), runs (id → the latest run record),
// versions, reading (below) and table (table.js).

function render(panel, run) {
  if (panel.status.textContent === NO_RUNS) panel.status.textContent = '';
  panel.runs.set(run.id, run);
  panel.table.show(run);
}

// Which state of a run is the latest: the event stream is in order, and a read
// of one run says the id of the last event it already reflects (events_after).
// An answer to abort or resume may be older than the events that passed it,
// so the run is read again rather than shown from that answer.
// panel.versions: run id → last event id reflected on the page.
function newer(panel, id, version) {
  if (version < (panel.versions.get(id) ?? -1)) return false;
  panel.versions.set(id, version);
  return true;
}

// panel.reading: runs being read: a burst of points asks once.
async function fetchRun(panel, id) {
  if (panel.reading.has(id)) return;
  panel.reading.add(id);
  try {
    const run = await panel.api.get(`/api/v1/runs/${id}`);
    if (newer(panel, id, run.events_after)) render(panel, run);
  } catch (e) {
    panel.status.textContent = `run ${id}: ${e.message}`;
  } finally {
    panel.reading.delete(id);
  }
}

function onRun(panel, run, { id }) {
  if (newer(panel, run.id, Number(id))) render(panel, run);
}

function onPoint(panel, p, { id }) {
  const run = panel.runs.get(p.run_id);
  if (!run) return fetchRun(panel, p.run_id);
  if (!newer(panel, p.run_id, Number(id))) return;
  run.points_done = p.points_done;
  run.points_total = p.points_total;
  panel.table.showProgress(p.run_id, p.points_done, p.points_total);
}

async function act(panel, id, what) {
  panel.table.disableActions(id);
  try {
    await panel.api.post(`/api/v1/runs/${id}/${what}`);
    panel.status.textContent = `run ${id}: ${what === 'abort' ? 'aborted' : 'queued again'}`;
  } catch (e) {
    panel.status.textContent = `run ${id} could not be ${what === 'abort' ? 'aborted' : 'resumed'}: ${e.message}`;
  }
  await fetchRun(panel, id);
}

// Events that come while the list is loading wait for it, then apply in order
// over it: the list is never older than what is shown, whatever arrives first.
function createLoadGate() {
  let loading = 0;
  let waiting = [];
  return {
    hold: (fn) => (...args) => (loading > 0 ? waiting.push(() => fn(...args)) : fn(...args)),
    begin() {
      loading++;
    },
    end() {
      if (--loading === 0) {
        const replay = waiting;
        waiting = [];
        for (const fn of replay) fn();
      }
    },
  };
}

async function loadRuns(panel, gate) {
  gate.begin();
  try {
    const { runs: list } = await panel.api.get('/api/v1/runs');
    for (const run of list) render(panel, run);
    if (list.length === 0) panel.status.textContent = NO_RUNS;
  } catch (e) {
    panel.status.textContent = `The runs could not be listed: ${e.message}`;
  } finally {
    gate.end();
  }
}

// Fills `configurations` and answers GET /aircraft/{id} of every aircraft.
async function loadConfigurations(api, configurations) {
  const { aircraft } = await api.get('/api/v1/aircraft');
  const details = await Promise.all(aircraft.map((a) => api.get(`/api/v1/aircraft/${a.id}`)));
  for (const a of details) {
    for (const c of a.configurations) configurations.set(c.id, { name: c.name, aircraft: a.name });
  }
  return details;
}

export function mountRuns(root, { api, events, role }) {
  const operator = role === 'operator' || role === 'admin';
  const panel = {
    api,
    status: root.querySelector('[data-testid=runs-status]'),
    configurations: new Map(),
    runs: new Map(),
    versions: new Map(),
    reading: new Set(),
  };
  const { status, configurations } = panel;
  panel.table = createRunsTable(root, { operator, configurations, act: (id, what) => act(panel, id, what) });

  const gate = createLoadGate();
  events.on('run', gate.hold((run, _arrivedAt, meta) => onRun(panel, run, meta)));
  events.on('point', gate.hold((p, _arrivedAt, meta) => onPoint(panel, p, meta)));

  // The form is there as soon as the panel is (a test or a user finds it at once);
  // its configurations come when read.
  const fillConfigurations = operator
    ? mountRunForm(root.querySelector('[data-slot=run-controls]'), {
        api, status, configurations, fetchRun: (id) => fetchRun(panel, id),
      })
    : () => {};
  const ready = loadConfigurations(api, configurations)
    .then(fillConfigurations)
    .catch((e) => {
      status.textContent = `The configurations could not be read: ${e.message}`;
    })
    .then(() => {
      // The rows drawn before the configurations were read get their names.
      for (const run of panel.runs.values()) render(panel, run);
    });
  // Now, and at every (re)connection of the stream: what changed while it was down
  // (or before it was up) is not in it.
  ready.then(() => loadRuns(panel, gate));
  events.on('open', () => {
    // A restarted rotaryd numbers its events from 1 again.
    panel.versions.clear();
    ready.then(() => loadRuns(panel, gate));
  });
}
