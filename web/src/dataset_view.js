// The dataset view: pick a dataset; see its predicted spins (modes, Figs. 2–7 of
// seed 000), its coefficients against Ω̄ and the aircraft's component build-up;
// try another mass case inline; read the recovery verdict; download the tables.
// Live: `point` events append to the points tables and redraw the coefficient
// figure; `prediction` events come with their curves (the stream is opened with
// ?detail=prediction) and redraw the modes and Figs. 2–7 at once. One without
// curves (replayed after a reconnection, or from a stream opened without the
// detail) shows its modes and re-fetches the curves (figures/prediction_feed.js).
import './dataset_view.css';

import { createBuildupFigure } from './figures/buildup_figure.js';
import { createCoefficientFigure } from './figures/coefficient_figure.js';
import { describeError, el, fmt, setOptions } from './figures/dom.js';
import { coalesced, recordRedraw } from './figures/live.js';
import { createPredictionFeed } from './figures/prediction_feed.js';
import { createMassCaseEditor } from './figures/mass_case_editor.js';
import { createModesTable } from './figures/modes_table.js';
import { createPointTables } from './figures/point_tables.js';
import { createRecoveryPanel } from './figures/recovery_panel.js';
import { createSpinFigures } from './figures/spin_figures.js';
import { eventPoint, inputOfField } from './transforms.js';

const finished = new Set(['completed', 'aborted', 'failed', 'interrupted']);
const controlsText = (c) => `δe ${fmt(c.de_deg, 0)} δa ${fmt(c.da_deg, 0)} δr ${fmt(c.dr_deg, 0)}`;

export function mountDatasetView(root, { api, events }) {
  const select = el('select', { 'data-testid': 'dataset-select' });
  const message = el('p', { class: 'dv-message', 'data-testid': 'dataset-message', role: 'status' });
  const predictionNote = el('p', { class: 'dv-note', 'data-testid': 'prediction-note' });
  const spin = createSpinFigures();
  const modes = createModesTable();
  const editor = createMassCaseEditor({ onEdit: predictInline, onStored: backToStored, onSelect: selectMassCase });
  const coefficient = createCoefficientFigure({ onOverlayChange: loadTables });
  const buildup = createBuildupFigure({ api });
  const recovery = createRecoveryPanel({ api });
  const tables = createPointTables({ api, onError: (what, e) => (message.textContent = describeError(what, e)) });
  const download = (testid, text, path, name) =>
    el('button', { type: 'button', 'data-testid': testid, onclick: () => save(path(), name()) }, text);
  const aircraftOf = () => current.dataset.aircraft_id;

  root.replaceChildren(
    el(
      'div',
      { class: 'dataset-view' },
      el(
        'div',
        { class: 'dv-row dv-head' },
        el('label', {}, 'Dataset ', select),
        download(
          'download-dataset',
          'Download dataset CSV',
          () => `/api/v1/datasets/${current.id}/points?format=csv`,
          () => `dataset-${current.id}.csv`,
        ),
        download(
          'download-buildup',
          'Download build-up CSV',
          () => `/api/v1/aircraft/${aircraftOf()}/buildup?format=csv`,
          () => `buildup-aircraft-${aircraftOf()}.csv`,
        ),
      ),
      message,
      el('section', { class: 'dv-panel' }, el('h3', {}, 'Steady-spin prediction'), predictionNote, modes.root, editor.root),
      spin.root,
      recovery.root,
      el('section', { class: 'dv-panel' }, el('h3', {}, 'Rotary-balance data'), el('div', { class: 'dv-grid' }, coefficient.root, buildup.root)),
    ),
  );

  let datasets = [];
  let aircraftNames = new Map();
  // The dataset shown: {id, dataset, aircraft, massCaseId, inline}; its stored
  // prediction is the feed's. Async answers for a dataset no longer shown are dropped by comparing
  // with it.
  let current = null;
  let inlineSeq = 0;
  let pointsSince = null;

  const datasetOf = (id) => datasets.find((d) => d.id === id);
  const shortLabel = (d) => `#${d.id} ${d.configuration} · ${controlsText(d.controls)}`;
  const labelOf = (d) => `${shortLabel(d)} · ${aircraftNames.get(d.aircraft_id) ?? `aircraft ${d.aircraft_id}`} · ${d.points} points`;
  const spinAlpha = () => (current?.inline ?? feed.shown())?.modes.find((m) => m.stable)?.alpha_deg;

  function save(path, name) {
    if (!current) return;
    Promise.resolve(api.download(path, name)).catch((e) => {
      message.textContent = describeError(`Downloading ${name} failed`, e);
    });
  }

  function renderDatasets() {
    setOptions(
      select,
      datasets.map((d) => ({ value: d.id, label: labelOf(d) })),
      current?.id,
    );
    coefficient.setOverlayChoices(datasets.filter((d) => d.id !== current?.id).map((d) => ({ id: d.id, label: shortLabel(d) })));
  }

  const refreshDatasets = coalesced(async () => {
    try {
      const [ds, ac] = await Promise.all([api.get('/api/v1/datasets'), api.get('/api/v1/aircraft')]);
      datasets = ds.datasets;
      aircraftNames = new Map(ac.aircraft.map((a) => [a.id, a.name]));
    } catch (e) {
      message.textContent = describeError('The datasets could not be listed', e);
      return;
    }
    if (!datasets.length) message.textContent = 'No datasets yet: import one or start a run.';
    renderDatasets();
    // The newest first: during a run that is the one filling up.
    if (!current && datasets.length) selectDataset(datasets[datasets.length - 1].id);
  });

  // The shown prediction (inline or stored), in the modes table and Figs. 2–7.
  function showPrediction(p, source) {
    modes.show(p?.modes ?? [], source);
    const notes = p?.notes?.length ? ` Notes: ${p.notes.join('; ')}.` : '';
    const n = p?.modes.length;
    predictionNote.textContent = p
      ? `${source}: ${n} equilibri${n === 1 ? 'um' : 'a'} from ${p.points_used} points, ρ ${fmt(p.density_kg_m3, 4)} kg/m³.${notes}`
      : `${source}.`;
    return spin.show(p);
  }

  const feed = createPredictionFeed({
    load: (datasetId, massCaseId) => api.get(`/api/v1/datasets/${datasetId}/prediction?mass_case=${massCaseId}`),
    async show(p, source, first) {
      await showPrediction(p, source);
      // The other figures look at the spin's α until the user picks one.
      if (first) {
        drawData();
        buildup.hintAlpha(spinAlpha());
      }
    },
    showModes: (list, source) => modes.show(list, source),
    onError(e, t) {
      if (e.status !== 404) message.textContent = describeError(`The prediction of dataset ${t.datasetId} could not be read`, e);
    },
    record: recordRedraw,
  });

  async function predictInline(body) {
    const c = current;
    if (!c) return;
    const seq = ++inlineSeq;
    editor.setMessage(`Predicting for ${body.name}…`);
    try {
      const p = await api.post(`/api/v1/datasets/${c.id}/predict`, body);
      if (seq !== inlineSeq || c !== current) return;
      c.inline = p;
      feed.hold();
      editor.setStatus('inline');
      editor.setMessage(`Predicted inline for ${body.name}; stored predictions arriving meanwhile are not shown.`);
      await showPrediction(p, 'inline mass case');
    } catch (e) {
      if (seq === inlineSeq) editor.setMessage(describeError('The inline prediction failed', e), inputOfField(e.field));
    }
  }

  function backToStored() {
    inlineSeq += 1;
    if (!current) return;
    current.inline = null;
    editor.setStatus('stored');
    editor.setMessage('');
    feed.release();
  }

  function selectMassCase(id) {
    current.massCaseId = id;
    inlineSeq += 1;
    current.inline = null;
    editor.setStatus('stored');
    editor.setMessage('');
    showPrediction(null, 'loading');
    feed.follow(current.id, id);
    loadRecovery(current);
  }

  const loadRecovery = (c) =>
    recovery.load({
      configurationId: c.dataset.configuration_id,
      configurationName: c.dataset.configuration,
      massCaseId: c.massCaseId,
    });

  // The coefficient figure over the shown dataset and the overlays that are in.
  function drawData() {
    if (!current) return Promise.resolve();
    const list = [current.id, ...coefficient.overlays()]
      .filter((id) => tables.points(id))
      .map((id) => ({ label: datasetOf(id) ? shortLabel(datasetOf(id)) : `#${id}`, points: tables.points(id) }));
    return coefficient.show(list, spinAlpha());
  }

  function loadTables() {
    if (!current) return;
    Promise.all([current.id, ...coefficient.overlays()].map(tables.load)).then(drawData);
  }

  async function selectDataset(id) {
    const dataset = datasetOf(id);
    if (!dataset) return;
    inlineSeq += 1;
    const c = { id, dataset, aircraft: null, massCaseId: null, inline: null };
    feed.follow(id, null);
    current = c;
    renderDatasets();
    message.textContent = '';
    editor.setStatus('stored');
    showPrediction(null, 'loading');
    loadTables();
    buildup.load(dataset);
    try {
      c.aircraft = await api.get(`/api/v1/aircraft/${dataset.aircraft_id}`);
    } catch (e) {
      message.textContent = describeError(`Aircraft ${dataset.aircraft_id} of dataset ${id} could not be read`, e);
      return;
    }
    if (c !== current) return;
    const cases = c.aircraft.mass_cases;
    c.massCaseId = cases.length ? cases[0].id : null;
    editor.setMassCases(cases, c.massCaseId);
    if (c.massCaseId == null) {
      showPrediction(null, `aircraft ${dataset.aircraft_id} has no mass case: nothing to predict`);
      recovery.showMessage('No mass case: no recovery verdict.');
      return;
    }
    feed.follow(id, c.massCaseId);
    loadRecovery(c);
  }

  // Redraws the coefficient figure once for all the points of one piece of stream,
  // timed from the first of them.
  function schedulePointRedraw(at) {
    if (pointsSince != null) return;
    pointsSince = at;
    queueMicrotask(async () => {
      const since = pointsSince;
      pointsSince = null;
      await drawData();
      recordRedraw('point', since);
    });
  }

  events.on('point', (data, at) => {
    if (data.dataset_id == null) return;
    const d = datasetOf(data.dataset_id);
    if (!d) return refreshDatasets();
    const p = eventPoint(data);
    if (!p) return;
    d.points += 1;
    const option = [...select.options].find((o) => o.value === String(d.id));
    if (option) option.text = labelOf(d);
    if (tables.add(d.id, p) && current && (d.id === current.id || coefficient.overlays().includes(d.id))) {
      schedulePointRedraw(at);
    }
  });

  events.on('prediction', (data, at) => {
    const c = current;
    if (!c) return;
    if (datasetOf(data.dataset_id)?.configuration_id === c.dataset.configuration_id) recovery.loadSoon();
    feed.event(data, at);
  });

  events.on('run', (data) => {
    if (data.dataset_id != null && !datasetOf(data.dataset_id)) refreshDatasets();
    if (current && data.aircraft_id === aircraftOf() && finished.has(data.state)) buildup.loadAfterRun();
  });

  // After a reconnection what happened meanwhile may have been missed: read again.
  let connections = 0;
  events.on('open', () => {
    connections += 1;
    if (connections === 1) return;
    refreshDatasets();
    if (!current) return;
    tables.clear();
    loadTables();
    feed.refresh();
  });

  select.addEventListener('change', () => selectDataset(Number(select.value)));
  refreshDatasets();
}
