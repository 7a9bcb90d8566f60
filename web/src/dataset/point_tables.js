// The points tables of the datasets on screen: each read once from the API, then
// kept up to date from `point` events (an event arriving while its table is being
// read is applied once the table is in, and not twice if the table had it).
import { pointKey, unseenPoints } from '../transforms.js';

export function createPointTables({ api, onError }) {
  // dataset id → {points, seen (their keys), loading, buffered}
  const tables = new Map();

  function add(t, incoming) {
    for (const p of unseenPoints(t.seen, incoming)) {
      t.points.push(p);
      t.seen.add(pointKey(p));
    }
  }

  return {
    // The points of a table that is in, else null.
    points(id) {
      const t = tables.get(id);
      return t && !t.loading ? t.points : null;
    },
    async load(id) {
      if (tables.has(id)) return;
      const t = { points: [], seen: new Set(), loading: true, buffered: [] };
      tables.set(id, t);
      try {
        t.points = (await api.get(`/api/v1/datasets/${id}/points?format=json`)).points;
        t.seen = new Set(t.points.map(pointKey));
        add(t, t.buffered);
        t.loading = false;
      } catch (e) {
        tables.delete(id);
        onError(`The points of dataset ${id} could not be read`, e);
      }
    },
    // Adds an event's point; true when it went into a table that is in.
    add(id, point) {
      const t = tables.get(id);
      if (!t) return false;
      if (t.loading) {
        t.buffered.push(point);
        return false;
      }
      add(t, [point]);
      return true;
    },
    // After a reconnection: every table is read again.
    clear() {
      tables.clear();
    },
  };
}
