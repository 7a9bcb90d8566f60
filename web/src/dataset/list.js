// The datasets rotaryd has: offered in the dataset picker (with their aircraft and
// point counts) and, all but the one shown, as the coefficient figure's overlays.
import { setOptions } from '../ui/dom.js';
import { describeError, fmt } from '../ui/format.js';
import { coalesced } from '../coalesced.js';

const controlsText = (c) => `δe ${fmt(c.de_deg, 0)} δa ${fmt(c.da_deg, 0)} δr ${fmt(c.dr_deg, 0)}`;
const shortLabel = (d) => `#${d.id} ${d.configuration} · ${controlsText(d.controls)}`;

// shownId() → the id of the dataset shown (undefined before one); say(text) puts
// a failure in the view's message; onListed(datasets) after every listing read.
export function createDatasetList({ api, select, coefficient, shownId, say, onListed }) {
  let datasets = [];
  let aircraftNames = new Map();

  const byId = (id) => datasets.find((d) => d.id === id);
  const labelOf = (d) => `${shortLabel(d)} · ${aircraftNames.get(d.aircraft_id) ?? `aircraft ${d.aircraft_id}`} · ${d.points} points`;

  function render() {
    setOptions(
      select,
      datasets.map((d) => ({ value: d.id, label: labelOf(d) })),
      shownId(),
    );
    coefficient.setOverlayChoices(datasets.filter((d) => d.id !== shownId()).map((d) => ({ id: d.id, label: shortLabel(d) })));
  }

  const refresh = coalesced(async () => {
    try {
      const [ds, ac] = await Promise.all([api.get('/api/v1/datasets'), api.get('/api/v1/aircraft')]);
      datasets = ds.datasets;
      aircraftNames = new Map(ac.aircraft.map((a) => [a.id, a.name]));
    } catch (e) {
      say(describeError('The datasets could not be listed', e));
      return;
    }
    if (!datasets.length) say('No datasets yet: import one or start a run.');
    render();
    onListed(datasets);
  });

  return {
    byId,
    // Lists them again (runs at most once at a time, see coalesced).
    refresh,
    render,
    // A legend label: the aircraft goes without saying; "#id" for one not listed yet.
    shortLabelOf: (id) => (byId(id) ? shortLabel(byId(id)) : `#${id}`),
    // A point event's dataset `d` has one more point: its option says so at once,
    // without re-listing.
    countPoint(d) {
      d.points += 1;
      const option = [...select.options].find((o) => o.value === String(d.id));
      if (option) option.text = labelOf(d);
    },
  };
}
