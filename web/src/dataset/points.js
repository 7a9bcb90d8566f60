// The coefficient figure's data: the points tables of the shown dataset and of the
// overlays chosen, read once and then kept up to date from `point` events. The
// points of one piece of stream make one redraw, timed from the first of them.
import { describeError } from '../ui/format.js';
import { createPointTables } from './point_tables.js';

// shownId() → the dataset shown (undefined before one); spinAlpha() → where the
// figure looks first; recordRedraw(kind, since) times the redraws events cause.
export function createDatasetPoints({ api, coefficient, list, shownId, spinAlpha, say, recordRedraw }) {
  const tables = createPointTables({ api, onError: (what, e) => say(describeError(what, e)) });
  let pointsSince = null;

  const onScreen = () => [shownId(), ...coefficient.overlays()];

  function draw() {
    if (shownId() == null) return Promise.resolve();
    const shown = onScreen()
      .filter((id) => tables.points(id))
      .map((id) => ({ label: list.shortLabelOf(id), points: tables.points(id) }));
    return coefficient.show(shown, spinAlpha());
  }

  function load() {
    if (shownId() == null) return;
    Promise.all(onScreen().map(tables.load)).then(draw);
  }

  function redrawSoon(at) {
    if (pointsSince != null) return;
    pointsSince = at;
    queueMicrotask(async () => {
      const since = pointsSince;
      pointsSince = null;
      await draw();
      recordRedraw('point', since);
    });
  }

  return {
    draw,
    load,
    // A `point` event's point of dataset `id`, arrived at `at`.
    add(id, point, at) {
      if (tables.add(id, point) && shownId() != null && (id === shownId() || coefficient.overlays().includes(id))) {
        redrawSoon(at);
      }
    },
    // After a reconnection a table may lack what was missed: all are read again.
    reload() {
      tables.clear();
      load();
    },
  };
}
