// The mass case the prediction is for: one of the aircraft's stored ones, whose
// prediction the feed follows, or the editor's values predicted inline (POST
// …/predict), which hold the feed until "back to stored". `seq` counts the changes
// of dataset, mass case or edit and the returns to stored: an inline answer that
// comes back after one is for something no longer shown, and is dropped.
import { describeError } from '../ui/format.js';
import { createMassCaseEditor } from './mass_case_editor.js';
import { inputOfField } from '../transforms.js';

// display: prediction.js's; feed: the stored prediction's; onSelect(id)
// once another stored mass case is followed.
export function createMassCaseChoice({ api, display, feed, onSelect }) {
  const editor = createMassCaseEditor({ onEdit: predictInline, onStored: backToStored, onSelect: selectStored });
  let datasetId = null;
  let inline = null;
  let seq = 0;

  function forgetInline() {
    seq += 1;
    inline = null;
    editor.setStatus('stored');
    editor.setMessage('');
  }

  async function predictInline(body) {
    if (datasetId == null) return;
    const mine = ++seq;
    editor.setMessage(`Predicting for ${body.name}…`);
    try {
      const p = await api.post(`/api/v1/datasets/${datasetId}/predict`, body);
      if (mine !== seq) return;
      inline = p;
      feed.hold();
      editor.setStatus('inline');
      editor.setMessage(`Predicted inline for ${body.name}; stored predictions arriving meanwhile are not shown.`);
      await display.show(p, 'inline mass case');
    } catch (e) {
      if (mine === seq) editor.setMessage(describeError('The inline prediction failed', e), inputOfField(e.field));
    }
  }

  function backToStored() {
    if (datasetId == null) return;
    forgetInline();
    feed.release();
  }

  function selectStored(massCaseId) {
    forgetInline();
    display.show(null, 'loading');
    feed.follow(datasetId, massCaseId);
    onSelect(massCaseId);
  }

  return {
    root: editor.root,
    // The inline prediction shown, null while the stored one is.
    inline: () => inline,
    // Another dataset: nothing followed until its aircraft's mass cases are in.
    showDataset(id) {
      datasetId = id;
      feed.follow(id, null);
      seq += 1;
      inline = null;
      editor.setStatus('stored');
      display.show(null, 'loading');
    },
    // The aircraft's stored mass cases: the first is followed. Returns its id,
    // null when there is none.
    useMassCases(cases, aircraftId) {
      const id = cases.length ? cases[0].id : null;
      editor.setMassCases(cases, id);
      if (id == null) display.show(null, `aircraft ${aircraftId} has no mass case: nothing to predict`);
      else feed.follow(datasetId, id);
      return id;
    },
  };
}
