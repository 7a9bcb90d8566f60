// The steady-spin prediction of the dataset shown: drawn in the note, the modes
// table and Figs. 2–7, whether it is the stored one, followed live by
// prediction_feed.js, or an inline one (mass_case.js).
import { el } from '../ui/dom.js';
import { describeError, fmt } from '../ui/format.js';
import { createModesTable } from './modes_table.js';
import { createPredictionFeed } from './prediction_feed.js';
import { createSpinFigures } from '../figures/spin_figures.js';

function noteText(p, source) {
  if (!p) return `${source}.`;
  const notes = p.notes?.length ? ` Notes: ${p.notes.join('; ')}.` : '';
  const n = p.modes.length;
  return `${source}: ${n} equilibri${n === 1 ? 'um' : 'a'} from ${p.points_used} points, ρ ${fmt(p.density_kg_m3, 4)} kg/m³.${notes}`;
}

// The α of the stable spin `p` predicts, where the other figures look first.
export const stableSpinAlpha = (p) => p?.modes.find((m) => m.stable)?.alpha_deg;

export function createPredictionDisplay() {
  const note = el('p', { class: 'dv-note', 'data-testid': 'prediction-note' });
  const spin = createSpinFigures();
  const modes = createModesTable();
  return {
    note,
    modes: modes.root,
    figures: spin.root,
    // `p` null: nothing to show, and `source` says why. Resolves once Figs. 2–7
    // are drawn (the redraw timings end there).
    show(p, source) {
      modes.show(p?.modes ?? [], source);
      note.textContent = noteText(p, source);
      return spin.show(p);
    },
    showModes: (list, source) => modes.show(list, source),
  };
}

// The feed of the stored prediction; onFirstShown() once the first one of a
// dataset and mass case is drawn; recordRedraw(kind, since) times the redraws
// events cause.
export function followStoredPrediction({ api, display, say, onFirstShown, recordRedraw }) {
  return createPredictionFeed({
    load: (datasetId, massCaseId) => api.get(`/api/v1/datasets/${datasetId}/prediction?mass_case=${massCaseId}`),
    async show(p, source, first) {
      await display.show(p, source);
      if (first) onFirstShown();
    },
    showModes: display.showModes,
    // A dataset too young for a prediction is not a failure: the note says so.
    onError(e, t) {
      if (e.status !== 404) say(describeError(`The prediction of dataset ${t.datasetId} could not be read`, e));
    },
    record: recordRedraw,
  });
}
