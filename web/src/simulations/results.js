// One simulation's results: its state, metrics, figures against time, and a
// test card checked against it.
import { cardView, metricsView } from './tables.js';
import { describe } from './list.js';
import { createTimeFigures } from './time_figures.js';

// A test card file checked against the shown simulation (POST …/card).
export function watchCardChecks(api, cardInput, cardBox, shownId) {
  cardInput.addEventListener('change', async () => {
    const file = cardInput.files[0];
    const id = shownId();
    if (!file || id === null) return;
    // The verdict shown is the previous card's: gone while this one is checked.
    delete cardBox.dataset.passed;
    cardBox.textContent = `Checking ${file.name} against simulation ${id}…`;
    try {
      const result = await api.postText(`/api/v1/simulations/${id}/card`, await file.text(), 'application/json');
      cardBox.replaceChildren(...cardView(result));
      cardBox.dataset.passed = String(result.passed);
    } catch (e) {
      delete cardBox.dataset.passed;
      cardBox.textContent = `${file.name} was not checked: ${e.message}`;
    } finally {
      cardInput.value = '';
    }
  });
}

// One simulation's results on the page: show(id) reads its state, and once it is
// completed its metrics and history. Answers can come back out of order (a state
// read, then the `completed` event's read): only the latest call may change the page,
// except that a call finding its simulation's results already loading leaves the
// drawing to the call loading them (which draws if its simulation is still the one
// asked for last: superseded by a call for the same one, it used to draw nothing).
export function resultsView({ api, q, list, figuresSlot }) {
  const status = q('sim-status');
  const metricsBox = q('sim-metrics');
  const cardInput = q('sim-card-file');
  const cardBox = q('sim-card-result');
  const figures = createTimeFigures(figuresSlot);
  let loadedFor = null; // id whose results are loaded (or loading)
  let latest = 0;
  let latestId = null; // the simulation the latest call asked for

  function clear() {
    loadedFor = null;
    metricsBox.replaceChildren();
    cardBox.replaceChildren();
    delete cardBox.dataset.passed;
    cardInput.disabled = true;
    figures.clear();
  }

  async function show(id) {
    const ticket = ++latest;
    latestId = id;
    q('sim-select').value = String(id);
    const s = list.remember(await api.get(`/api/v1/simulations/${id}`));
    if (ticket !== latest) return;
    status.textContent = describe(s);
    // A cancelled simulation keeps its history up to the cancel (none if it never ran).
    if ((s.state !== 'completed' && s.state !== 'cancelled') || !s.metrics) return clear();
    if (loadedFor === id) return;
    clear();
    loadedFor = id;
    try {
      metricsBox.replaceChildren(...metricsView(s.metrics));
      cardInput.disabled = false;
      const history = await api.get(`/api/v1/simulations/${id}/history?format=json`);
      if (latestId === id) figures.draw(history);
    } catch (e) {
      loadedFor = null;
      throw e;
    }
  }
  return { show, status };
}
