// The dataset view: pick a dataset; see its predicted spins (modes, Figs. 2–7 of
// seed 000), its coefficients against Ω̄ and the aircraft's component build-up;
// try another mass case inline; read the recovery verdict; download the tables.
// Live: `point` events append to the points tables and redraw the coefficient
// figure; `prediction` events come with their curves (the stream is opened with
// ?detail=prediction) and redraw the modes and Figs. 2–7 at once. One without
// curves (replayed after a reconnection, or from a stream opened without the
// detail) shows its modes and re-fetches the curves (prediction_feed.js).
//
// The parts: list.js (the picker), prediction.js (modes, Figs. 2–7, the stored
// prediction's feed), mass_case.js (stored or inline mass case), points.js (the
// coefficient figure's tables), with the panels they draw beside them
// (modes_table.js, mass_case_editor.js, recovery_panel.js, ...); the charts are
// in ../figures/.
import './view.css';

import { createDatasetList } from './list.js';
import { createMassCaseChoice } from './mass_case.js';
import { createDatasetPoints } from './points.js';
import { createPredictionDisplay, followStoredPrediction, stableSpinAlpha } from './prediction.js';
import { createBuildupFigure } from '../figures/buildup_figure.js';
import { createCoefficientFigure } from '../figures/coefficient_figure.js';
import { el } from '../ui/dom.js';
import { describeError } from '../ui/format.js';
import { saveFile } from '../ui/save_file.js';
import { createRecoveryPanel } from './recovery_panel.js';
import { eventPoint } from '../transforms.js';

const finished = new Set(['completed', 'aborted', 'failed', 'interrupted']);

// Each file saved under the name rotaryd's Content-Disposition gives it.
function downloadButtons(shown, save) {
  const button = (testid, text, path, name) =>
    // Nothing to download before a dataset is shown: the paths name it.
    el('button', { type: 'button', 'data-testid': testid, onclick: () => shown() && save(path(), name()) }, text);
  const aircraftOf = () => shown().dataset.aircraft_id;
  return [
    button(
      'download-dataset',
      'Download dataset CSV',
      () => `/api/v1/datasets/${shown().id}/points?format=csv`,
      () => `dataset-${shown().id}.csv`,
    ),
    button(
      'download-buildup',
      'Download build-up CSV',
      () => `/api/v1/aircraft/${aircraftOf()}/buildup?format=csv`,
      () => `buildup-aircraft-${aircraftOf()}.csv`,
    ),
  ];
}

function layout({ select, downloads, message, display, massCase, recovery, coefficient, buildup }) {
  return el(
    'div',
    { class: 'dataset-view' },
    el('div', { class: 'dv-row dv-head' }, el('label', {}, 'Dataset ', select), ...downloads),
    message,
    el('section', { class: 'dv-panel' }, el('h3', {}, 'Steady-spin prediction'), display.note, display.modes, massCase.root),
    display.figures,
    recovery.root,
    el('section', { class: 'dv-panel' }, el('h3', {}, 'Rotary-balance data'), el('div', { class: 'dv-grid' }, coefficient.root, buildup.root)),
  );
}

const loadRecovery = (recovery, c) =>
  recovery.load({
    configurationId: c.dataset.configuration_id,
    configurationName: c.dataset.configuration,
    massCaseId: c.massCaseId,
  });

// shown() → the dataset shown ({id, dataset, massCaseId}), null before one.
function followStream(events, { shown, list, points, feed, recovery, buildup }) {
  events.on('point', (data, at) => {
    if (data.dataset_id == null) return;
    const d = list.byId(data.dataset_id);
    if (!d) return list.refresh();
    const p = eventPoint(data);
    if (!p) return;
    list.countPoint(d);
    points.add(d.id, p, at);
  });

  events.on('prediction', (data, at) => {
    const c = shown();
    if (!c) return;
    // Another dataset of the configuration may change its recovery verdict.
    if (list.byId(data.dataset_id)?.configuration_id === c.dataset.configuration_id) recovery.loadSoon();
    feed.event(data, at);
  });

  events.on('run', (data) => {
    if (data.dataset_id != null && !list.byId(data.dataset_id)) list.refresh();
    const c = shown();
    if (c && data.aircraft_id === c.dataset.aircraft_id && finished.has(data.state)) buildup.loadAfterRun();
  });

  // After a reconnection what happened meanwhile may have been missed: read again.
  let connections = 0;
  events.on('open', () => {
    connections += 1;
    if (connections === 1) return;
    list.refresh();
    if (!shown()) return;
    points.reload();
    feed.refresh();
  });
}

// recordRedraw(kind, since): told of every redraw an event caused, from the
// event's arrival (main.js: the test build's timings; nothing in production).
export function mountDatasetView(root, { api, events, recordRedraw = () => {} }) {
  const select = el('select', { 'data-testid': 'dataset-select' });
  const message = el('p', { class: 'dv-message', 'data-testid': 'dataset-message', role: 'status' });
  const say = (text) => (message.textContent = text);
  // The dataset shown: {id, dataset, massCaseId}. Async answers for a dataset no
  // longer shown are dropped by comparing with it.
  let current = null;
  const shownId = () => current?.id;
  const spinAlpha = () => stableSpinAlpha(massCase.inline() ?? feed.shown());

  const display = createPredictionDisplay();
  // The other figures look at the spin's α until the user picks one.
  const firstShown = () => {
    points.draw();
    buildup.hintAlpha(spinAlpha());
  };
  const feed = followStoredPrediction({ api, display, say, onFirstShown: firstShown, recordRedraw });
  const massCase = createMassCaseChoice({ api, display, feed, onSelect: selectMassCase });
  const coefficient = createCoefficientFigure({ onOverlayChange: () => points.load() });
  const buildup = createBuildupFigure({ api });
  const recovery = createRecoveryPanel({ api });
  // The newest (listed last) first: during a run that is the one filling up.
  const onListed = (datasets) => {
    if (!current && datasets.length) selectDataset(datasets[datasets.length - 1].id);
  };
  const list = createDatasetList({ api, select, coefficient, shownId, say, onListed });
  const points = createDatasetPoints({ api, coefficient, list, shownId, spinAlpha, say, recordRedraw });
  const downloads = downloadButtons(() => current, save);
  root.replaceChildren(layout({ select, downloads, message, display, massCase, recovery, coefficient, buildup }));

  function save(path, name) {
    if (!current) return;
    api.getBlob(path).then((blob) => saveFile(blob, name)).catch((e) => say(describeError(`Downloading ${name} failed`, e)));
  }

  function selectMassCase(id) {
    current.massCaseId = id;
    loadRecovery(recovery, current);
  }

  async function selectDataset(id) {
    const dataset = list.byId(id);
    if (!dataset) return;
    const c = { id, dataset, massCaseId: null };
    current = c;
    list.render();
    say('');
    massCase.showDataset(id);
    points.load();
    buildup.load(dataset);
    let aircraft;
    try {
      aircraft = await api.get(`/api/v1/aircraft/${dataset.aircraft_id}`);
    } catch (e) {
      say(describeError(`Aircraft ${dataset.aircraft_id} of dataset ${id} could not be read`, e));
      return;
    }
    if (c !== current) return;
    c.massCaseId = massCase.useMassCases(aircraft.mass_cases, dataset.aircraft_id);
    if (c.massCaseId == null) recovery.showMessage('No mass case: no recovery verdict.');
    else loadRecovery(recovery, c);
  }

  followStream(events, { shown: () => current, list, points, feed, recovery, buildup });
  select.addEventListener('change', () => selectDataset(Number(select.value)));
  list.refresh();
}
