// After a flight: the session as stored (GET /trainer-sessions/{id}: its end, the
// simulation it is kept as, the card verdict), then that simulation's metrics and
// time history drawn by the 6-DOF panel's own code (tables.js's metricsView,
// time_figures.js's figures under trainer-fig-… ids, one more for the cockpit
// instruments) — the same flight the 6-DOF tab lists.
import { metricsView } from '../simulations/tables.js';
import { createTimeFigures } from '../simulations/time_figures.js';
import { describeError } from '../ui/format.js';
import { verdictView } from './verdict.js';

const INSTRUMENTS_FIGURE = {
  id: 'instruments', title: 'Cockpit instruments', axes: [['units', 'AOA (units)'], ['kt', 'IAS (kt)']],
  series: [['aoa_units', 'AOA (units)', 'units'], ['ias_kt', 'IAS (kt)', 'kt']],
};

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// The session once it is stored: ended, with its simulation (a session that never
// flew has none). The pilot's socket closes before the flight is written: a few
// reads may find it still flying.
async function storedSession(api, id, { tries = 40, intervalMs = 250 } = {}) {
  let s = null;
  for (let i = 0; i < tries; i += 1) {
    s = await api.get(`/api/v1/trainer-sessions/${id}`);
    if (s.state === 'ended' && (s.simulation_id !== null && s.simulation_id !== undefined)) return s;
    if (s.state === 'ended' && i >= 8) return s; // ended without a simulation: it never flew
    await sleep(intervalMs);
  }
  return s;
}

export function flightResults(root, { api }) {
  const q = (testid) => root.querySelector(`[data-testid=${testid}]`);
  const box = q('trainer-results');
  const status = q('trainer-result-status');
  const verdictBox = q('trainer-verdict');
  const metricsBox = q('trainer-metrics');
  const figures = createTimeFigures(root.querySelector('[data-slot=trainer-figures]'),
    { prefix: 'trainer', extra: [INSTRUMENTS_FIGURE] });
  let latest = 0;

  function clear() {
    latest += 1;
    box.hidden = true;
    verdictBox.replaceChildren();
    delete verdictBox.dataset.passed;
    metricsBox.replaceChildren();
    delete status.dataset.simulationId;
    figures.clear();
  }

  function showVerdict(s, card) {
    if (!s.verdict) {
      verdictBox.replaceChildren(Object.assign(document.createElement('p'), {
        textContent: s.card ? 'No verdict: the flight did not give one.' : 'No card item was flown: no verdict.',
      }));
      return;
    }
    verdictBox.replaceChildren(...verdictView(s.verdict, card));
    verdictBox.dataset.passed = String(s.verdict.passed);
  }

  // sessionId: the flight's; card: the card's JSON (for the items' names), or null.
  async function show(sessionId, card) {
    const ticket = ++latest;
    box.hidden = false;
    status.textContent = `Session ${sessionId}: storing the flight…`;
    try {
      const s = await storedSession(api, sessionId);
      if (ticket !== latest) return;
      showVerdict(s, card);
      if (s.simulation_id === null || s.simulation_id === undefined) {
        status.textContent = `Session ${sessionId} ended (${s.end_reason ?? 'no reason given'}) without a flight to keep.`;
        return;
      }
      status.dataset.simulationId = String(s.simulation_id);
      status.textContent = `Session ${sessionId} ended (${s.end_reason}); kept as simulation ${s.simulation_id}.`;
      const sim = await api.get(`/api/v1/simulations/${s.simulation_id}`);
      if (ticket !== latest) return;
      if (sim.metrics) metricsBox.replaceChildren(...metricsView(sim.metrics));
      status.textContent += ` ${sim.rows ?? '–'} rows of history.`;
      const history = await api.get(`/api/v1/simulations/${s.simulation_id}/history?format=json`);
      if (ticket === latest) await figures.draw(history);
    } catch (e) {
      if (ticket === latest) status.textContent = describeError(`Session ${sessionId}'s flight could not be shown`, e);
    }
  }
  return { show, clear };
}
