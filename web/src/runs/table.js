// The runs table: one row per run, newest first, its progress, and for operators
// (and admins) the abort and resume buttons, both always there and enabled when
// they apply. For an engineer the actions column is not rendered at all.
import { MISSING } from '../ui/format.js';

const ABORTABLE = new Set(['queued', 'running']);
const RESUMABLE = new Set(['aborted', 'interrupted', 'failed']);

function setProgress(tr, done, total) {
  tr.querySelector('[data-testid=run-progress]').textContent = `${done} / ${total}`;
  const bar = tr.querySelector('progress');
  bar.max = Math.max(1, total);
  bar.value = done;
}

function fillRow(tr, run, { configurations, operator }) {
  tr.dataset.runId = run.id;
  tr.dataset.state = run.state;
  const cell = (name, text) => {
    tr.querySelector(`[data-cell=${name}]`).textContent = text;
  };
  cell('id', run.id);
  // Until the configurations are read a run shows its configuration's id; it is
  // drawn again once they are.
  const c = configurations.get(run.configuration_id);
  cell('configuration', c?.name ?? `configuration ${run.configuration_id}`);
  tr.querySelector('[data-cell=configuration]').title = c?.aircraft ?? '';
  cell('kind', run.kind === 'tare' ? 'tare' : 'wind on');
  cell('state', run.state);
  const { de_deg, da_deg, dr_deg } = run.controls;
  cell('controls', `${de_deg} / ${da_deg} / ${dr_deg}`);
  cell('dataset', run.dataset_id ?? MISSING);
  cell('message', run.message ?? '');
  setProgress(tr, run.points_done, run.points_total);
  if (operator) {
    tr.querySelector('[data-testid=run-abort]').disabled = !ABORTABLE.has(run.state);
    tr.querySelector('[data-testid=run-resume]').disabled =
      !(RESUMABLE.has(run.state) && run.points_done < run.points_total);
  }
}

// A row of run `id` from the page's template; act(id, 'abort' | 'resume') is what
// its buttons do.
function newRow(id, { operator, act }) {
  const tr = document.getElementById('run-row-template').content.firstElementChild.cloneNode(true);
  const actions = tr.querySelector('[data-cell=actions]');
  if (operator) {
    actions.append(document.getElementById('run-actions-template').content.cloneNode(true));
    actions.querySelector('[data-testid=run-abort]').addEventListener('click', () => act(id, 'abort'));
    actions.querySelector('[data-testid=run-resume]').addEventListener('click', () => act(id, 'resume'));
  } else {
    actions.remove();
  }
  return tr;
}

// configurations: the panel's id → {name, aircraft}, read as rows are drawn.
export function createRunsTable(root, { operator, configurations, act }) {
  const tbody = root.querySelector('[data-testid=runs-table] tbody');
  const rows = new Map(); // run id → <tr>
  if (!operator) root.querySelector('[data-slot=actions-head]').remove();

  function rowFor(id) {
    let tr = rows.get(id);
    if (tr) return tr;
    tr = newRow(id, { operator, act });
    // Newest first: before the first row of a smaller id.
    const after = [...rows.keys()].filter((k) => k < id).sort((a, b) => b - a)[0];
    tbody.insertBefore(tr, after === undefined ? null : rows.get(after));
    rows.set(id, tr);
    return tr;
  }

  return {
    show(run) {
      fillRow(rowFor(run.id), run, { configurations, operator });
    },
    showProgress(id, done, total) {
      setProgress(rows.get(id), done, total);
    },
    // While an abort or resume is asked: a second click would ask again.
    disableActions(id) {
      for (const b of rows.get(id).querySelectorAll('[data-cell=actions] button')) b.disabled = true;
    },
  };
}
